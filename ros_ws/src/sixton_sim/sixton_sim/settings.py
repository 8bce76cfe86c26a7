"""The simulator node's parameters: the one schema (sixton_core.schema), declared by sim_node and
checked by the orchestrator before it starts the node."""
from sixton_core.constants import CONTROL_PERIOD_S, FAILSAFE_MV_SCALE
from sixton_core.schema import Param

SIM_PARAMETERS = (
    Param("vehicle_params_file", "", "YAML of physical constants; empty: sixton_core's config/sixton_vehicle.yaml"),
    Param("mode", "realtime", "realtime: publish on the wall clock | lockstep: each step waits for its command",
          choices=("realtime", "lockstep")),
    # another vehicle of the same design (VehicleParams.perturbed): robustness campaigns
    Param("mass_scale", 1.0, "the vehicle's mass times this [-]", (0.1, 10.0)),
    Param("inertia_scale", 1.0, "every inertia times this [-]", (0.1, 10.0)),
    Param("thrust_scale", 1.0, "every rotor's thrust coefficient times this [-]", (0.1, 10.0)),
    Param("torque_scale", 1.0, "every rotor's drag-torque coefficient times this [-]", (0.1, 10.0)),
    Param("motor_lag_scale", 1.0, "the motors' time constant times this [-]", (0.1, 10.0)),
    Param("period_s", CONTROL_PERIOD_S, "control/state period [s]", (1e-4, 1.0)),
    Param("substep_s", 0.001, "RK4 substep [s]", (1e-5, 1.0)),
    Param("wind_up_profile", [0.0, 0.0], "vertical wind, flat [t0 [s], v0 [m/s, up], t1, v1, ...]"),
    Param("wind_east_profile", [0.0, 0.0], "mean wind towards east, flat [t0 [s], v0 [m/s], t1, v1, ...]"),
    Param("wind_north_profile", [0.0, 0.0], "mean wind towards north, flat [t0 [s], v0 [m/s], t1, v1, ...]"),
    Param("turbulence_wind20_mps", 0.0, "Dryden turbulence (MIL-F-8785C) for this wind speed at 20 ft; 0: none "
          "[m/s]", (0.0, 30.0)),
    Param("turbulence_seed", 0, "seed of the turbulence [-]", (0, 2**31 - 1)),
    Param("battery_profile", [0.0, 14.0], "battery voltage, flat [t0 [s], V0 [V], t1, V1, ...]"),
    Param("altitude_noise_m", 0.0, "std of h noise [m]", (0.0, 10.0)),
    Param("attitude_noise_rad", 0.0, "std of angle noise [rad]", (0.0, 1.0)),
    Param("noise_seed", 0, "seed of the sensor noise [-]", (0, 2**31 - 1)),
    Param("command_delay_steps", 0, "transport delay: a motor command acts this many periods after its state "
          "[steps]", (0, 1000)),
    Param("command_timeout_s", 0.05, "sim time without a valid command before the ESC fallback [s]", (0.0, 10.0),
          read_only=False),
    Param("timeout_mv_scale", FAILSAFE_MV_SCALE, "ESC fallback command as a fraction of the 14 V hover trim [-]",
          (0.0, 1.5), read_only=False),
    Param("lockstep_resend_s", 0.2, "wall time after which lockstep re-sends an unanswered state [s]",
          (0.001, 60.0), read_only=False),
    Param("wait_for_subscribers", 0, "do not start flying until this many readers matched the state publisher "
          "(the orchestrator sets it so that no recorder or controller misses the start) [-]", (0, 1000)),
    Param("wait_for_commanders", 0, "and until this many writers matched the motor command subscription (over a "
          "lossy link endpoint discovery can complete one way long before the other) [-]", (0, 1000)),
    Param("primary_controller", "", "hot standby: the controller node whose commands are applied while it answers "
          "(MotorCommand.source); empty: the first that commands [-]"),
    Param("standby_takeover_s", 0.025, "hot standby, real time: another controller's commands are applied once "
          "the active one's newest is this old [s, sim time]", (1e-3, 10.0)),
    Param("standby_takeover_lockstep_s", 1.0, "hot standby, lockstep: another controller's answer is applied once "
          "the active one has not answered the state for this long [s, wall time]", (1e-3, 60.0)),
    Param("standby_wait_s", 0.05, "hot standby, lockstep: how long a step waits for a standby that answered the "
          "previous state (one that misses it drops out of the step) [s, wall time]", (1e-3, 10.0)),
    Param("timing_log_file", "", "CSV of per-step wall timings, written as the run goes (benchmarks); empty: none"),
    Param("duration_s", 0.0, "stop (exit 0) after this much sim time; 0: run until shut down [s]", (0.0, 1e6),
          read_only=False),
)

# the simulator parameters that make another vehicle of the design (VehicleParams.perturbed)
PERTURBATIONS = ("mass_scale", "inertia_scale", "thrust_scale", "torque_scale", "motor_lag_scale")
