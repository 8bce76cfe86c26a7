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
    constraint_horizon: int = 5       # Ncy
    sample_time_s: float = 0.01       # Ts
    state_weights: tuple = (10.0, 0.1, 10.0, 0.1, 20.0, 1.0, 10.0, 0.5)  # W_phi ... W_h_dot (paper)
    null_space_weight: float = 1.0    # w_null on the inputs' null-space component (moves no state)
    input_weight: float = 0.0         # w_u on the whole normalised deviation from trim
    # w_du on normalised increments (the P_z du term of eq. 4). 1: measured (scripts/bench_shaping.py),
    # GPAD's warm-started p99 drops from 66 to 41 iterations, max 129 -> 78 (slew shaping)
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
    takeoff_altitude_m: float = 0.0   # > 0: below this h, level tilt references and the observer held
    takeoff_tilt_rate_radps: float = 1.0  # after lift-off the tilt references return at this rate [rad/s]
    coupling_feedforward: bool = False  # eq. 4's f: the Euler-rate coupling and tilt lift loss of the state
    euler_input_map: bool = False     # command the body torques that give the planned Euler roll/pitch accelerations
    thrust_margin: float = 0.0        # > 0: tilt limits tightened to keep (1 + margin) x weight of lift
    design_voltage_v: float = 11.9    # the battery voltage that lift is kept at [V] (paper's low)

    def validate(self) -> None:
        def need(cond: bool, name: str, text: str) -> None:
            if not cond:
                raise MpcConfigError(f"MPC setting '{name}' {text} (got {getattr(self, name)!r})")

        need(isinstance(self.horizon, int) and 1 <= self.horizon <= 200, "horizon", "must be an int in 1..200")
        need(isinstance(self.control_horizon, int) and 1 <= self.control_horizon <= self.horizon,
             "control_horizon", "must be an int in 1..horizon")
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
        need(math.isfinite(self.slack_linear_weight) and self.slack_linear_weight >= 0, "slack_linear_weight",
             "must be >= 0")
        need(len(self.acceleration_limits) == 4 and all(math.isfinite(a) and a >= 0 for a in self.acceleration_limits),
             "acceleration_limits", "must be 4 finite numbers >= 0 (0: no rows for that channel)")
        need(math.isfinite(self.takeoff_altitude_m) and self.takeoff_altitude_m >= 0, "takeoff_altitude_m",
             "must be >= 0 (0: no landed phase)")
        need(math.isfinite(self.takeoff_tilt_rate_radps) and self.takeoff_tilt_rate_radps > 0,
             "takeoff_tilt_rate_radps", "must be > 0")
        need(math.isfinite(self.thrust_margin) and 0 <= self.thrust_margin < 1, "thrust_margin",
             "must be in [0, 1) (0: tilt limits not tightened)")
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
    """Exact ZOH discretisation of eq. 3 (``vehicle``: sixton_sim.vehicle.VehicleParams)."""
    from sixton_sim.vehicle import linear_model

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


def coupling_accelerations(x: np.ndarray, inertia_kgm2: np.ndarray, gravity_mps2: float) -> np.ndarray:
    """What eq. 3 leaves out at state x, as the accelerations of d (roll, pitch, yaw [rad/s^2],
    vertical [m/s^2]) with the rotors at trim: the affine term f of eq. 4, held over the horizon.

    Eq. 3 takes the Euler accelerations for the body ones (exact at hover). Away from it,
    eta_dd = W(eta) w_dot + W_dot w with w = W^-1 eta_dot (ZYX Euler angles, body rates
    w [rad/s]) and J w_dot = tau - w x J w: at zero torque the remainder is the drift below. A yaw
    turn while rolled and pitched drives roll and pitch through it (the eq. 7 step: 20 % roll
    overshoot without it, measured in scripts/bench_flight.py). Vertically, thrust tilted by
    (phi, theta) lifts cos(phi) cos(theta) of itself: at trim that is g (cos phi cos theta - 1).
    """
    phi, phi_dot, theta, theta_dot, _, psi_dot = x[:6]
    sp, cp, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    tt = st / ct
    W = np.array([[1.0, sp * tt, cp * tt], [0.0, cp, -sp], [0.0, sp / ct, cp / ct]])
    eta_dot = np.array([phi_dot, theta_dot, psi_dot])
    w = np.array([[1.0, 0.0, -st], [0.0, cp, sp * ct], [0.0, -sp, cp * ct]]) @ eta_dot
    dW_dphi = np.array([[0.0, cp * tt, -sp * tt], [0.0, -sp, -cp], [0.0, cp / ct, -sp / ct]])
    dW_dtheta = np.array([[0.0, sp / ct**2, cp / ct**2], [0.0, 0.0, 0.0],
                          [0.0, sp * st / ct**2, cp * st / ct**2]])
    J = np.asarray(inertia_kgm2, dtype=float)
    w_dot = -np.cross(w, J * w) / J
    out = np.empty(4)
    out[:3] = W @ w_dot + (dW_dphi * phi_dot + dW_dtheta * theta_dot) @ w
    out[3] = gravity_mps2 * (cp * ct - 1.0)
    return out


