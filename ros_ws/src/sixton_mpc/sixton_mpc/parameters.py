"""The MPC node's parameters as one schema (no ROS): name, description, range, and the default
taken from the chosen profile's settings dataclasses, never written twice.

A profile (``profile`` parameter, read at start-up) picks the defaults of every law parameter:
``paper`` is the paper's formulation exactly, ``flight`` the node's default (formulation.PROFILES
says what it adds and why). Any parameter given explicitly overrides the profile's value.
``build_controller`` turns a flat parameter mapping (a YAML ``ros__parameters`` block, a
scenario's ``mpc:`` block, the node's declared values) into an MpcController; an unknown name or
a wrong type is an MpcConfigError naming it and the allowed names.
"""

from __future__ import annotations

from sixton_core.constants import FAILSAFE_MV_SCALE
from sixton_core.schema import Param, check, from_settings
from sixton_core.schema import defaults as schema_defaults

from .certification import OperatingEnvelope
from .controller import MpcController
from .design import PROFILES, ObserverSettings, SolverSettings
from .formulation import MpcConfigError, MpcSettings

# each law parameter as (settings field, description with unit[, (min, max) or None[, choices]]):
# sixton_core.schema.from_settings's rows; the default is the profile's dataclass value
MPC_ROWS = (
    ("horizon", "prediction horizon N [steps]", (1, 200)),
    ("control_horizon", "control horizon Nu [steps]", (1, 200)),
    ("move_block_steps", "move blocking: each of the first Nu - 1 moves holds this many steps [steps]", (1, 200)),
    ("constraint_horizon", "constraint horizon Ncy: stages with soft state rows [steps]", (1, 200)),
    ("sample_time_s", "sampling time Ts [s]", (1e-4, 1.0)),
    ("state_weights", "W for phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot [1/unit]"),
    ("null_space_weight", "weight on the inputs' null-space component (moves no state) [-]", (0.0, 1000.0)),
    ("input_weight", "weight on the normalised MV deviation from trim [-]", (0.0, 1000.0)),
    ("input_rate_weight", "weight on normalised MV increments (eq. 4's P_z du) [-]", (0.0, 1000.0)),
    ("rho_stage", "rho1, weight of the stage slack eps1^2 [1/rad^2]", (1e-6, 1e12)),
    ("rho_terminal", "rho2, weight of the terminal slack eps2^2 [1/m^2]", (1e-6, 1e12)),
    ("max_tilt_rad", "soft |phi|, |theta| limit [rad]", (0.01, 1.5)),
    ("min_altitude_m", "soft h lower limit, in the sensor's convention (0.10 m on the ground) [m]", (-100.0, 1000.0)),
    ("terminal_rows", "auto (one terminal h row iff Ncy == N) | none | altitude", None, ("auto", "none", "altitude")),
    ("remove_redundant_rows", "emit each distinct hard input row once"),
    ("reference_extrapolation", "extrapolate the reference with its rates over the horizon"),
    (
        "terminal_cost",
        "none (paper) | lqr: x(N) - r(N) weighted by the DARE solution of the model",
        None,
        ("none", "lqr"),
    ),
    (
        "soft_stages",
        "first: soft rows at stages 0..Ncy-1 (paper) | spread: Ncy stages over 1..N",
        None,
        ("first", "spread"),
    ),
    ("slack_linear_weight", "exact-penalty weight on eps1 and eps2 beside rho eps^2 [1/rad or 1/m]", (0.0, 1e9)),
    (
        "acceleration_limits",
        "hard rows |eq. 3 acceleration| <= limit: roll, pitch, yaw [rad/s^2], vertical [m/s^2]; 0: no row",
    ),
    (
        "sink_acceleration_limit_mps2",
        "> 0: the downward vertical row h_dd >= -this, acceleration_limits[3] then the climb's alone [m/s^2]",
        (0.0, 100.0),
    ),
    (
        "braking_acceleration_limit_mps2",
        "> 0: while sinking the climb rows allow this, blended in over braking_blend_speed_mps; 0: "
        "acceleration_limits[3] [m/s^2]",
        (0.0, 100.0),
    ),
    ("braking_blend_speed_mps", "the sink rate at which the braking limit holds in full [m/s]", (0.001, 100.0)),
    (
        "settled_climb_acceleration_limit_mps2",
        "> 0: once roll, pitch and the yaw turn are within climb_settle_band_rad the climb rows allow this; 0: "
        "acceleration_limits[3] [m/s^2]",
        (0.0, 100.0),
    ),
    ("climb_settle_band_rad", "the attitude error at which the settled climb limit has gone [rad]", (1e-4, 10.0)),
    ("takeoff_altitude_m", "below this h: tilt references level, observer held; 0: no landed phase [m]", (0.0, 100.0)),
    ("takeoff_tilt_rate_radps", "after lift-off the tilt references return at this rate [rad/s]", (0.001, 100.0)),
    (
        "takeoff_climb_accel_mps2",
        "while landed the climb rows allow only this; 0: no take-off limit [m/s^2]",
        (0.0, 100.0),
    ),
    ("takeoff_hold_heading", "while landed the yaw reference is the heading the vehicle has"),
    (
        "tilt_reference_lead_s",
        "roll and pitch references led along their rates, r + lead r_dot (a feedforward); 0: as given [s]",
        (0.0, 1.0),
    ),
    (
        "tilt_preview",
        "roll and pitch stage references from the reference plan the step is given (the shaper's), read "
        "tilt_reference_lead_s ahead",
    ),
    ("yaw_reference_limits", "yaw reference followed within [rate [rad/s], acceleration [rad/s^2]]; 0, 0: as given"),
    ("yaw_preview", "the yaw limiter's plan over the horizon as the stage references (needs yaw_reference_limits)"),
    (
        "yaw_preview_drift",
        "with yaw_preview and body kinematics: the angle drift the plan's yaw rate brings, as it grows "
        "over the horizon",
    ),
    (
        "yaw_reference_lead_rad",
        "the yaw limiter's heading kept within this of the measured heading; 0: off [rad]",
        (0.0, 10.0),
    ),
    (
        "lag_compensation_steps",
        "the QP starts from the state predicted this many periods ahead with the last command held (the "
        "rotors' lag as dead time); 0: the measured state [periods]",
        (0, 200),
    ),
    (
        "kinematics",
        "hover: Euler rates as the rate states (paper) | body: body rates, the rest of the rigid-body "
        "kinematics as eq. 4's affine term",
        None,
        ("hover", "body"),
    ),
    (
        "thrust_margin",
        "tilt limit tightened so that the rotors still lift (1 + margin) x weight at the design voltage; 0: off [-]",
        (0.0, 0.99),
    ),
    (
        "feasible_target",
        "steady-state target: tilt references taken within the (lift-limited) soft tilt limits before tracking",
    ),
    (
        "descent_rate_gain",
        "soft rows h_dot >= -gain (h - min_altitude_m): the sink rate the height left allows; 0: none [1/s]",
        (0.0, 100.0),
    ),
    (
        "descent_brake_share",
        "the descent rows also keep the sink rate within sqrt(2 a (h - min_altitude_m)), a this share of "
        "the deceleration the rotors have at the voltage and tilt; 0: off [-]",
        (0.0, 1.0),
    ),
    (
        "descent_slack",
        "stage: the descent rows share eps1 | own: they take eps2 (rho_terminal; needs no terminal rows):"
        " lift before tilt and yaw",
        None,
        ("stage", "own"),
    ),
    (
        "descent_floor_band_m",
        "with descent_brake_share: the braking curve ends this far below the altitude target (no sink "
        "below it); < 0: at the ground [m]",
        (-1.0, 100.0),
    ),
    (
        "tilt_yields_to_braking",
        "the lift-limited tilt also leaves the deceleration that stops the present sink at the ground "
        "(needs thrust_margin)",
    ),
    (
        "altitude_error_limit_m",
        "altitude target taken at most this far from the measured altitude; 0: as given [m]",
        (0.0, 1000.0),
    ),
    (
        "design_voltage_v",
        "lowest battery voltage the thrust margin is certified for; assumed when none is measured [V]",
        (1.0, 100.0),
    ),
)
SOLVER_ROWS = (
    ("solver", "gpad | osqp", None, ("gpad", "osqp")),
    ("precision", "GPAD build: double | float", None, ("double", "float")),
    ("eps", "solver tolerance (GPAD eps_g = eps_v; OSQP eps_abs = eps_rel)", (1e-12, 0.5)),
    ("max_iter", "iteration cap", (1, 10_000_000)),
    ("warm_start", "warm-start the duals from the previous step"),
    ("scale_variables", "GPAD variable scaling"),
    ("scale_rows", "GPAD constraint-row scaling"),
    ("remove_duplicates", "GPAD merges duplicate rows"),
    ("jacobi", "GPAD Jacobi dual preconditioning"),
    ("adaptive_restart", "GPAD adaptive restart"),
    ("exact_finish", "GPAD exact finish on the active rows, kept only when certified"),
)
OBSERVER_ROWS = (
    ("enabled", "disturbance observer for offset-free tracking"),
    ("disturbance_std", "observer: random-walk std of d per step, roll, pitch, yaw [rad/s^2], vertical [m/s^2]"),
    ("measurement_std", "observer: measurement noise std per state [rad, rad/s, m, m/s]", (1e-9, 10.0)),
    ("motor_lag", "observer predicts with the rotors' speed lag (the vehicle's motor time constant [s])"),
)
_UNITS = "[rad, rad/s, rad, rad/s, rad, rad/s, m, m/s]"
ENVELOPE_ROWS = (
    ("error_max", f"certified envelope: largest |x - r| per state {_UNITS}"),
    ("reference_min", f"certified envelope: lowest reference per state {_UNITS}"),
    ("reference_max", f"certified envelope: highest reference per state {_UNITS}"),
    ("state_min", f"certified envelope: lowest measured state {_UNITS}"),
    ("state_max", f"certified envelope: highest measured state {_UNITS}"),
    ("disturbance_max", "certified envelope: largest |d|: roll, pitch, yaw [rad/s^2], vertical [m/s^2]"),
)


