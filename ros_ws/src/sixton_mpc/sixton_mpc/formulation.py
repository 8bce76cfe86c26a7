"""The paper's linear MPC (eqs. 3-6) condensed to a dense QP (no ROS).

Prediction model (eq. 4): x+ = A x + B u + f with x = [phi, phi_dot, theta, theta_dot, psi,
psi_dot, h, h_dot], A, B the exact zero-order-hold discretisation of eq. 3 at Ts. Decision
variables are *normalised* MV deviations from the 14 V hover trim,

    u_n,i = (MV_i - MV_trim,i) / MV_half_range,i       (so the hard limits are about [-1, 1])

for the Nu blocks of the control horizon, then the slacks eps1 (per-stage soft limits) and
eps2 (terminal soft limits): w = [u_n(0); ...; u_n(Nu-1); eps1; eps2]. f carries the estimated
acceleration disturbances d (offset-free tracking).

Cost (eq. 5, MATLAB MPC-toolbox convention: weights multiply the error before squaring)

    sum_{k=1..N} ||W_x (x(k) - r(k))||^2
    + sum_{k=0..Nu-1} (w_null^2 ||N' u_n(k)||^2 + w_u^2 ||u_n(k)||^2 + w_du^2 ||du_n(k)||^2)
    + rho1 eps1^2 + rho2 eps2^2

The input weights are a deliberate choice. Six rotors drive four degrees of freedom: two input
directions (the columns of N, an orthonormal basis of the null space of eq. 3's allocation, in
normalised MVs) move no state at all, so nothing but an input weight gives H curvature along
them. A uniform weight w_u on every input (the usual choice) must then be small, or it slows the
useful directions too (yaw and thrust have little curvature here: ~1.2 and ~3 against ~210 for
roll and pitch); and small, it leaves H with a condition number of ~1e4 even after diagonal
scaling, which costs GPAD iterations and breaks single precision. We weight the null space alone
(w_null = 1: the curvature of the yaw direction, so it conditions H without moving any state
response: those directions do not act on the states) and keep w_u = 0 by default.

Constraints (per stage k = 0..Ncy-1, nc = 17 rows): 12 hard rotor rows on u(k), 5 soft rows
|phi(k)|, |theta(k)| <= pi/4, h(k) >= 0 softened by eps1; terminal rows (ncN) softened by eps2;
and eps1, eps2 >= 0. So ncon = Ncy * 17 + ncN + 2 as in the paper's eq. 8.

Everything that does not change between steps is built once: H, G, and the matrices that give c
and b linearly from (x0, r, d, u_prev): c = c_x x0 + c_r r + c_d d + c_u u_prev, b = b0 + b_x x0 + b_d d.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm, solve_discrete_are
from sixton_core.constants import CONTROL_PERIOD_S
from sixton_core.tilt import lift_tilt_scale, stopping_deceleration

N_X, N_U = 8, 6
STATE_NAMES = ("phi", "phi_dot", "theta", "theta_dot", "psi", "psi_dot", "h", "h_dot")
ACCEL_ROWS = (1, 3, 5, 7)  # states driven by the four accelerations (roll, pitch, yaw, vertical)


class MpcConfigError(ValueError):
    """An MPC setting is out of range or inconsistent."""


@dataclass(frozen=True)
class MpcSettings:
    """MPC design parameters (defaults: the paper's, plus the documented choices)."""

    horizon: int = 20                 # N
    control_horizon: int = 1          # Nu
    # each of the first Nu - 1 moves holds this many steps (move blocking), the last one the rest
    move_block_steps: int = 1
    constraint_horizon: int = 5       # Ncy
    sample_time_s: float = CONTROL_PERIOD_S   # Ts
    state_weights: tuple = (10.0, 0.1, 10.0, 0.1, 20.0, 1.0, 10.0, 0.5)  # W_phi ... W_h_dot (paper)
    null_space_weight: float = 1.0    # w_null on the inputs' null-space component (moves no state)
    input_weight: float = 0.0         # w_u on the whole normalised deviation from trim
    # w_du on normalised increments (the P_z du term of eq. 4). 1: it lowers GPAD's warm-started
    # p99 and max with slew shaping (scripts/bench_shaping.py)
    input_rate_weight: float = 1.0
    rho_stage: float = 1e4            # rho1
    rho_terminal: float = 1e4         # rho2
    max_tilt_rad: float = math.pi / 4  # soft |phi|, |theta| limit (eq. 2)
    min_altitude_m: float = 0.0       # soft h limit (eq. 2c)
    terminal_rows: str = "auto"       # "auto": one terminal h row iff Ncy == N (the paper's 343); "none"
    remove_redundant_rows: bool = False  # keep each distinct hard input row once (Nu = 1: once in all)
    reference_extrapolation: bool = True  # r(k) = r + k Ts r_dot for angles and altitude
    # --- what the flight profile adds (the paper's values leave each off) ---
    terminal_cost: str = "none"       # "none" (paper) | "lqr": x(N) - r(N) weighted by the DARE solution
    soft_stages: str = "first"        # soft rows at stages 0..Ncy-1 ("first", paper) or "spread": Ncy stages in 1..N
    slack_linear_weight: float = 0.0  # exact-penalty term on eps1, eps2 [per rad or m] beside rho eps^2
    # > 0: hard rows |eq. 3 acceleration of u| <= limit per channel roll, pitch, yaw [rad/s^2],
    # vertical [m/s^2]: what one channel may take of the rotors' range, the rest stays for the others
    acceleration_limits: tuple = (0.0, 0.0, 0.0, 0.0)
    # > 0: the downward vertical row h_dd(u) >= -this [m/s^2] in place of -acceleration_limits[3],
    # which then bounds the climb alone; 0: the vertical rows symmetric
    sink_acceleration_limit_mps2: float = 0.0
    # > 0: while the vehicle sinks the climb rows allow this in place of acceleration_limits[3]
    # [m/s^2], blended from it at h_dot = 0 to this at h_dot = -braking_blend_speed_mps: braking a
    # sink may take a different share of the rotors' range than a climb from rest (braking with
    # every rotor at its limit leaves no roll or pitch torque)
    braking_acceleration_limit_mps2: float = 0.0
    braking_blend_speed_mps: float = 0.5
    # > 0: once the attitude has arrived the climb rows allow this [m/s^2] in place of
    # acceleration_limits[3]: in full with roll, pitch and yaw on their references and no yaw turn,
    # nothing of it at climb_settle_band_rad of error (the yaw reference rate over 1 s counted as one), nor
    # while sinking (blended out over braking_blend_speed_mps): a climb takes the rotors' range the
    # attitude does not need
    settled_climb_acceleration_limit_mps2: float = 0.0
    climb_settle_band_rad: float = 0.05
    takeoff_altitude_m: float = 0.0   # > 0: below this h, level tilt references and the observer held
    takeoff_tilt_rate_radps: float = 1.0  # after lift-off the tilt references return at this rate [rad/s]
    # > 0: while landed the climb rows allow only this [m/s^2]: the rotors turn the vehicle to its
    # heading before they lift it (the PID's slow spool-up does the same)
    takeoff_climb_accel_mps2: float = 0.0
    # while landed the yaw reference is the heading the vehicle has (the gear's friction holds it:
    # a yaw demand on the ground only takes the rotors' range from the lift)
    takeoff_hold_heading: bool = False
    # > 0: the roll and pitch references the QP aims at lead the given ones along their rates,
    # r + lead r_dot (after the landed phase's release): a feedforward, so no closed-loop pole and
    # no margin moves, and at rest (r_dot = 0) nothing changes; it takes out the lag behind a
    # ramp that the QP's held reference leaves [s]
    tilt_reference_lead_s: float = 0.0
    # with a reference plan (MpcController.step's ``plan``: the shaper's values and rates period by
    # period, ReferenceShaper.plan): stage k's roll and pitch references are the plan's, read
    # tilt_reference_lead_s further ahead (the lead then along the plan, so it stops where the plan
    # stops), instead of one reference held over the horizon. Without a plan: the lead along r_dot
    tilt_preview: bool = False
    # > 0 each: the yaw reference is followed through a rate [rad/s] and acceleration [rad/s^2]
    # limiter matched to what the rotors' drag torques can do (the shaper's 1 rad/s slew asks more
    # than a 1.5 rad/s^2 yaw can brake from within a 0.2 s horizon)
    yaw_reference_limits: tuple = (0.0, 0.0)
    # the yaw limiter's planned heading and rate over the horizon as the stage references
    # (preview) instead of its present value held for N steps: the MPC brakes the turn in time
    yaw_preview: bool = False
    # with yaw_preview and kinematics "body": the angle drift v = eta_dot - w the plan's yaw rate
    # brings at the reference attitude, as it grows over the horizon (the QP's drift is the present
    # one, held): a yaw turn starting while tilted moves the Euler roll and pitch, and the MPC
    # sees it coming
    yaw_preview_drift: bool = False
    # > 0: the yaw limiter's heading stays within this of the measured heading [rad]
    yaw_reference_lead_rad: float = 0.0
    # > 0: the QP starts from the measured state predicted this many periods ahead with the last
    # command held (lag_prediction): the rotors' lag from command to thrust taken as dead time,
    # so that the first move is planned for the state it will act on (a Smith predictor)
    lag_compensation_steps: int = 0
    # "hover": eq. 3's rate states are the Euler rates (exact at hover, the paper); "body": they are
    # the body rates p, q, r, whose dynamics eq. 3 gives exactly, and the rest of the rigid-body
    # kinematics at the measured state enters as eq. 4's affine term f (rigid_body_terms)
    kinematics: str = "hover"
    thrust_margin: float = 0.0        # > 0: tilt limits tightened to keep (1 + margin) x weight of lift
    # steady-state target calculation: the tilt references are taken within the soft tilt limits
    # (lift-limited with thrust_margin) before tracking, so that the slack softens transients only
    feasible_target: bool = False
    # > 0: a soft row per soft stage h_dot >= -gain (h - min_altitude_m) [1/s]: the sink rate
    # falls with the height left, so that braking before the ground fits the lift (0: none)
    descent_rate_gain: float = 0.0
    # > 0 (with descent_rate_gain and thrust_margin): the sink rate is also kept within
    # sqrt(2 a (h - min_altitude_m)), a this share of the deceleration the rotors have at the
    # measured voltage and the reference tilt (descent_brake_accel): the sink rate from which
    # braking at a stops at the ground, whatever the height (the linear rows alone allow a sink
    # that no lift left can brake from high up). Its b moves with the height each step [-]
    descent_brake_share: float = 0.0
    # "stage": the descent rows share eps1 with the tilt and ground rows (rho_stage); "own": they
    # take eps2 (rho_terminal), which no terminal row uses when Ncy < N: with rho_terminal above
    # rho_stage and every state weight, the QP gives up yaw and tilt before the braking curve
    # (lift first)
    descent_slack: str = "stage"
    # with descent_brake_share: the braking curve ends at the altitude target (less this band
    # [m], the altitude noise's room) instead of the ground, and below it no sink: the altitude the
    # reference asks is held against yaw and tilt as the ground is (lift first); < 0: the ground
    descent_floor_band_m: float = -1.0
    # with thrust_margin: the lift-limited tilt also leaves the deceleration that stops the present
    # sink at the ground, v^2 / (2 (h - min_altitude_m)) (braking_cos_min): a vehicle sinking towards
    # the ground levels out for lift. The QP's hover model cannot see that a smaller tilt lifts more,
    # so without it a heavy vehicle sinking tilted held every rotor at its limit and lost the tilt
    tilt_yields_to_braking: bool = False
    # > 0: the altitude target is taken at most this far from the measured altitude [m] (part of
    # the target calculation): a 20 m climb otherwise outweighs every tilt error and saturates
    # the collective until the vehicle rolls over
    altitude_error_limit_m: float = 0.0
    # the lowest battery voltage the lift-limited tilt is certified for, and the one assumed when
    # no measured voltage is given [V]; a measured voltage above it loosens the limit
    design_voltage_v: float = 11.9

    def validate(self) -> None:
        """MpcConfigError naming the first setting out of its range. Over 80 lines on purpose: one
        check per setting, in the fields' order, each a line or three; split, a setting's check
        would sit away from its neighbours'."""
        def need(cond: bool, name: str, text: str) -> None:
            if not cond:
                raise MpcConfigError(f"MPC setting '{name}' {text} (got {getattr(self, name)!r})")

        need(isinstance(self.horizon, int) and 1 <= self.horizon <= 200, "horizon", "must be an int in 1..200")
        need(isinstance(self.control_horizon, int) and 1 <= self.control_horizon <= self.horizon,
             "control_horizon", "must be an int in 1..horizon")
        need(isinstance(self.move_block_steps, int) and self.move_block_steps >= 1
             and (self.control_horizon - 1) * self.move_block_steps < self.horizon,
             "move_block_steps", "must be an int >= 1 with (control_horizon - 1) x move_block_steps < horizon")
        need(isinstance(self.constraint_horizon, int) and 1 <= self.constraint_horizon <= self.horizon,
             "constraint_horizon", "must be an int in 1..horizon")
        need(0 < self.sample_time_s <= 1, "sample_time_s", "must be in (0, 1] s")
        need(len(self.state_weights) == N_X and all(math.isfinite(w) and w >= 0 for w in self.state_weights),
             "state_weights", "must be 8 finite numbers >= 0")
        need(math.isfinite(self.null_space_weight) and self.null_space_weight >= 0, "null_space_weight",
             "must be >= 0")
        need(math.isfinite(self.input_weight) and self.input_weight >= 0, "input_weight", "must be >= 0")
        need(self.null_space_weight > 0 or self.input_weight > 0, "null_space_weight",
             "or input_weight must be > 0 (one of them makes H positive definite along the rotors' null space)")
        need(math.isfinite(self.input_rate_weight) and self.input_rate_weight >= 0, "input_rate_weight",
             "must be >= 0")
        need(math.isfinite(self.rho_stage) and self.rho_stage > 0, "rho_stage", "must be > 0")
        need(math.isfinite(self.rho_terminal) and self.rho_terminal > 0, "rho_terminal", "must be > 0")
        need(0 < self.max_tilt_rad < math.pi / 2, "max_tilt_rad", "must be in (0, pi/2)")
        need(math.isfinite(self.min_altitude_m), "min_altitude_m", "must be finite")
        need(self.terminal_rows in ("auto", "none", "altitude"), "terminal_rows", "must be auto, none or altitude")
        need(self.terminal_cost in ("none", "lqr"), "terminal_cost", "must be none or lqr")
        need(self.soft_stages in ("first", "spread"), "soft_stages", "must be first or spread")
        need(self.kinematics in ("hover", "body"), "kinematics", "must be hover or body")
        need(len(self.yaw_reference_limits) == 2 and all(math.isfinite(v) and v >= 0 for v in self.yaw_reference_limits)
             and (min(self.yaw_reference_limits) > 0 or max(self.yaw_reference_limits) == 0),
             "yaw_reference_limits", "must be [rate, acceleration], both > 0, or both 0 (off)")
        need(not self.yaw_preview or (min(self.yaw_reference_limits) > 0 and not self.reference_extrapolation),
             "yaw_preview", "needs yaw_reference_limits > 0 (its plan is the preview) and "
             "reference_extrapolation false")
        need(not self.tilt_preview or not self.reference_extrapolation, "tilt_preview",
             "needs reference_extrapolation false (the plan is the stage references)")
        need(not self.yaw_preview_drift or (self.yaw_preview and self.kinematics == "body"), "yaw_preview_drift",
             "needs yaw_preview true and kinematics body (the drift is the body kinematics' angle drift)")
        need(math.isfinite(self.yaw_reference_lead_rad) and self.yaw_reference_lead_rad >= 0, "yaw_reference_lead_rad",
             "must be >= 0 [rad] (0: off)")
        need(isinstance(self.lag_compensation_steps, int) and not isinstance(self.lag_compensation_steps, bool)
             and 0 <= self.lag_compensation_steps <= self.horizon, "lag_compensation_steps",
             "must be an int in 0..horizon [periods] (0: the measured state)")
        need(math.isfinite(self.descent_rate_gain) and self.descent_rate_gain >= 0, "descent_rate_gain",
             "must be >= 0 [1/s] (0: no descent rows)")
        need(math.isfinite(self.descent_brake_share) and 0 <= self.descent_brake_share <= 1
             and (self.descent_brake_share == 0 or (self.descent_rate_gain > 0 and self.thrust_margin > 0)),
             "descent_brake_share", "must be in [0, 1] and needs descent_rate_gain > 0 (its rows) and "
             "thrust_margin > 0 (the lift it brakes with); 0: off")
        need(self.descent_slack in ("stage", "own"), "descent_slack", "must be 'stage' or 'own'")
        need(not self.tilt_yields_to_braking or self.thrust_margin > 0, "tilt_yields_to_braking",
             "needs thrust_margin > 0 (the lift-limited tilt it tightens)")
        need(self.descent_slack == "stage" or (self.descent_rate_gain > 0 and (
            self.terminal_rows == "none" or (self.terminal_rows == "auto" and self.constraint_horizon < self.horizon))),
            "descent_slack", "'own' needs descent_rate_gain > 0 and no terminal rows (eps2 is theirs otherwise)")
        need(math.isfinite(self.altitude_error_limit_m) and self.altitude_error_limit_m >= 0,
             "altitude_error_limit_m", "must be >= 0 [m] (0: the altitude reference as given)")
        need(math.isfinite(self.slack_linear_weight) and self.slack_linear_weight >= 0, "slack_linear_weight",
             "must be >= 0")
        need(len(self.acceleration_limits) == 4 and all(math.isfinite(a) and a >= 0 for a in self.acceleration_limits),
             "acceleration_limits", "must be 4 finite numbers >= 0 (0: no rows for that channel)")
        need(math.isfinite(self.sink_acceleration_limit_mps2) and self.sink_acceleration_limit_mps2 >= 0
             and (self.sink_acceleration_limit_mps2 == 0 or self.acceleration_limits[3] > 0),
             "sink_acceleration_limit_mps2", "must be >= 0 [m/s^2] and needs acceleration_limits[3] > 0 (the vertical "
             "rows); 0: the downward row at acceleration_limits[3]")
        need(math.isfinite(self.braking_acceleration_limit_mps2) and self.braking_acceleration_limit_mps2 >= 0
             and (self.braking_acceleration_limit_mps2 == 0 or self.acceleration_limits[3] > 0),
             "braking_acceleration_limit_mps2", "must be >= 0 [m/s^2] and needs acceleration_limits[3] > 0 (the "
             "climb rows); 0: the climb rows at acceleration_limits[3] while sinking too")
        need(math.isfinite(self.braking_blend_speed_mps) and self.braking_blend_speed_mps > 0,
             "braking_blend_speed_mps", "must be > 0 [m/s]")
        settled = self.settled_climb_acceleration_limit_mps2
        need(math.isfinite(settled) and settled >= 0 and (settled == 0 or self.acceleration_limits[3] > 0),
             "settled_climb_acceleration_limit_mps2", "must be >= 0 [m/s^2] and needs acceleration_limits[3] > 0 "
             "(the climb rows); 0: the climb rows at acceleration_limits[3] however the attitude is")
        need(math.isfinite(self.climb_settle_band_rad) and self.climb_settle_band_rad > 0,
             "climb_settle_band_rad", "must be > 0 [rad]")
        need(math.isfinite(self.takeoff_altitude_m) and self.takeoff_altitude_m >= 0, "takeoff_altitude_m",
             "must be >= 0 (0: no landed phase)")
        need(math.isfinite(self.takeoff_tilt_rate_radps) and self.takeoff_tilt_rate_radps > 0,
             "takeoff_tilt_rate_radps", "must be > 0")
        need(math.isfinite(self.tilt_reference_lead_s) and 0 <= self.tilt_reference_lead_s <= 1.0,
             "tilt_reference_lead_s", "must be in [0, 1] [s] (0: the references as given)")
        need(math.isfinite(self.takeoff_climb_accel_mps2) and 0 <= self.takeoff_climb_accel_mps2
             and (self.acceleration_limits[3] == 0 or self.takeoff_climb_accel_mps2 <= self.acceleration_limits[3]),
             "takeoff_climb_accel_mps2", "must be in [0, acceleration_limits[3]] (0: no take-off limit)")
        need(math.isfinite(self.thrust_margin) and 0 <= self.thrust_margin <= 0.99, "thrust_margin",
             "must be in [0, 0.99] (0: tilt limits not tightened)")
        need(math.isfinite(self.design_voltage_v) and self.design_voltage_v > 0, "design_voltage_v", "must be > 0 V")

    def soft_row_stages(self) -> list[int]:
        """The prediction stages that carry the soft state rows (Ncy of them)."""
        if self.soft_stages == "first":
            return list(range(self.constraint_horizon))
        stages = np.unique(np.round(np.geomspace(1, self.horizon, self.constraint_horizon)).astype(int))
        # geometric spacing repeats small stages: fill from the front with the next free ones
        free = [k for k in range(1, self.horizon + 1) if k not in stages]
        return sorted({*stages.tolist(), *free[:self.constraint_horizon - len(stages)]})


@dataclass(frozen=True)
class PredictionModel:
    """Discrete eq. 3 in normalised inputs: x+ = A x + B u_n + E d, d = acceleration disturbances."""

    A: np.ndarray
    B: np.ndarray            # per normalised input
    E: np.ndarray            # (8, 4): d = [roll, pitch, yaw, vertical] accelerations [rad/s^2, m/s^2]
    mv_trim: np.ndarray      # MV at hover, 14 V [(RPS)^2]
    mv_half_range: np.ndarray
    mv_min: np.ndarray
    mv_max: np.ndarray
    B_accel: np.ndarray = None  # (4, 6) eq. 3 accelerations (roll, pitch, yaw, vertical) per normalised input

    def mv_from_normalised(self, u_n: np.ndarray) -> np.ndarray:
        return self.mv_trim + self.mv_half_range * u_n

    def normalised_from_mv(self, mv: np.ndarray) -> np.ndarray:
        return (np.asarray(mv) - self.mv_trim) / self.mv_half_range


def prediction_model(vehicle, sample_time_s: float) -> PredictionModel:
    """Exact ZOH discretisation of eq. 3 (``vehicle``: sixton_core.vehicle.VehicleParams)."""
    from sixton_core.vehicle import linear_model

    A_c, B_c = linear_model(vehicle)
    gain = vehicle.battery_gain(vehicle.nominal_voltage_v)   # actual (RPS)^2 per MV at 14 V
    mv_min, mv_max = vehicle.mv_limits()
    trim = vehicle.hover_mv(vehicle.nominal_voltage_v)
    half = (mv_max - mv_min) / 2
    E_c = np.zeros((N_X, 4))
    E_c[list(ACCEL_ROWS), range(4)] = 1.0
    B_n = B_c * gain * half                                  # per normalised input
    n = N_X + N_U + 4
    M = np.zeros((n, n))
    M[:N_X, :N_X], M[:N_X, N_X:N_X + N_U], M[:N_X, N_X + N_U:] = A_c, B_n, E_c
    Md = expm(M * sample_time_s)
    return PredictionModel(A=Md[:N_X, :N_X], B=Md[:N_X, N_X:N_X + N_U], E=Md[:N_X, N_X + N_U:],
                           mv_trim=trim, mv_half_range=half, mv_min=mv_min, mv_max=mv_max,
                           B_accel=B_n[list(ACCEL_ROWS)].copy())


@dataclass(frozen=True)
class LagPrediction:
    """x(k + n) = A x + B u + E d + V v: the model stepped n periods with the input u, the
    disturbance d and the angle drift v held (MpcSettings.lag_compensation_steps)."""

    A: np.ndarray  # (8, 8)
    B: np.ndarray  # (8, 6) per normalised input
    E: np.ndarray  # (8, 4)
    V: np.ndarray  # (8, 3) angle drift [rad/s] on phi, theta, psi

    def predict(self, x, u, d, v) -> np.ndarray:
        return self.A @ x + self.B @ u + self.E @ d + self.V @ v

    def fold(self, on_x, on_d, on_u=None, on_v=None) -> tuple:
        """The gains on (x, d, u, v) of an affine map that takes the predicted state in x's
        place: on_x predict(x, u, d, v) + on_d d + on_u u + on_v v (on_u None: no u term of its
        own; on_v None: no v, and None returned for it)."""
        on_u = on_x @ self.B if on_u is None else on_u + on_x @ self.B
        return (on_x @ self.A, on_d + on_x @ self.E, on_u, None if on_v is None else on_v + on_x @ self.V)


def lag_prediction(model: PredictionModel, steps: int, sample_time_s: float) -> LagPrediction:
    """The LagPrediction of ``steps`` periods: sum_j A^j (B u + E d + P v), P puts Ts v on the angles."""
    P = np.zeros((N_X, 3))
    P[[0, 2, 4], [0, 1, 2]] = sample_time_s
    A, B, E, V = np.eye(N_X), np.zeros_like(model.B), np.zeros_like(model.E), np.zeros_like(P)
    for _ in range(steps):
        A, B, E, V = model.A @ A, model.A @ B + model.B, model.A @ E + model.E, model.A @ V + P
    return LagPrediction(A=A, B=B, E=E, V=V)


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """W(phi, theta) of eta_dot = W w: ZYX Euler rates from body rates w = (p, q, r) [rad/s]."""
    sp, cp, ct, tt = math.sin(phi), math.cos(phi), math.cos(theta), math.tan(theta)
    return np.array([[1.0, sp * tt, cp * tt], [0.0, cp, -sp], [0.0, sp / ct, cp / ct]])


def body_rates(phi: float, theta: float, euler_rates: np.ndarray) -> np.ndarray:
    """w = W^-1 eta_dot [rad/s] (ZYX Euler angles [rad], their rates [rad/s])."""
    sp, cp, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    return np.array([[1.0, 0.0, -st], [0.0, cp, sp * ct], [0.0, -sp, cp * ct]]) @ np.asarray(euler_rates)


@dataclass(frozen=True)
class RigidBodyTerms:
    """What eq. 3 leaves out at a measured state, for the "body" kinematics (eq. 4's f, held over
    the horizon): the state with body rates in place of the Euler rates, the Euler rates' excess
    over the body rates v = eta_dot - w (an angle drift [rad/s]), and the acceleration drift
    d = [gyroscopic -J^-1 (w x J w) [rad/s^2]; lift lost to tilt g (cos phi cos theta - 1) [m/s^2]]
    at trim thrust."""

    state: np.ndarray        # (8,) phi, p, theta, q, psi, r, h, h_dot
    angle_drift: np.ndarray  # (3,) v [rad/s] on phi, theta, psi
    accel_drift: np.ndarray  # (4,)


def rigid_body_terms(x: np.ndarray, inertia_kgm2: np.ndarray, gravity_mps2: float) -> RigidBodyTerms:
    """RigidBodyTerms of the measured state x = [phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot].

    Why: a yaw turn at 15 degrees of roll and pitch moves the Euler roll and pitch through W(eta)
    (20 % roll overshoot on the eq. 7 step from hover with the hover kinematics, measured in
    scripts/bench_flight.py), and pitching at 0.5 rad of roll moves the heading; the body rates
    obey eq. 3's torques exactly, the Euler angles follow them through W."""
    # scalar arithmetic: the per-step cost of the flight profile (scripts/bench_campaign.py
    # measures it); the same products and sums as body_rates and np.cross
    phi, theta = float(x[0]), float(x[2])
    phi_dot, theta_dot, psi_dot = float(x[1]), float(x[3]), float(x[5])
    sp, cp, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    p = phi_dot - st * psi_dot
    q = cp * theta_dot + sp * ct * psi_dot
    r = -sp * theta_dot + cp * ct * psi_dot
    jx, jy, jz = (float(v) for v in inertia_kgm2)
    hx, hy, hz = jx * p, jy * q, jz * r
    accel = np.array([-(q * hz - r * hy) / jx, -(r * hx - p * hz) / jy, -(p * hy - q * hx) / jz,
                      gravity_mps2 * (cp * ct - 1.0)])
    state = np.array(x, dtype=float)
    state[1], state[3], state[5] = p, q, r
    w = np.array([p, q, r])
    eta_dot = np.array([phi_dot, theta_dot, psi_dot])
    return RigidBodyTerms(state=state, angle_drift=eta_dot - w, accel_drift=accel)


def null_space(B: np.ndarray) -> np.ndarray:
    """(6, 2) orthonormal basis of the input directions that move no state (eq. 3: 6 rotors, 4 DOF)."""
    _, sv, vt = np.linalg.svd(B[list(ACCEL_ROWS)])
    return vt[len(sv):].T


@dataclass
class CondensedQP:
    """min 1/2 w'Hw + c'w s.t. Gw <= b with c, b affine in (x0, r, d, u_prev)."""

    H: np.ndarray
    G: np.ndarray
    c_x: np.ndarray
    c_r: np.ndarray
    c_d: np.ndarray
    c_u: np.ndarray
    b0: np.ndarray
    b_x: np.ndarray
    b_d: np.ndarray
    n_inputs: int                  # 6 * Nu
    c0: np.ndarray | None = None   # constant part of c (the slacks' linear penalty)
    tilt_axis: np.ndarray | None = None  # per row: 0 a |phi| row, 1 a |theta| row, -1 neither
    b_lift: np.ndarray | None = None  # (m,) b per m/s^2 of the lift drift (RigidBodyTerms.accel_drift[3])
    climb_rows: np.ndarray | None = None  # indices of the rows h_dd(u) <= limit (acceleration_limits[3])
    descent_rows: np.ndarray | None = None  # indices of the soft rows h_dot >= -kappa (h - h_min) (descent_rate_gain)
    c_v: np.ndarray | None = None    # (n, 3) c per rad/s of angle drift (RigidBodyTerms.angle_drift)
    # (n, N) c per rad of stage k's yaw reference away from r's (yaw_preview), and (n, N, 3) per
    # rad/s of its body-rate references p, q, r away from r's
    c_yaw: np.ndarray | None = None
    c_rate: np.ndarray | None = None
    c_tilt: np.ndarray | None = None  # (n, N, 2) per rad of stage k's roll, pitch reference away from r's
    b_v: np.ndarray | None = None    # (m, 3) b per rad/s of angle drift
    row_kinds: list = field(default_factory=list)  # "hard", "soft", "terminal", "slack" per row
    # prediction pieces, for tests and for reading the plan
    Phi: np.ndarray | None = None  # (N*8, 8): stacked x(1..N) from x0
    Gam: np.ndarray | None = None  # (N*8, 6*Nu)
    Psi: np.ndarray | None = None  # (N*8, 4)

    @property
    def n_var(self) -> int:
        return self.H.shape[0]

    @property
    def n_con(self) -> int:
        return self.G.shape[0]

    def linear_term(self, x0, r, d, u_prev, angle_drift=None) -> np.ndarray:
        c = self.c_x @ x0 + self.c_r @ r + self.c_d @ d + self.c_u @ u_prev
        if angle_drift is not None and self.c_v is not None:
            c = c + self.c_v @ angle_drift
        return c if self.c0 is None else c + self.c0

    def bounds(self, x0, d, lift_drift: float = 0.0, angle_drift=None) -> np.ndarray:
        """b of this step; ``lift_drift`` [m/s^2]: the lift a tilt costs (<= 0), which shifts the
        upward acceleration rows so that they bound the net acceleration; ``angle_drift``: v."""
        b = self.b0 + self.b_x @ x0 + self.b_d @ d
        if angle_drift is not None and self.b_v is not None:
            b = b + self.b_v @ angle_drift
        return b if self.b_lift is None else b + self.b_lift * lift_drift


def reference_matrix(settings: MpcSettings) -> np.ndarray:
    """(N*8, 8) map from the reference r = [phi, phi_dot, ..., h, h_dot] to the stage references."""
    N, Ts = settings.horizon, settings.sample_time_s
    rows = []
    for k in range(1, N + 1):
        block = np.eye(N_X)
        if settings.reference_extrapolation:
            for pos in (0, 2, 4, 6):
                block[pos, pos + 1] = k * Ts
        rows.append(block)
    return np.vstack(rows)


@dataclass
class _Prediction:
    """The stacked prediction x(1..N) = Phi x0 + Gam w + Psi d + Psi_v v (eq. 6's condensing)."""

    Phi: np.ndarray
    Gam: np.ndarray
    Psi: np.ndarray
    Psi_v: np.ndarray

    def stage(self, k: int):
        """(Sx, Sg, Sd, Sv) of x(k); k = 0 is the measured state (no dependence on w)."""
        if k == 0:
            n_inputs = self.Gam.shape[1]
            return np.eye(N_X), np.zeros((N_X, n_inputs)), np.zeros((N_X, 4)), np.zeros((N_X, 3))
        rows = slice((k - 1) * N_X, k * N_X)
        return self.Phi[rows], self.Gam[rows], self.Psi[rows], self.Psi_v[rows]


def _predict(model: PredictionModel, settings: MpcSettings) -> _Prediction:
    """Phase 1: x(k) = A^k x0 + sum_j A^(k-1-j) (B u(j) + E d), u(j) = u(min(j // move_block_steps,
    Nu-1)); a constant angle drift v adds k Ts v to the angles of stage k (kinematics "body")."""
    N, Nu = settings.horizon, settings.control_horizon
    A, B, E = model.A, model.B, model.E
    powers = [np.eye(N_X)]
    for _ in range(N):
        powers.append(A @ powers[-1])
    Phi = np.vstack([powers[k] for k in range(1, N + 1)])
    Gam = np.zeros((N * N_X, N_U * Nu))
    Psi = np.zeros((N * N_X, 4))
    for k in range(1, N + 1):
        rows = slice((k - 1) * N_X, k * N_X)
        for j in range(k):
            block = min(j // settings.move_block_steps, Nu - 1)
            Gam[rows, block * N_U:(block + 1) * N_U] += powers[k - 1 - j] @ B
            Psi[rows] += powers[k - 1 - j] @ E
    Psi_v = np.zeros((N * N_X, 3))
    for k in range(1, N + 1):
        Psi_v[(k - 1) * N_X + np.array([0, 2, 4]), [0, 1, 2]] = k * settings.sample_time_s
    return _Prediction(Phi, Gam, Psi, Psi_v)


def _cost(model: PredictionModel, settings: MpcSettings, pred: _Prediction) -> dict:
    """Phase 2: H and c's affine terms (CondensedQP's fields of those names)."""
    N, Nu = settings.horizon, settings.control_horizon
    nu_tot = N_U * Nu
    nvar = nu_tot + 2
    Wx = np.diag(np.tile(np.square(settings.state_weights), N))
    if settings.terminal_cost == "lqr":
        Wx[-N_X:, -N_X:] += terminal_weight(model, settings)
    Gw = np.hstack([pred.Gam, np.zeros((N * N_X, 2))])
    H = 2 * Gw.T @ Wx @ Gw
    H[:nu_tot, :nu_tot] += 2 * settings.input_weight**2 * np.eye(nu_tot)
    null = null_space(model.B)
    H[:nu_tot, :nu_tot] += 2 * settings.null_space_weight**2 * np.kron(np.eye(Nu), null @ null.T)
    # increments: du(0) = u(0) - u_prev, du(k) = u(k) - u(k-1)
    D = np.eye(nu_tot) - np.eye(nu_tot, k=-N_U)
    H[:nu_tot, :nu_tot] += 2 * settings.input_rate_weight**2 * D.T @ D
    H[nu_tot, nu_tot] += 2 * settings.rho_stage
    H[nu_tot + 1, nu_tot + 1] += 2 * settings.rho_terminal
    H = (H + H.T) / 2
    c_stage = -2 * Gw.T @ Wx          # c per stage reference, stages 1..N
    c_u = np.zeros((nvar, N_U))
    c_u[:N_U] = -2 * settings.input_rate_weight**2 * np.eye(N_U)
    c_v = 2 * Gw.T @ Wx @ pred.Psi_v
    c0 = None
    if settings.slack_linear_weight > 0:
        c0 = np.zeros(nvar)
        c0[nu_tot:] = settings.slack_linear_weight
    return {"H": H, "c_x": 2 * Gw.T @ Wx @ pred.Phi, "c_d": 2 * Gw.T @ Wx @ pred.Psi,
            "c_r": c_stage @ reference_matrix(settings), "c_u": c_u, "c0": c0,
            "c_v": c_v if settings.kinematics == "body" else None,
            "c_yaw": c_stage[:, 4::N_X],
            "c_tilt": np.stack([c_stage[:, 0::N_X], c_stage[:, 2::N_X]], axis=2),
            "c_rate": np.stack([c_stage[:, 1::N_X], c_stage[:, 3::N_X], c_stage[:, 5::N_X]], axis=2)}


def _check_acceleration_limits(model: PredictionModel, settings: MpcSettings) -> None:
    """A limit at or above the most the rotors can give the channel within their hard limits,
    each way, could never bind (a yaw limit of 2.5 rad/s^2 on this coaxial's 1.65 / 2.23 looks
    like a priority and is none): MpcConfigError naming it."""
    u_lo, u_hi = model.normalised_from_mv(model.mv_min), model.normalised_from_mv(model.mv_max)
    channel_names = ("roll [rad/s^2]", "pitch [rad/s^2]", "yaw [rad/s^2]", "vertical [m/s^2]")
    for row_axis, (accel, row_limit) in enumerate(zip(model.B_accel, settings.acceleration_limits, strict=True)):
        up = np.maximum(accel * u_lo, accel * u_hi).sum()
        down = -np.minimum(accel * u_lo, accel * u_hi).sum()
        if row_limit > 0 and row_limit >= max(up, down):
            raise MpcConfigError(
                f"MPC setting 'acceleration_limits' [{row_axis}] = {row_limit:g} is at or above what the rotors can "
                f"give the {channel_names[row_axis]} channel within their hard limits ({up:.3g} one way, "
                f"{down:.3g} the other): its rows could never bind; 0 leaves them out")
        if row_axis == 3 and settings.settled_climb_acceleration_limit_mps2 >= up:
            raise MpcConfigError(
                f"MPC setting 'settled_climb_acceleration_limit_mps2' = "
                f"{settings.settled_climb_acceleration_limit_mps2:g} is at or above the most the rotors can lift the "
                f"vehicle within their hard limits ({up:.3g} m/s^2): the climb rows could never bind once settled; "
                "0 keeps them at acceleration_limits[3]")
        if row_axis == 3 and settings.braking_acceleration_limit_mps2 >= up:
            raise MpcConfigError(
                f"MPC setting 'braking_acceleration_limit_mps2' = {settings.braking_acceleration_limit_mps2:g} is at "
                f"or above the most the rotors can lift the vehicle within their hard limits ({up:.3g} m/s^2): "
                "the climb rows could never bind while sinking; 0 keeps them at acceleration_limits[3]")
        if row_axis == 3 and settings.sink_acceleration_limit_mps2 >= down:
            raise MpcConfigError(
                f"MPC setting 'sink_acceleration_limit_mps2' = {settings.sink_acceleration_limit_mps2:g} is at or "
                f"above the most the rotors can sink the vehicle within their hard limits ({down:.3g} m/s^2): its "
                "row could never bind; 0 keeps it at acceleration_limits[3]")


class _Rows:
    """Phase 3: the constraint rows G w <= b0 + b_x x0 + b_d d (+ b_v v, + b_lift lift drift),
    row by row, with what each row is (row_kinds) and the rows the step moves (tilt, climb,
    descent)."""

    def __init__(self, model: PredictionModel, settings: MpcSettings, pred: _Prediction):
        self.settings, self.pred = settings, pred
        self.B_accel = model.B_accel
        self.nu_tot = N_U * settings.control_horizon
        self.nvar = self.nu_tot + 2
        self.G, self.b0, self.bx, self.bd, self.kinds, self.bv = [], [], [], [], [], {}
        self.axes: dict[int, int] = {}
        self.lift: dict[int, float] = {}
        self.climb: list[int] = []
        self.descent: list[int] = []
        self.u_lo = model.normalised_from_mv(model.mv_min)
        self.u_hi = model.normalised_from_mv(model.mv_max)
        # soft state rows: sel @ x(k) <= limit + eps; the descent envelope h_dot >= -kappa (h - h_min),
        # a sink rate the vehicle can still brake from before the ground (h_min) with the lift it has
        kappa = settings.descent_rate_gain
        self.sel = np.zeros((6, N_X))
        self.sel[0, 0], self.sel[1, 0], self.sel[2, 2], self.sel[3, 2], self.sel[4, 6] = 1, -1, 1, -1, -1
        self.sel[5, 6], self.sel[5, 7] = -kappa, -1
        self.limit = np.array([settings.max_tilt_rad] * 4
                              + [-settings.min_altitude_m, -kappa * settings.min_altitude_m])
        self.stage_rows = range(6) if kappa > 0 else range(5)

    def _add(self, row: np.ndarray, bound: float, kind: str, bx=None, bd=None) -> int:
        self.G.append(row)
        self.b0.append(bound)
        self.bx.append(np.zeros(N_X) if bx is None else bx)
        self.bd.append(np.zeros(4) if bd is None else bd)
        self.kinds.append(kind)
        return len(self.G) - 1

    def hard(self, block: int) -> None:
        """The rotors' hard limits on input block ``block``."""
        for i in range(N_U):
            for sign, bound in ((1.0, self.u_hi[i]), (-1.0, -self.u_lo[i])):
                row = np.zeros(self.nvar)
                row[block * N_U + i] = sign
                self._add(row, bound, "hard")

    def acceleration(self, block: int) -> None:
        """The channel's eq. 3 acceleration of the input block within +-limit (downwards within
        sink_acceleration_limit_mps2 if set): hard, like the rotor rows. Upwards the limit is on
        the net acceleration: the lift a tilt costs (the coupling drift, <= 0) is added to what the
        rotors may give (a tilted hover still climbs)."""
        for channel, (accel, limit) in enumerate(zip(self.B_accel, self.settings.acceleration_limits, strict=True)):
            if limit <= 0:
                continue
            for sign in (1.0, -1.0):
                row = np.zeros(self.nvar)
                row[block * N_U:(block + 1) * N_U] = sign * accel
                sink = channel == 3 and sign < 0 and self.settings.sink_acceleration_limit_mps2 > 0
                index = self._add(row, self.settings.sink_acceleration_limit_mps2 if sink else limit, "hard")
                if channel == 3 and sign > 0:
                    self.climb.append(index)
                    if self.settings.kinematics == "body":
                        self.lift[index] = -1.0

    def state(self, k: int, slack_col: int, kind: str, which=None) -> None:
        """The soft state rows of stage ``k`` on slack column ``slack_col`` (the descent row on its
        own slack with descent_slack "own")."""
        Sx, Sg, Sd, Sv = self.pred.stage(k)
        for i in self.stage_rows if which is None else which:
            own = i == 5 and self.settings.descent_slack == "own"
            row = np.zeros(self.nvar)
            row[:self.nu_tot] = self.sel[i] @ Sg
            row[self.nu_tot + 1 if own else slack_col] = -1.0
            index = self._add(row, self.limit[i], "descent" if own else kind, -self.sel[i] @ Sx, -self.sel[i] @ Sd)
            self.bv[index] = -self.sel[i] @ Sv
            if i < 4:
                self.axes[index] = i // 2
            if i == 5:
                self.descent.append(index)

    def slack_signs(self) -> None:
        """eps >= 0."""
        for col in (self.nu_tot, self.nu_tot + 1):
            row = np.zeros(self.nvar)
            row[col] = -1.0
            self._add(row, 0.0, "slack")

    def fields(self) -> dict:
        """CondensedQP's constraint fields."""
        n = len(self.G)
        tilt_axis = np.full(n, -1)
        tilt_axis[list(self.axes)] = list(self.axes.values())
        b_v = None
        if self.settings.kinematics == "body":
            b_v = np.zeros((n, 3))
            for row, value in self.bv.items():
                b_v[row] = value
        b_lift = None
        if self.lift:
            b_lift = np.zeros(n)
            b_lift[list(self.lift)] = list(self.lift.values())
        return {"G": np.array(self.G), "b0": np.array(self.b0), "b_x": np.array(self.bx), "b_d": np.array(self.bd),
                "tilt_axis": tilt_axis, "b_v": b_v, "b_lift": b_lift, "row_kinds": self.kinds,
                "climb_rows": np.array(self.climb, dtype=int), "descent_rows": np.array(self.descent, dtype=int)}


def condense(model: PredictionModel, settings: MpcSettings) -> CondensedQP:
    """Build the QP of eq. 6 from the prediction model and the settings, in phases: the
    prediction, the cost, the constraint rows."""
    settings.validate()
    Nu, Ncy = settings.control_horizon, settings.constraint_horizon
    pred = _predict(model, settings)
    cost = _cost(model, settings, pred)
    _check_acceleration_limits(model, settings)
    rows = _Rows(model, settings, pred)
    emitted_blocks = set()
    # the input blocks the constraint horizon reaches, then every other move the plan holds: a
    # command the rotors must be able to give (a move no stage reaches, Nu > 1 with move blocking,
    # gets its hard rows too, else the plan counts on thrust beyond the rotors' limits and the
    # first move waits for it)
    blocks = [min(k // settings.move_block_steps, Nu - 1) for k in range(Ncy)] + list(range(Nu))
    for i, block in enumerate(blocks):
        if block in emitted_blocks and (i >= Ncy or settings.remove_redundant_rows):
            continue
        rows.hard(block)
        rows.acceleration(block)
        emitted_blocks.add(block)
    nu_tot = rows.nu_tot
    for k in settings.soft_row_stages():
        rows.state(k, nu_tot, "soft")
    if settings.terminal_rows == "altitude" or (settings.terminal_rows == "auto" and Ncy == settings.horizon):
        rows.state(settings.horizon, nu_tot + 1, "terminal", which=[4])
    rows.slack_signs()
    return CondensedQP(**cost, **rows.fields(), n_inputs=nu_tot, Phi=pred.Phi, Gam=pred.Gam, Psi=pred.Psi)


def descent_bound_shift(height_m: float, gain_per_s: float, brake_accel_mps2: float,
                        floor_height_m: float | None = None) -> float:
    """What the descent rows' b moves by (<= 0) so that at the present height above the ground
    ``height_m`` [m] they ask h_dot >= -min(gain h, sqrt(2 a f)) [m/s] (descent_brake_share):
    the linear rows' -gain (h - h_min) with the sink rate braking at a [m/s^2] stops from within
    f, the height above the floor (``floor_height_m``, default the ground: f = h); at or below the
    floor no sink at all."""
    if brake_accel_mps2 <= 0 or height_m <= 0:
        return 0.0
    f = height_m if floor_height_m is None else floor_height_m
    return min(0.0, math.sqrt(2 * brake_accel_mps2 * max(f, 0.0)) - gain_per_s * height_m)


def braking_climb_shift(settings: MpcSettings, climb_rate_mps: float) -> float:
    """What the climb rows' b moves by while the vehicle sinks at -``climb_rate_mps`` [m/s]: from
    0 at h_dot >= 0 to the braking limit less the climb's [m/s^2] at h_dot <= -braking_blend_speed_mps,
    linear in between (braking_acceleration_limit_mps2; 0 with that setting 0)."""
    if settings.braking_acceleration_limit_mps2 <= 0:
        return 0.0
    share = min(1.0, max(0.0, -climb_rate_mps / settings.braking_blend_speed_mps))
    return share * (settings.braking_acceleration_limit_mps2 - settings.acceleration_limits[3])


def settled_climb_shift(settings: MpcSettings, roll_error_rad: float, pitch_error_rad: float, yaw_error_rad: float,
                        yaw_rate_reference_radps: float, climb_rate_mps: float) -> float:
    """What the climb rows' b moves by once the attitude has arrived (settled_climb_acceleration_
    limit_mps2): the settled limit less the climb's, times the share of the band the roll, pitch and
    yaw errors (the heading's against the one given, before the landed phase holds it and the yaw
    limiter, which may hold its reference while the rotors are busy) and the yaw reference rate
    over 1 s leave [rad], times the share of the braking blend speed the sink leaves; 0 with the
    setting 0."""
    if settings.settled_climb_acceleration_limit_mps2 <= 0:
        return 0.0
    demand = max(abs(roll_error_rad), abs(pitch_error_rad), abs(yaw_error_rad), abs(yaw_rate_reference_radps) * 1.0)
    settled = min(1.0, max(0.0, 1 - demand / settings.climb_settle_band_rad))
    rising = min(1.0, max(0.0, 1 + climb_rate_mps / settings.braking_blend_speed_mps))
    return settled * rising * (settings.settled_climb_acceleration_limit_mps2 - settings.acceleration_limits[3])


def descent_brake_accel(share: float, cos_min: float, thrust_margin: float, cos_tilt: float,
                        gravity_mps2: float) -> float:
    """The deceleration [m/s^2] the braking curve plans with: ``share`` of what the rotors at full
    thrust give upwards beyond the weight at the tilt's cosine ``cos_tilt`` (cos phi cos theta),
    full thrust known from ``cos_min`` = (1 + thrust_margin) m g / full thrust (lift_cos_min at
    the measured voltage); never below 0."""
    return max(0.0, share * gravity_mps2 * ((1 + thrust_margin) * cos_tilt / cos_min - 1))


BRAKING_HEIGHT_FLOOR_M = 0.05   # braking_cos_min's least height: a sink at the ground asks no infinite lift


def braking_cos_min(cos_min: float, climb_rate_mps: float, height_m: float, gravity_mps2: float) -> float:
    """The lift-limited tilt's cosine (lift_cos_min's ``cos_min``) tightened so that full thrust
    also gives the deceleration v^2 / (2 h) that stops a sink of v = -climb_rate [m/s] within the
    height h [m] above the ground (at least BRAKING_HEIGHT_FLOOR_M); at most 1 (level)."""
    need = stopping_deceleration(climb_rate_mps, height_m, BRAKING_HEIGHT_FLOOR_M)
    return min(1.0, cos_min * (1 + need / gravity_mps2))


def lift_limited_tilt(reference_tilt: np.ndarray, max_tilt_rad: float, cos_min: float,
                      floor_rad: float = 0.05) -> np.ndarray:
    """Per-axis tilt limits [phi, theta] [rad] within max_tilt_rad such that cos(phi) cos(theta)
    >= cos_min at the limits: the tilt at which the rotors at full speed still lift the vehicle
    with the chosen margin. The budget is shared in proportion to the reference's tilts (each at
    least floor_rad), so a roll-only set-point keeps the roll range."""
    want = np.maximum(np.minimum(np.abs(np.asarray(reference_tilt, dtype=float)), max_tilt_rad), floor_rad)
    limits = np.full(2, max_tilt_rad)
    if math.cos(want[0]) * math.cos(want[1]) < cos_min:
        limits = np.minimum(lift_tilt_scale(want[0], want[1], cos_min) * want, max_tilt_rad)
    # and neither axis alone beyond what lift allows
    return np.minimum(limits, math.acos(min(1.0, cos_min)))


def input_weight_matrix(model: PredictionModel, settings: MpcSettings) -> np.ndarray:
    """(6, 6) weight of one normalised input in the stage cost (deviation, null space, increment)."""
    null = null_space(model.B)
    return (settings.input_weight**2 + settings.input_rate_weight**2) * np.eye(N_U) \
        + settings.null_space_weight**2 * null @ null.T


def terminal_weight(model: PredictionModel, settings: MpcSettings) -> np.ndarray:
    """P of the infinite-horizon LQR of the same model and weights (the cost-to-go after x(N)):
    P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q with Q = diag(W^2), R the input weight (increments
    counted as deviations: after the horizon the LQR's inputs settle at trim)."""
    Q = np.diag(np.square(settings.state_weights))
    return solve_discrete_are(model.A, model.B, Q, input_weight_matrix(model, settings))