def body_accelerations(x: np.ndarray, euler_accel: np.ndarray) -> np.ndarray:
    """Body angular accelerations [rad/s^2] that give the planned Euler roll and pitch
    accelerations exactly at state x, with the planned yaw acceleration as the body's.

    Eq. 3 takes eta_dd for w_dot; in fact eta_dd = W(eta) w_dot + drift (coupling_accelerations
    has the drift). Solving the roll and pitch rows of W for w_dot_x, w_dot_y keeps a pitch command
    at 0.5 rad of roll from leaking a quarter of itself into roll. W's yaw row is left alone: it
    would ask the body yaw torque to cancel what pitching at a roll angle does to the heading, far
    beyond the rotors' drag torques (~1.5 rad/s^2): tried, the 0.5 rad cases then overshot roll
    by 79 %. That leak is fed forward to the next prediction instead (MpcController)."""
    phi, theta = x[0], x[2]
    sp, cp, tt = math.sin(phi), math.cos(phi), math.tan(theta)
    a_phi, a_theta, a_psi = euler_accel
    w_dot_y = (a_theta + sp * a_psi) / cp
    w_dot_x = a_phi - sp * tt * w_dot_y - cp * tt * a_psi
    return np.array([w_dot_x, w_dot_y, a_psi])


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
    b_lift: np.ndarray | None = None  # (m,) b per m/s^2 of vertical coupling drift (coupling_accelerations[3])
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

    def linear_term(self, x0, r, d, u_prev) -> np.ndarray:
        c = self.c_x @ x0 + self.c_r @ r + self.c_d @ d + self.c_u @ u_prev
        return c if self.c0 is None else c + self.c0

    def bounds(self, x0, d, lift_drift: float = 0.0) -> np.ndarray:
        """b of this step; ``lift_drift`` [m/s^2]: the vertical coupling drift of the state (<= 0),
        which shifts the vertical acceleration rows so that they bound the net acceleration."""
        b = self.b0 + self.b_x @ x0 + self.b_d @ d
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