PROFILE_PARAMETER = Param(
    "profile", "flight", "set of defaults for every law parameter", choices=tuple(sorted(PROFILES))
)


def law_parameters(profile: str = "flight") -> tuple[Param, ...]:
    """The MPC node's law parameters with ``profile``'s defaults (one schema, sixton_core.schema)."""
    if not isinstance(profile, str) or profile not in PROFILES:
        raise MpcConfigError(f"parameter 'profile' must be one of {sorted(PROFILES)}, got {profile!r}")
    settings, solver, observer = PROFILES[profile]
    return (
        from_settings(settings, MPC_ROWS)
        + from_settings(solver, SOLVER_ROWS)
        + from_settings(observer, OBSERVER_ROWS, prefix="observer_")
        + from_settings(OperatingEnvelope(), ENVELOPE_ROWS, prefix="envelope_")
    )


LAW_NAMES = tuple(p.name for p in law_parameters())
MPC_NAMES = tuple(row[0] for row in MPC_ROWS)
SOLVER_NAMES = tuple(row[0] for row in SOLVER_ROWS)
OBSERVER_NAMES = tuple(f"observer_{row[0]}" for row in OBSERVER_ROWS)
ENVELOPE_NAMES = tuple(f"envelope_{row[0]}" for row in ENVELOPE_ROWS)


