"""The MPC control law around the condensed QP (no ROS): disturbance observer, per-step c and b,
the solver call (GPAD in C, or OSQP as the reference), and the failsafe rules.

Offset-free tracking: the wind gust and the battery drop are not in the model. A steady-state
Kalman filter on the model augmented with four constant acceleration disturbances
d = [roll, pitch, yaw, vertical] estimates them from the measured state; the prediction then
carries E d, so the MPC settles on the reference instead of an offset.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import solve_discrete_are

from . import gpad
from .certification import OperatingEnvelope, certify_solver
from .formulation import (
    N_U,
    N_X,
    CondensedQP,
    MpcConfigError,
    MpcSettings,
    condense,
    body_accelerations,
    coupling_accelerations,
    lift_limited_tilt,
    prediction_model,
)

# ControllerStatus.solver_status values (sixton_msgs/ControllerStatus)
SOLVER_NONE, SOLVER_SOLVED, SOLVER_MAX_ITERATIONS, SOLVER_INFEASIBLE, SOLVER_INVALID_INPUT = range(5)


@dataclass(frozen=True)
class SolverSettings:
    """QP solver choice and tolerances."""

    solver: str = "gpad"            # "gpad" | "osqp"
    precision: str = "double"       # GPAD build: "double" | "float"
    eps: float = 1e-3               # eps_g = eps_v (GPAD), eps_abs = eps_rel (OSQP)
    max_iter: int = 2000
    warm_start: bool = True
    # Off for the MPC (the C core's defaults keep them on), measured by scripts/bench_solvers.py on
    # 3000 closed-loop QPs, warm: with rows scaled and merged, variable scaling too takes the
    # 8 x 343 QPs from p99 / max 43 / 78 to 53 / 141 iterations (8 x 87: 43 / 78 either way; the
    # decision variables are already normalised MVs, formulation.py).
    scale_variables: bool = False
    scale_rows: bool = True
    remove_duplicates: bool = True
    # Off for the MPC too: with duplicate rows merged, they raised GPAD's warm-started p99 from 66
    # to 181 iterations (8 x 87) and from 66 to 277 (8 x 343).
    jacobi: bool = False
    adaptive_restart: bool = False

    def validate(self) -> None:
        if self.solver not in ("gpad", "osqp"):
            raise MpcConfigError(f"solver must be 'gpad' or 'osqp', got {self.solver!r}")
        if self.precision not in ("double", "float"):
            raise MpcConfigError(f"precision must be 'double' or 'float', got {self.precision!r}")
        if not (math.isfinite(self.eps) and 0 < self.eps < 1):
            raise MpcConfigError(f"eps must be in (0, 1), got {self.eps!r}")
        if not (isinstance(self.max_iter, int) and self.max_iter >= 1):
            raise MpcConfigError(f"max_iter must be an int >= 1, got {self.max_iter!r}")


@dataclass(frozen=True)
class ObserverSettings:
    """Disturbance observer tuning: random-walk std of d per step vs measurement noise std."""

    enabled: bool = True
    disturbance_std: tuple = (0.5, 0.5, 0.5, 0.5)    # per step [rad/s^2 or m/s^2]
    measurement_std: float = 0.01                     # per state [rad, rad/s, m, m/s]


# The two named profiles (README, "MPC profiles"; scripts/bench_flight.py measures each change).
# paper: eqs. 3-6 with the paper's N, Nu, Ncy, weights and limits (and our documented input
# weights), kept for fidelity. flight: the node's default; the same condensed QP solved by GPAD,
# grown the way MPC practice does:
FLIGHT_SETTINGS = MpcSettings(
    # the infinite-horizon cost-to-go after x(N): without it the 0.2 s horizon with Nu = 1 does not
    # see the overshoot it causes
    terminal_cost="lqr",
    # the shaper's reference stops at the set-point: extrapolating its rate over 0.2 s aims past it
    reference_extrapolation=False,
    # priorities under saturation: yaw and climb may take only part of the rotors' range, the rest
    # stays for roll and pitch (a climb or a yaw turn with every rotor at a limit cannot tilt)
    acceleration_limits=(0.0, 0.0, 1.5, 2.5),
    # damped altitude (its error otherwise dominates the cost at take-off), yaw at the paper's weight
    state_weights=(10.0, 0.1, 10.0, 0.1, 20.0, 1.0, 3.0, 1.0),
    input_rate_weight=0.6,
    takeoff_altitude_m=0.2,           # the PID's landed logic
    coupling_feedforward=True,        # the yaw turn's coupling into roll and pitch, lift lost to tilt
    euler_input_map=True,             # roll/pitch torques that give the planned Euler accelerations
    soft_stages="spread",             # the soft rows see the whole horizon, not its first 50 ms
    slack_linear_weight=1e3,          # exact penalty: the soft limits hold in steady state
    min_altitude_m=0.1,               # the ground, in the altitude sensor's convention
    thrust_margin=0.1,                # keep tilting within what the rotors can still lift
)
PROFILES = {"paper": (MpcSettings(), SolverSettings(), ObserverSettings()),
            "flight": (FLIGHT_SETTINGS, SolverSettings(), ObserverSettings(disturbance_std=(0.5, 0.5, 0.5, 16.0)))}


@dataclass
class ControlResult:
    """One control step: the motor command and everything ControllerStatus reports."""

    mv: np.ndarray
    solver_status: int
    iterations: int
    solve_time_s: float
    cost: float
    violation: float
    slack_stage: float
    slack_terminal: float
    saturated: bool
    failsafe_reason: str = ""
    disturbance: np.ndarray = field(default_factory=lambda: np.zeros(4))
    within_envelope: bool = False  # the step's QP lies in the envelope the iteration bound covers
    suboptimality_bound: float = -1.0  # certified V(w) - V* from GPAD's duals; -1: not certified


class _OsqpSolver:
    """OSQP on the same QP (the reference solver of the design), warm-started and updated."""

    def __init__(self, qp: CondensedQP, s: SolverSettings):
        import osqp
        from scipy import sparse

        self._solver = osqp.OSQP()
        self._l = np.full(qp.n_con, -np.inf)
        self._solver.setup(P=sparse.csc_matrix(np.triu(qp.H)), q=np.zeros(qp.n_var), A=sparse.csc_matrix(qp.G),
                           l=self._l, u=np.ones(qp.n_con), eps_abs=s.eps, eps_rel=s.eps, max_iter=s.max_iter,
                           warm_starting=s.warm_start, polishing=True, verbose=False)
        self.iteration_limit = s.max_iter

    def solve(self, c, b):
        import time

        self._solver.update(q=c, u=b)
        t0 = time.perf_counter()
        res = self._solver.solve(raise_error=False)
        elapsed = time.perf_counter() - t0
        status = res.info.status_val
        names = {1: SOLVER_SOLVED, 2: SOLVER_SOLVED, -2: SOLVER_MAX_ITERATIONS, -3: SOLVER_INFEASIBLE,
                 3: SOLVER_INFEASIBLE}
        return res.x, names.get(status, SOLVER_INVALID_INPUT), int(res.info.iter), elapsed


def lift_cos_min(vehicle, settings: MpcSettings) -> float:
    """Smallest cos(phi) cos(theta) at which every rotor at its eq. 1 upper limit, at the design
    battery voltage, lifts (1 + thrust_margin) x the weight."""
    mv_max = vehicle.mv_limits()[1]
    speed = np.minimum(np.sqrt(vehicle.battery_gain(settings.design_voltage_v) * mv_max), vehicle.speed_max_rps)
    full_thrust_n = float(vehicle.thrust_coeff @ speed**2)
    return (1 + settings.thrust_margin) * vehicle.mass_kg * vehicle.gravity_mps2 / full_thrust_n


class MpcController:
    """The paper's MPC: configure once (``__init__``), then ``step(x, r)`` every period."""

    def __init__(self, vehicle, settings: MpcSettings, solver: SolverSettings,
                 observer: ObserverSettings | None = None, failsafe_mv_scale: float = 0.97,
                 envelope: OperatingEnvelope | None = None):
        settings.validate()
        solver.validate()
        self.envelope = envelope or OperatingEnvelope()
        self.envelope.validate()
        self.settings, self.solver_settings = settings, solver
        self.model = prediction_model(vehicle, settings.sample_time_s)
        self.qp = condense(self.model, settings)
        self.failsafe_mv = failsafe_mv_scale * self.model.mv_trim
        self.solver_name = "osqp" if solver.solver == "osqp" else (
            "gpad" if solver.precision == "double" else "gpad_float")
        if solver.solver == "gpad":
            self._gpad = gpad.Solver(self.qp.H, self.qp.G, precision=solver.precision, eps_g=solver.eps,
                                     eps_v=solver.eps, max_iter=solver.max_iter, warm_start=solver.warm_start,
                                     scale_variables=solver.scale_variables, scale_rows=solver.scale_rows,
                                     remove_duplicates=solver.remove_duplicates, jacobi=solver.jacobi,
                                     adaptive_restart=solver.adaptive_restart)
            self._dtype = self._gpad.dtype
            # GPAD's complexity estimate over the operating envelope (see certification.py)
            self.certificate, self.dual_bound = certify_solver(self._gpad, self.qp, self.model, self.envelope)
            self.iteration_bound = self._gpad.iteration_bound
        else:
            self._osqp = _OsqpSolver(self.qp, solver)
            self.certificate, self.dual_bound, self.iteration_bound = None, 0.0, 0
        self.iteration_limit = solver.max_iter
        self._inertia, self._gravity = np.asarray(vehicle.inertia_kgm2, dtype=float), vehicle.gravity_mps2
        self._cos_min = lift_cos_min(vehicle, settings) if settings.thrust_margin > 0 else None
        self._accel_inverse = np.linalg.pinv(self.model.B_accel)   # (6, 4): accelerations -> minimum-norm input
        self._observer = observer or ObserverSettings()
        self._setup_observer()
        self.reset()

    # --- observer ---------------------------------------------------------------------------
    def _setup_observer(self) -> None:
        m = self.model
        n = N_X + 4
        self._Aa = np.block([[m.A, m.E], [np.zeros((4, N_X)), np.eye(4)]])
        self._Ba = np.vstack([m.B, np.zeros((4, N_U))])
        C = np.hstack([np.eye(N_X), np.zeros((N_X, 4))])
        Q = np.diag([1e-8] * N_X + [s**2 for s in self._observer.disturbance_std]) * self.settings.sample_time_s**2
        R = np.eye(N_X) * self._observer.measurement_std**2
        P = solve_discrete_are(self._Aa.T, C.T, Q, R)
        self._L = P @ C.T @ np.linalg.inv(C @ P @ C.T + R)
        self._C = C
        assert self._L.shape == (n, N_X)

    def reset(self) -> None:
        """Forget the observer state, the previous input and the solver's warm start."""
        self._xa = None
        self._known = np.zeros(4)
        self._leak = np.zeros(4)   # yaw acceleration the last command's pitch torque leaks (euler_input_map)
        self._released_tilt = None
        self.u_prev = np.zeros(N_U)
        if self.solver_settings.solver == "gpad":
            self._gpad.reset_duals()

    @property
    def disturbance(self) -> np.ndarray:
        return np.zeros(4) if self._xa is None else self._xa[N_X:].copy()

    def _observe(self, x: np.ndarray) -> np.ndarray:
        """The disturbance d the prediction carries: the known coupling of the state (eq. 4's f,
        when enabled) plus the observer's estimate of the rest."""
        known_prev = self._known
        self._known = (coupling_accelerations(x, self._inertia, self._gravity) + self._leak
                       if self.settings.coupling_feedforward else np.zeros(4))
        if not self._observer.enabled:
            return self._known.copy()
        if self._xa is None:
            self._xa = np.concatenate([x, np.zeros(4)])
        else:
            pred = self._Aa @ self._xa + self._Ba @ self.u_prev
            pred[:N_X] += self.model.E @ known_prev
            self._xa = pred + self._L @ (x - self._C @ pred)
        return self._xa[N_X:] + self._known

    def _takeoff_reference(self, x: np.ndarray, r: np.ndarray) -> np.ndarray:
        """Landed phase (as the PID's): below takeoff_altitude_m the gear holds the vehicle, so a
        tilt reference could only wind the observer up and spend the rotors' range on torques
        that cannot act: roll and pitch references are level and the observer is held. After
        lift-off they return to the shaped reference at the shaper's slew rate (a released 0.4 rad
        step overshot 20 %)."""
        r = r.copy()
        if x[6] < self.settings.takeoff_altitude_m:
            self._xa = None
            self._released_tilt = np.zeros(2)
            r[:4] = 0.0
            return r
        if self._released_tilt is None:
            return r
        step = self.settings.takeoff_tilt_rate_radps * self.settings.sample_time_s
        wanted = r[[0, 2]]
        moved = self._released_tilt + np.clip(wanted - self._released_tilt, -step, step)
        rate = (moved - self._released_tilt) / self.settings.sample_time_s
        self._released_tilt = None if np.allclose(moved, wanted, atol=1e-12) else moved
        if self._released_tilt is not None:
            r[[0, 2]], r[[1, 3]] = moved, rate
        return r

    # --- one step ---------------------------------------------------------------------------
    def failsafe(self, reason: str) -> ControlResult:
        """The documented safe command: all rotors at 97 % of their 14 V hover trim (a slow, level
        descent: the trims balance roll, pitch and yaw), the observer and warm start reset."""
        self.reset()
        return ControlResult(mv=self.failsafe_mv.copy(), solver_status=SOLVER_NONE, iterations=0,
                             solve_time_s=0.0, cost=0.0, violation=0.0, slack_stage=0.0, slack_terminal=0.0,
                             saturated=False, failsafe_reason=reason)

    def step(self, x, r) -> ControlResult:
        """Motor command for measured state x and reference r (both in STATE_NAMES order)."""
        x = np.asarray(x, dtype=float)
        r = np.asarray(r, dtype=float)
        bad = [n for n, v in zip(("state", "reference"), (x, r), strict=True) if not np.all(np.isfinite(v))]
        if bad:
            return self.failsafe(f"{bad[0]} has NaN/inf")
        x = x.copy()
        x[4] = r[4] + math.remainder(x[4] - r[4], 2 * math.pi)  # yaw error the short way round
        if self.settings.takeoff_altitude_m > 0:
            r = self._takeoff_reference(x, r)
        d = self._observe(x)
        c = self.qp.linear_term(x, r, d, self.u_prev)
        b = self.qp.bounds(x, d, self._known[3])
        if self._cos_min is not None:
            limits = lift_limited_tilt(r[[0, 2]], self.settings.max_tilt_rad, self._cos_min)
            tilt = self.qp.tilt_axis
            b[tilt >= 0] += limits[tilt[tilt >= 0]] - self.settings.max_tilt_rad
        if self.solver_settings.solver == "gpad":
            w, info = self._gpad.solve(c.astype(self._dtype), b.astype(self._dtype))
            status = {gpad.SOLVED: SOLVER_SOLVED, gpad.MAX_ITERATIONS: SOLVER_MAX_ITERATIONS,
                      gpad.PRIMAL_INFEASIBLE: SOLVER_INFEASIBLE}.get(info.status, SOLVER_INVALID_INPUT)
            iterations, elapsed, gap = info.iterations, info.solve_time, float(info.gap)
        else:
            w, status, iterations, elapsed = self._osqp.solve(c, b)
            gap = -1.0
        if status in (SOLVER_INFEASIBLE, SOLVER_INVALID_INPUT) or w is None or not np.all(np.isfinite(w)):
            result = self.failsafe("QP infeasible" if status == SOLVER_INFEASIBLE else "solver failed")
            result.solver_status = status if status != SOLVER_SOLVED else SOLVER_INVALID_INPUT
            result.iterations = iterations
            return result
        w = np.asarray(w, dtype=float)
        u = w[:N_U]
        if self.settings.euler_input_map:
            # the same planned accelerations, as body torques at this attitude (body_accelerations)
            planned = self.model.B_accel @ u
            body = body_accelerations(x, planned[:3])
            u = u + self._accel_inverse[:, :3] @ (body - planned[:3])
            # what that body pitch torque does to yaw at this roll: known to the next prediction
            sp, cp, ct = math.sin(x[0]), math.cos(x[0]), math.cos(x[2])
            self._leak[2] = (sp * body[1] + cp * body[2]) / ct - planned[2]
        mv_raw = self.model.mv_from_normalised(u)
        mv = np.clip(mv_raw, self.model.mv_min, self.model.mv_max)  # hard limits hold, whatever the solver did
        saturated = bool(np.any(np.abs(mv - mv_raw) > 1e-9 * self.model.mv_half_range))
        self.u_prev = self.model.normalised_from_mv(mv)
        cost = float(0.5 * w @ self.qp.H @ w + c @ w)
        violation = float(max(0.0, np.max(self.qp.G @ w - b)))
        nu = self.qp.n_inputs
        return ControlResult(mv=mv, solver_status=status, iterations=int(iterations), solve_time_s=float(elapsed),
                             cost=cost, violation=violation, slack_stage=float(max(w[nu], 0.0)),
                             slack_terminal=float(max(w[nu + 1], 0.0)), saturated=saturated, disturbance=d.copy(),
                             within_envelope=self.envelope.contains(x, r, d),
                             suboptimality_bound=max(gap, 0.0) if gap != -1 else -1.0)