def condense(model: PredictionModel, settings: MpcSettings) -> CondensedQP:
    """Build the QP of eq. 6 from the prediction model and the settings."""
    settings.validate()
    N, Nu, Ncy = settings.horizon, settings.control_horizon, settings.constraint_horizon
    A, B, E = model.A, model.B, model.E
    nu_tot = N_U * Nu
    nvar = nu_tot + 2
    # x(k) = A^k x0 + sum_j A^(k-1-j) (B u(j) + E d), u(j) = u(min(j, Nu-1))
    powers = [np.eye(N_X)]
    for _ in range(N):
        powers.append(A @ powers[-1])
    Phi = np.vstack([powers[k] for k in range(1, N + 1)])
    Gam = np.zeros((N * N_X, nu_tot))
    Psi = np.zeros((N * N_X, 4))
    for k in range(1, N + 1):
        rows = slice((k - 1) * N_X, k * N_X)
        for j in range(k):
            block = min(j, Nu - 1)
            Gam[rows, block * N_U:(block + 1) * N_U] += powers[k - 1 - j] @ B
            Psi[rows] += powers[k - 1 - j] @ E
    # cost
    Wx = np.diag(np.tile(np.square(settings.state_weights), N))
    if settings.terminal_cost == "lqr":
        Wx[-N_X:, -N_X:] += terminal_weight(model, settings)
    R_stack = reference_matrix(settings)
    Gw = np.hstack([Gam, np.zeros((N * N_X, 2))])
    H = 2 * Gw.T @ Wx @ Gw
    H[:nu_tot, :nu_tot] += 2 * settings.input_weight**2 * np.eye(nu_tot)
    null = null_space(B)
    H[:nu_tot, :nu_tot] += 2 * settings.null_space_weight**2 * np.kron(np.eye(Nu), null @ null.T)
    # increments: du(0) = u(0) - u_prev, du(k) = u(k) - u(k-1)
    D = np.eye(nu_tot) - np.eye(nu_tot, k=-N_U)
    H[:nu_tot, :nu_tot] += 2 * settings.input_rate_weight**2 * D.T @ D
    H[nu_tot, nu_tot] += 2 * settings.rho_stage
    H[nu_tot + 1, nu_tot + 1] += 2 * settings.rho_terminal
    H = (H + H.T) / 2
    c_x = 2 * Gw.T @ Wx @ Phi
    c_d = 2 * Gw.T @ Wx @ Psi
    c_r = -2 * Gw.T @ Wx @ R_stack
    c_u = np.zeros((nvar, N_U))
    c_u[:N_U] = -2 * settings.input_rate_weight**2 * np.eye(N_U)

    # constraints
    G_rows, b0, bx, bd, kinds = [], [], [], [], []
    axes: dict[int, int] = {}
    lift_rows: dict[int, float] = {}
    u_lo = model.normalised_from_mv(model.mv_min)
    u_hi = model.normalised_from_mv(model.mv_max)

    def hard_rows(block: int) -> None:
        for i in range(N_U):
            for sign, bound in ((1.0, u_hi[i]), (-1.0, -u_lo[i])):
                row = np.zeros(nvar)
                row[block * N_U + i] = sign
                G_rows.append(row)
                b0.append(bound)
                bx.append(np.zeros(N_X))
                bd.append(np.zeros(4))
                kinds.append("hard")

    # soft state rows: sel @ x(k) <= limit + eps
    sel = np.zeros((5, N_X))
    sel[0, 0], sel[1, 0], sel[2, 2], sel[3, 2], sel[4, 6] = 1, -1, 1, -1, -1
    limit = np.array([settings.max_tilt_rad] * 4 + [-settings.min_altitude_m])

    def state_rows(k: int, slack_col: int, kind: str, which=range(5)) -> None:
        # x(k): k = 0 is the measured state (no dependence on w)
        if k == 0:
            Sx, Sg, Sd = np.eye(N_X), np.zeros((N_X, nu_tot)), np.zeros((N_X, 4))
        else:
            rows = slice((k - 1) * N_X, k * N_X)
            Sx, Sg, Sd = Phi[rows], Gam[rows], Psi[rows]
        for i in which:
            row = np.zeros(nvar)
            row[:nu_tot] = sel[i] @ Sg
            row[slack_col] = -1.0
            G_rows.append(row)
            b0.append(limit[i])
            bx.append(-sel[i] @ Sx)
            bd.append(-sel[i] @ Sd)
            kinds.append(kind)
            if i < 4:
                axes[len(G_rows) - 1] = i // 2

    def acceleration_rows(block: int) -> None:
        # the channel's eq. 3 acceleration of the input block within +-limit: hard, like the rotor
        # rows. Upwards the limit is on the net acceleration: the lift a tilt costs (the coupling
        # drift, <= 0) is added to what the rotors may give (a tilted hover still climbs)
        for channel, (accel, limit) in enumerate(zip(model.B_accel, settings.acceleration_limits, strict=True)):
            if limit <= 0:
                continue
            for sign in (1.0, -1.0):
                row = np.zeros(nvar)
                row[block * N_U:(block + 1) * N_U] = sign * accel
                G_rows.append(row)
                b0.append(limit)
                bx.append(np.zeros(N_X))
                bd.append(np.zeros(4))
                kinds.append("hard")
                if channel == 3 and sign > 0 and settings.coupling_feedforward:
                    lift_rows[len(G_rows) - 1] = -1.0

    emitted_blocks = set()
    for k in range(Ncy):
        block = min(k, Nu - 1)
        if not (settings.remove_redundant_rows and block in emitted_blocks):
            hard_rows(block)
            acceleration_rows(block)
            emitted_blocks.add(block)
    for k in settings.soft_row_stages():
        state_rows(k, nu_tot, "soft")
    terminal = settings.terminal_rows
    if terminal == "altitude" or (terminal == "auto" and Ncy == N):
        state_rows(N, nu_tot + 1, "terminal", which=[4])
    for col in (nu_tot, nu_tot + 1):  # eps >= 0
        row = np.zeros(nvar)
        row[col] = -1.0
        G_rows.append(row)
        b0.append(0.0)
        bx.append(np.zeros(N_X))
        bd.append(np.zeros(4))
        kinds.append("slack")
    tilt_axis = np.full(len(G_rows), -1)
    tilt_axis[list(axes)] = list(axes.values())
    b_lift = None
    if lift_rows:
        b_lift = np.zeros(len(G_rows))
        b_lift[list(lift_rows)] = list(lift_rows.values())
    c0 = None
    if settings.slack_linear_weight > 0:
        c0 = np.zeros(nvar)
        c0[nu_tot:] = settings.slack_linear_weight
    return CondensedQP(H=H, G=np.array(G_rows), c_x=c_x, c_r=c_r, c_d=c_d, c_u=c_u, b0=np.array(b0),
                       b_x=np.array(bx), b_d=np.array(bd), n_inputs=nu_tot, c0=c0, tilt_axis=tilt_axis, b_lift=b_lift, row_kinds=kinds,
                       Phi=Phi, Gam=Gam, Psi=Psi)


def lift_limited_tilt(reference_tilt: np.ndarray, max_tilt_rad: float, cos_min: float,
                      floor_rad: float = 0.05) -> np.ndarray:
    """Per-axis tilt limits [phi, theta] [rad] within max_tilt_rad such that cos(phi) cos(theta)
    >= cos_min at the limits: the tilt at which the rotors at full speed still lift the vehicle
    with the chosen margin. The budget is shared in proportion to the reference's tilts (each at
    least floor_rad), so a roll-only set-point keeps the roll range."""
    want = np.maximum(np.minimum(np.abs(np.asarray(reference_tilt, dtype=float)), max_tilt_rad), floor_rad)
    limits = np.full(2, max_tilt_rad)
    if math.cos(want[0]) * math.cos(want[1]) < cos_min:
        lo, hi = 0.0, 1.0          # cos(s a) cos(s b) = cos_min, decreasing in s
        for _ in range(40):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if math.cos(mid * want[0]) * math.cos(mid * want[1]) >= cos_min else (lo, mid)
        limits = np.minimum(lo * want, max_tilt_rad)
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