def defaults(profile: str = "flight") -> dict:
    """Every law parameter's default under ``profile``, as ROS parameter values."""
    return schema_defaults(law_parameters(profile))


def resolve(params: dict) -> dict:
    """The full law parameter set: the profile's defaults, then ``params`` (checked names, types
    and ranges against the schema)."""
    params = dict(params)
    profile = params.pop("profile", "flight")
    schema = law_parameters(profile)
    base = schema_defaults(schema)
    unknown = sorted(set(params) - set(base))
    if unknown:
        raise MpcConfigError(f"unknown MPC parameter(s) {unknown}; allowed: {sorted(['profile', *base])}")
    base.update(check(params, schema, "", error=MpcConfigError))
    return base


def settings_of(params: dict) -> tuple[MpcSettings, SolverSettings, ObserverSettings, OperatingEnvelope]:
    """The settings dataclasses of a flat parameter mapping, each validated (MpcConfigError
    naming the field); nothing is condensed or solved."""
    p = resolve(params)

    def fields(names, prefix=""):
        return {name.removeprefix(prefix): tuple(p[name]) if isinstance(p[name], list) else p[name] for name in names}

    settings = MpcSettings(**fields(MPC_NAMES))
    solver = SolverSettings(**fields(SOLVER_NAMES))
    envelope = OperatingEnvelope(**fields(ENVELOPE_NAMES, "envelope_"))
    observer = ObserverSettings(**fields(OBSERVER_NAMES, "observer_"))
    settings.validate()
    solver.validate()
    envelope.validate()
    return settings, solver, observer, envelope


def build_controller(vehicle, params: dict, failsafe_mv_scale: float = FAILSAFE_MV_SCALE) -> MpcController:
    """An MpcController from a flat parameter mapping (see the module docstring)."""
    settings, solver, observer, envelope = settings_of(params)
    return MpcController(vehicle, settings, solver, observer, failsafe_mv_scale=failsafe_mv_scale, envelope=envelope)


def profile_differences(profile: str = "flight") -> dict:
    """What ``profile`` changes against the paper's settings: {name: (paper, profile)}."""
    paper, other = defaults("paper"), defaults(profile)
    return {k: (paper[k], other[k]) for k in paper if paper[k] != other[k]}
