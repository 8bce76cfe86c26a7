/* The Sixton's nonlinear dynamics, RK4 substeps under a held command: the C twin of
 * sixton_core.vehicle.derivative and the substep loop of SixtonSimulator.step (which stay the
 * reference; test/test_dynamics_c.py holds the two together). C99, no allocation, no globals. */
#ifndef SIXTON_DYNAMICS_H
#define SIXTON_DYNAMICS_H

#define SIXTON_N_STATE 19 /* position[3] m, velocity[3] m/s, quaternion wxyz, rates[3] rad/s, rotors[6] RPS */
#define SIXTON_N_ROTORS 6

/* Constants, SI (see sixton_core.vehicle.VehicleParams). */
typedef struct {
    double thrust_coeff[SIXTON_N_ROTORS]; /* N/(RPS)^2 */
    double torque_coeff[SIXTON_N_ROTORS]; /* N m/(RPS)^2, signed */
    double rotor_x_m[SIXTON_N_ROTORS];    /* rotor positions, body FLU */
    double rotor_y_m[SIXTON_N_ROTORS];
    double drag_coeff[3];                 /* N/(m/s)^2 */
    double inertia_kgm2[3];               /* diag Jx, Jy, Jz */
    double mass_kg;
    double gravity_mps2;
    double motor_time_constant_s;
} sixton_params;

#define SIXTON_N_PARAMS 33 /* doubles in a sixton_params, in field order */

/* dx/dt for commanded rotor speeds [RPS] and the wind wind_mps[3] [m/s, world ENU]. */
void sixton_derivative(const sixton_params *p, const double *x, const double *speed_cmd_rps, const double *wind_mps,
                       double *dx);

/* `substeps` RK4 substeps of h [s] from x (in place). Substep j holds speed_cmd_rps[6 j .. 6 j + 5]
 * and meets the wind [m/s, world ENU] wind_mps[9 j + {0, 1, 2}], [9 j + {3, 4, 5}] and
 * [9 j + {6, 7, 8}] at its start, middle and end. Ground contact as
 * SixtonSimulator._ground_contact; *on_ground is updated. */
void sixton_rk4_substeps(const sixton_params *p, double *x, int substeps, double h, const double *speed_cmd_rps,
                         const double *wind_mps, int *on_ground);

#endif
