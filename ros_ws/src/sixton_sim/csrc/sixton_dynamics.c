/* See sixton_dynamics.h. The expressions follow sixton_core/vehicle.py term by term, in the
 * same order, so that the two agree to rounding. */
#include "sixton_dynamics.h"

#include <math.h>

void sixton_derivative(const sixton_params *p, const double *x, const double *speed_cmd_rps, const double *wind_mps,
                       double *dx) {
    const double vx = x[3], vy = x[4], vz = x[5];
    const double qw = x[6], qx = x[7], qy = x[8], qz = x[9];
    const double wp = x[10], wq = x[11], wr = x[12];
    const double *w = x + 13;
    double thrust = 0.0, tau_x = 0.0, tau_y = 0.0, tau_z = 0.0;
    double bx, by, bz, rx, ry, rz, m, jx, jy, jz;
    int i;
    for (i = 0; i < SIXTON_N_ROTORS; ++i) {
        const double w2 = w[i] * w[i];
        const double force = p->thrust_coeff[i] * w2;
        thrust += force;
        tau_x += p->rotor_y_m[i] * force;
        tau_y += p->rotor_x_m[i] * force;
        tau_z += p->torque_coeff[i] * w2;
    }
    tau_y = -tau_y;
    /* third column of the rotation body -> world: the direction of the thrust */
    bx = 2 * (qx * qz + qw * qy);
    by = 2 * (qy * qz - qw * qx);
    bz = 1 - 2 * (qx * qx + qy * qy);
    rx = vx - wind_mps[0], ry = vy - wind_mps[1], rz = vz - wind_mps[2]; /* air-relative velocity */
    m = p->mass_kg;
    dx[0] = vx, dx[1] = vy, dx[2] = vz;
    dx[3] = (bx * thrust - p->drag_coeff[0] * rx * fabs(rx)) / m;
    dx[4] = (by * thrust - p->drag_coeff[1] * ry * fabs(ry)) / m;
    dx[5] = (bz * thrust - p->drag_coeff[2] * rz * fabs(rz)) / m - p->gravity_mps2;
    dx[6] = 0.5 * (-qx * wp - qy * wq - qz * wr);
    dx[7] = 0.5 * (qw * wp + qy * wr - qz * wq);
    dx[8] = 0.5 * (qw * wq + qz * wp - qx * wr);
    dx[9] = 0.5 * (qw * wr + qx * wq - qy * wp);
    jx = p->inertia_kgm2[0], jy = p->inertia_kgm2[1], jz = p->inertia_kgm2[2];
    /* J w_dot = tau - w x (J w) */
    dx[10] = (tau_x - (wq * jz * wr - wr * jy * wq)) / jx;
    dx[11] = (tau_y - (wr * jx * wp - wp * jz * wr)) / jy;
    dx[12] = (tau_z - (wp * jy * wq - wq * jx * wp)) / jz;
    for (i = 0; i < SIXTON_N_ROTORS; ++i) dx[13 + i] = (speed_cmd_rps[i] - w[i]) / p->motor_time_constant_s;
}

/* The landing gear cannot sink; while the rotors do not carry the weight it holds the vehicle
 * still (friction of the gear on the ground). */
static void ground_contact(const sixton_params *p, double *x, int *on_ground) {
    double thrust_up = 0.0, lift;
    int i;
    if (x[2] > 0.0) {
        *on_ground = 0;
        return;
    }
    x[2] = 0.0;
    for (i = 0; i < SIXTON_N_ROTORS; ++i) thrust_up += p->thrust_coeff[i] * (x[13 + i] * x[13 + i]);
    lift = thrust_up * (1 - 2 * (x[7] * x[7] + x[8] * x[8]));
    if (lift <= p->mass_kg * p->gravity_mps2 || x[5] <= 0.0) {
        x[3] = x[4] = x[5] = 0.0;
        x[10] = x[11] = x[12] = 0.0;
        *on_ground = 1;
    }
}

void sixton_rk4_substeps(const sixton_params *p, double *x, int substeps, double h, const double *speed_cmd_rps,
                         const double *wind_mps, int *on_ground) {
    double k1[SIXTON_N_STATE], k2[SIXTON_N_STATE], k3[SIXTON_N_STATE], k4[SIXTON_N_STATE], tmp[SIXTON_N_STATE];
    int j, i;
    for (j = 0; j < substeps; ++j) {
        const double *cmd = speed_cmd_rps + SIXTON_N_ROTORS * j;
        const double *wind = wind_mps + 9 * j;
        double norm;
        sixton_derivative(p, x, cmd, wind, k1);
        for (i = 0; i < SIXTON_N_STATE; ++i) tmp[i] = x[i] + h / 2 * k1[i];
        sixton_derivative(p, tmp, cmd, wind + 3, k2);
        for (i = 0; i < SIXTON_N_STATE; ++i) tmp[i] = x[i] + h / 2 * k2[i];
        sixton_derivative(p, tmp, cmd, wind + 3, k3);
        for (i = 0; i < SIXTON_N_STATE; ++i) tmp[i] = x[i] + h * k3[i];
        sixton_derivative(p, tmp, cmd, wind + 6, k4);
        for (i = 0; i < SIXTON_N_STATE; ++i) x[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        norm = sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
        for (i = 6; i < 10; ++i) x[i] /= norm;
        ground_contact(p, x, on_ground);
    }
}
