"""The MPC's design (no ROS): the settings dataclasses and the named profiles, and MpcDesign,
what a configured law computes once: the condensed QP, the prediction over the rotors' lag, the
disturbance observer's gain, GPAD's certificate over the operating envelope, the failsafe
command. The law that runs every period is the generated C step (controller.MpcController runs it
through ctypes; codegen.py generates it from a design); its Python twin is the test oracle
(test/python_law.py), flown beside it by tests/test_codegen.py.

Offset-free tracking: the wind gust and the battery drop are not in the model. A steady-state
Kalman filter on the model augmented with four constant acceleration disturbances
d = [roll, pitch, yaw, vertical] estimates them from the measured state; the prediction then
carries E d, so the MPC settles on the reference instead of an offset.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sixton_gpad as gpad
from scipy.linalg import solve_discrete_are
from sixton_core.constants import FAILSAFE_MV_SCALE
from sixton_core.control_result import (
    SOLVER_INFEASIBLE,
    SOLVER_MAX_ITERATIONS,
    SOLVER_NONE,
    SOLVER_SOLVED,
    SOLVER_SOLVED_INACCURATE,
    ControlResult,
)

from .certification import OperatingEnvelope, certify_solver
from .formulation import (
    N_U,
    N_X,
    MpcConfigError,
    MpcSettings,
    braking_climb_shift,
    condense,
    descent_bound_shift,
    lag_prediction,
    lift_limited_tilt,
    prediction_model,
    settled_climb_shift,
)


@dataclass(frozen=True)
class SolverSettings:
    """QP solver choice and tolerances."""

    solver: str = "gpad"            # "gpad" | "osqp"
    precision: str = "double"       # GPAD build: "double" | "float"
    eps: float = 1e-3               # eps_g = eps_v (GPAD), eps_abs = eps_rel (OSQP)
    max_iter: int = 2000
    warm_start: bool = True
    # Off in the paper profile (the C core's defaults keep them on): the decision variables are
    # already normalised MVs (formulation.py), and with rows scaled and merged variable scaling
    # only adds iterations on the paper's QPs (scripts/bench_solvers.py measures each switch).
    scale_variables: bool = False
    scale_rows: bool = True
    remove_duplicates: bool = True
    # Off for the MPC too: with duplicate rows merged, they raise GPAD's warm-started p99 on the
    # closed-loop QPs (scripts/bench_solvers.py).
    jacobi: bool = False
    adaptive_restart: bool = False
    # GPAD's exact finish: the QP on the rows the duals hold active, solved directly and kept
    # only if the exact certificate holds; GPAD's median and p99 solve times fall below 2x
    # DAQP's in C with it (scripts/bench_solvers.py, "GPAD against DAQP in C").
    exact_finish: bool = True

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
    # predict with the thrust the rotors deliver, not the one commanded: each rotor's speed follows
    # its command with the vehicle's motor time constant (motor_lag_weights). Off, the observer
    # reads the lag of every fast command change as a disturbance and the prediction carries it
    motor_lag: bool = False


def motor_lag_weights(time_constant_s: float, sample_time_s: float) -> tuple[float, float, float]:
    """(a, w1, w2) of a rotor speed s that follows a held command c with the time constant tau
    (the simulator's and the ESC's first-order lag, on the speed): over one period Ts from s0,
    s(Ts) = c + a (s0 - c), and the period's mean of s^2 (the thrust) is c^2 + 2 w1 c e + w2 e^2
    with e = s0 - c. Dimensionless; speeds in any one unit (sqrt of MV here)."""
    a = math.exp(-sample_time_s / time_constant_s)
    return a, time_constant_s / sample_time_s * (1 - a), time_constant_s / (2 * sample_time_s) * (1 - a * a)


# The two named profiles (README, "MPC profiles"; scripts/bench_flight.py measures each change).
# paper: eqs. 3-6 with the paper's N, Nu, Ncy, weights and limits (and our documented input
# weights), kept for fidelity. flight: the node's default; the same condensed QP solved by GPAD,
# grown the way MPC practice does:
FLIGHT_SETTINGS = MpcSettings(
    # two moves: the first held 50 ms, the second for the rest of the horizon (move blocking), each
    # within the rotors' hard limits. One move for 0.2 s cannot both start and brake a tilt; a
    # 10 ms first move multiplies GPAD's worst step (scripts/bench_flight.py --ablation, "control
    # horizon 1" and the iteration columns)
    control_horizon=2,
    move_block_steps=5,
    # the infinite-horizon cost-to-go after x(N): without it the 0.2 s horizon does not see the
    # overshoot it causes
    terminal_cost="lqr",
    # the shaper's reference stops at the set-point: extrapolating its rate over 0.2 s aims past it
    reference_extrapolation=False,
    # body rates as the rate states, the rest of the rigid-body kinematics as eq. 4's f: a yaw turn
    # while tilted moves roll and pitch, pitching while rolled moves the heading
    kinematics="body",
    # priority under saturation: the climb may take only part of the rotors' range, the rest stays
    # for roll and pitch (a climb with every rotor at its upper limit cannot tilt). No yaw rows:
    # the rotors' yaw authority is below any useful limit one way (condense refuses a limit that
    # cannot bind and names the authorities), and a row that binds costs the yaw turn its braking
    # (scripts/bench_flight.py --ablation, "without acceleration rows"; issue #13's notes)
    acceleration_limits=(0.0, 0.0, 0.0, 3.5),
    # and 5 m/s^2 once the attitude has arrived (roll, pitch and the heading within 0.1 rad of what
    # was given, no yaw turn), never while sinking: attitude first, then a fast climb. Chosen by
    # scripts/bench_altitude.py's rule on the maneuvers training seed and judged there on the paper
    # targets (its studies 3-6: a faster climb at any time, or settled while the heading was held on
    # the ground or by the yaw limiter, cost the paper cases' attitude; bench_out/altitude.json)
    settled_climb_acceleration_limit_mps2=5.0,
    climb_settle_band_rad=0.1,
    # the row bounds the climb; a sink may take more of the range (a sink's rotors turn slower,
    # their range left for roll and pitch grows): the symmetric row braked every start of a descent.
    # Chosen by scripts/bench_altitude.py's rule on the maneuvers training seed (its study 2: the
    # climb's limit raised cost yaw and ground contacts, the sink's did not; bench_out/altitude.json)
    sink_acceleration_limit_mps2=5.0,
    # target calculation: the altitude aimed at is at most 6 m away (a long climb while tilted
    # otherwise holds the collective at its limit until the vehicle rolls over: the envelope_climb
    # scenario, scripts/bench_flight.py)
    altitude_error_limit_m=6.0,
    # the heading followed within what the drag torques can brake inside the horizon [rad/s,
    # rad/s^2]; faster limits overshoot the yaw target (scripts/bench_flight.py's yaw figures);
    # faster accelerations put random programs' yaw behind the PID's (scripts/bench_tracking.py's
    # yaw-limiter candidates)
    yaw_reference_limits=(0.96, 1.5),
    # the limiter's plan over the horizon as the stage references (its braking seen in time), and
    # its heading kept within 0.1 rad of the vehicle's: while the rotors are busy with lift and
    # tilt the limiter waits instead of running ahead and having the vehicle catch up at a rate it
    # cannot brake (scripts/bench_flight.py --ablation, "without yaw lead limit")
    yaw_preview=True,
    yaw_reference_lead_rad=0.1,
    # and the roll and pitch the plan's yaw rate moves through W(eta) as the turn speeds up: the
    # QP otherwise holds the present angle drift over the horizon and the roll settles late in a
    # turn (scripts/bench_flight.py --ablation, "without the yaw plan's drift")
    yaw_preview_drift=True,
    # the QP starts from the state two periods ahead (the last command held): the rotors' 20 ms
    # lag as dead time: it buys periods of command delay on slower motors (sixton_orchestration/campaigns/
    # delay_sweep.yaml, scripts/bench_margins.py) for a slightly slower large roll
    # (scripts/bench_flight.py --ablation, "without lag compensation")
    lag_compensation_steps=2,
    # weights found by scripts/tune_flight.py on scripts/bench_flight.py's targets (the altitude
    # error otherwise dominates the cost at take-off; pitch moves the heavier arm B), re-tuned
    # once the second move had its hard rotor rows (with a feasible second move the old ones
    # overshot pitch); with the shaper's plan (tilt_preview) the roll and pitch rate weights
    # 1.15x the tuned ones: the rate references then agree with the angles', and the rate weight
    # damps the stop at a ramp's end under command delay (chosen with the preview, below;
    # scripts/bench_tracking.py's candidates)
    state_weights=(14.0, 1.495, 10.0, 1.0465, 15.0, 1.5, 1.5, 0.5),
    input_rate_weight=0.5,
    # landed phase: below 0.12 m (2 cm above the ground's reading) level tilt references, the
    # observer held and the heading held where the vehicle points (the gear's friction holds it;
    # a yaw demand there takes the lift: heavier vehicles of the robustness campaign never lifted
    # off, scripts/bench_campaign.py); after lift-off the tilt references return at 3 rad/s (a
    # faster return takes the reference rates out of the certified operating envelope,
    # certification.py; tests/test_scenarios.py checks every step is inside it)
    takeoff_altitude_m=0.12,
    takeoff_hold_heading=True,
    takeoff_tilt_rate_radps=3.0,
    # the shaper's plan (FlightReference's plan_*) as the roll and pitch stage references, read
    # 60 ms ahead (a feedforward: the delay margin stays): the QP sees a ramp go on and stop, where
    # one reference held over the horizon lagged every airborne ramp (issue #32). Without a plan
    # the lead along r_dot. Chosen on scripts/bench_tracking.py's seed 1 programs by its stated
    # rule, judged on seeds 2 and 3 and the maneuvers campaign's held-out seed (docs/results.md);
    # its cost on the 0.5 rad paper cases' yaw is in scripts/bench_flight.py's KNOWN_GAPS
    tilt_preview=True,
    tilt_reference_lead_s=0.06,
    soft_stages="spread",             # the soft rows see the whole horizon, not its first 50 ms
    # the feasible target holds the soft limits in steady state, so the slacks need neither an
    # exact penalty nor the paper's rho = 1e4, which multiply GPAD's p99 on the stress scenarios
    # (scripts/bench_flight.py's iteration columns)
    rho_stage=1e3,
    min_altitude_m=0.1,               # the ground, in the altitude sensor's convention
    # keep tilting within what the rotors still lift with 15 % to spare on an 11.0 V battery (the
    # envelope sweep's lowest: certified at a higher voltage, a large tilt on 11 V sank to the
    # ground; scripts/bench_envelope.py)
    thrust_margin=0.15,
    design_voltage_v=11.0,
    feasible_target=True,             # and aim at that tilt, not beyond it
    # sink rate within 1.0 /s x the height left: brakes before the ground. 0.7 /s braked the sinks
    # towards low set-points early; 1.0 chosen by scripts/bench_altitude.py's rule on the maneuvers
    # campaign's training seed (bench_out/altitude.json), judged on its held-out seed (docs/results.md)
    descent_rate_gain=1.0,
    # lift first: the sink rate also within sqrt(2 a h), the speed that braking at a stops from at the
    # ground, a half of the deceleration full thrust gives at the voltage and reference tilt (at the
    # lift-limited tilt the thrust margin's 0.15 g; the other half for the motors' lag and the
    # observer); and those rows on their own slack, whose weight rho_terminal is 10x rho_stage: the
    # QP gives up yaw and tilt before the braking curve (a low battery descent while tilted and yawing
    # otherwise met the ground, issue #32)
    descent_brake_share=0.5,
    descent_slack="own",
    descent_floor_band_m=0.05,
    tilt_yields_to_braking=True,
)
# the observer predicts with the rotors' lag (motor_lag): without it the roll disturbance
# estimate swings while a large tilt starts and brakes, the prediction carries that after the lag
# is over and the roll stalls short of its band (scripts/bench_flight.py --ablation, "without the
# observer's rotor model"; tests/test_flight_quality.py). Its vertical disturbance random walk is
# 20x the paper profile's: the wind gust's altitude error near the paper profile's (with the lag
# modelled the observer no longer takes the collective's lag for a disturbance, which had sped its
# response: --ablation's "16x" rows); a larger walk makes the altitude loop the first to lose
# stability under command delay (scripts/bench_margins.py, --ablation's "32x" row)
FLIGHT_OBSERVER = ObserverSettings(disturbance_std=(0.5, 0.5, 0.5, 10.0), motor_lag=True)
PROFILES = {"paper": (MpcSettings(), SolverSettings(), ObserverSettings()),
            # variable scaling on: with the flight profile's rows it lowers GPAD's p99 on the stress
            # scenarios (scripts/bench_flight.py's iteration columns)
            "flight": (FLIGHT_SETTINGS, SolverSettings(scale_variables=True), FLIGHT_OBSERVER)}


GPAD_STATUS = {gpad.SOLVED: SOLVER_SOLVED, gpad.MAX_ITERATIONS: SOLVER_MAX_ITERATIONS,
               gpad.PRIMAL_INFEASIBLE: SOLVER_INFEASIBLE, gpad.SOLVED_INACCURATE: SOLVER_SOLVED_INACCURATE}
TILT_FLOOR_RAD = 0.1  # a lift-limited tilt axis keeps at least this share of the budget (lift_limited_tilt)


def lift_cos_min(vehicle, settings: MpcSettings, voltage_v: float | None = None) -> float:
    """Smallest cos(phi) cos(theta) at which every rotor at its eq. 1 upper limit, at the battery
    voltage (default: the design voltage), lifts (1 + thrust_margin) x the weight."""
    voltage = settings.design_voltage_v if voltage_v is None else voltage_v
    return (1 + settings.thrust_margin) * vehicle.mass_kg * vehicle.gravity_mps2 / vehicle.full_thrust_n(voltage)



class MpcDesign:
    """A configured MPC: everything computed once from the vehicle and the settings. Subclasses
    (the generated step, the Python oracle) give it ``reset()``, ``track(mv)`` and
    ``step(x, r, battery_voltage_v, plan)``."""

    def __init__(self, vehicle, settings: MpcSettings, solver: SolverSettings,
                 observer: ObserverSettings | None = None, failsafe_mv_scale: float = FAILSAFE_MV_SCALE,
                 envelope: OperatingEnvelope | None = None):
        settings.validate()
        solver.validate()
        self.envelope = envelope or OperatingEnvelope()
        self.envelope.validate()
        self.settings, self.solver_settings = settings, solver
        self.model = prediction_model(vehicle, settings.sample_time_s)
        self.qp = condense(self.model, settings)
        self.lag = lag_prediction(self.model, settings.lag_compensation_steps, settings.sample_time_s)
        # the soft tilt rows and the axis each bounds (a lift-limited tilt moves their b)
        tilt = self.qp.tilt_axis if self.qp.tilt_axis is not None else np.full(self.qp.n_con, -1)
        self._tilt_rows = np.flatnonzero(tilt >= 0)
        self._tilt_row_axis = tilt[self._tilt_rows]
        self._vehicle = vehicle
        self._cos_min = lift_cos_min(vehicle, settings) if settings.thrust_margin > 0 else None
        self._cos_min_at = (math.nan, math.nan)   # (voltage [V], lift_cos_min there): the last one computed
        self._yaw_limited = max(settings.yaw_reference_limits) > 0
        self._lead_steps = round(settings.tilt_reference_lead_s / settings.sample_time_s)
        self.failsafe_mv = failsafe_mv_scale * self.model.mv_trim
        self.solver_name = "osqp" if solver.solver == "osqp" else (
            "gpad" if solver.precision == "double" else "gpad_float")
        if solver.solver == "gpad":
            self._gpad = gpad.Solver(self.qp.H, self.qp.G, precision=solver.precision, eps_g=solver.eps,
                                     eps_v=solver.eps, max_iter=solver.max_iter, warm_start=solver.warm_start,
                                     scale_variables=solver.scale_variables, scale_rows=solver.scale_rows,
                                     remove_duplicates=solver.remove_duplicates, jacobi=solver.jacobi,
                                     adaptive_restart=solver.adaptive_restart,
                                     exact_finish=solver.exact_finish)
            self._dtype = self._gpad.dtype
            # GPAD's complexity estimate over the operating envelope (see certification.py)
            # (braking may tighten the limit to level: tilt_yields_to_braking)
            lowest = None if self._cos_min is None else float(
                np.min(lift_limited_tilt([settings.max_tilt_rad] * 2, settings.max_tilt_rad,
                                         1.0 if settings.tilt_yields_to_braking else self._cos_min)) *
                TILT_FLOOR_RAD / settings.max_tilt_rad)
            # the braking curve's b lies lowest at the envelope's highest altitude (descent_bound_shift)
            # (its lowest: no deceleration left, the rows then ask no sink at the stage's height)
            descent_low = descent_bound_shift(self.envelope.state_box()[1][6] - settings.min_altitude_m,
                                              settings.descent_rate_gain, 1.0, 0.0)
            # a braking (or settled) limit below the climb's lowers the climb rows most when sinking
            # past the blend speed (or settled and level); in between the two shifts mix, never lower
            climb_low = min(braking_climb_shift(settings, -settings.braking_blend_speed_mps),
                            settled_climb_shift(settings, 0.0, 0.0, 0.0, 0.0, 0.0))
            self.certificate, self.dual_bound = certify_solver(
                self._gpad, self.qp, self.model, self.envelope, lowest,
                self.lag if settings.lag_compensation_steps else None, descent_low, climb_low)
            self.iteration_bound = self._gpad.iteration_bound
        else:   # OSQP: the test oracle's reference solver (test/python_law.py), no certificate
            self.certificate, self.dual_bound, self.iteration_bound = None, 0.0, 0
        self.iteration_limit = solver.max_iter
        # called after every QP solve as on_solve(c, b, w, info) (info: GPAD's SolveInfo, None for
        # OSQP): how tests and benchmarks see the QPs of a closed loop
        self.on_solve = None
        self._inertia, self._gravity = np.asarray(vehicle.inertia_kgm2, dtype=float), vehicle.gravity_mps2
        self._observer = observer or ObserverSettings()
        self._setup_observer()
        self.reset()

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
        self._motor_lag = (motor_lag_weights(self._vehicle.motor_time_constant_s, self.settings.sample_time_s)
                           if self._observer.motor_lag else None)

    @property
    def motor_lag(self) -> tuple[float, float, float] | None:
        """motor_lag_weights of the observer's rotor model (ObserverSettings.motor_lag), or None."""
        return self._motor_lag

    @property
    def gpad_solver(self):
        """The gpad.Solver of this controller (None with OSQP)."""
        return self._gpad if self.solver_settings.solver == "gpad" else None

    @property
    def observer_settings(self) -> ObserverSettings:
        return self._observer

    @property
    def plan_steps(self) -> int:
        """How many periods of reference plan step() reads: the lead's and the horizon's with
        tilt_preview, 0 without (the plan is not read)."""
        return self._lead_steps + self.settings.horizon if self.settings.tilt_preview else 0

    def observer_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A_a, B_a, C, L) of the disturbance observer: x_a = [x; d], gain L (linear_law.py)."""
        return self._Aa, self._Ba, self._C, self._L

    def checked_plan(self, plan) -> tuple[np.ndarray, np.ndarray] | None:
        """The roll and pitch columns of a reference plan (values, rates), each (plan_steps, 2);
        None if a value is not finite. A plan of the wrong shape is a ValueError naming it."""
        values, rates = (np.asarray(p, dtype=float) for p in plan)
        need = (self.plan_steps, 4)
        if values.ndim != 2 or rates.shape != values.shape or values.shape[0] < need[0] or values.shape[1] != 4:
            raise ValueError(f"reference plan must be (values, rates), each at least {need[0]} x 4 "
                             f"(periods ahead x roll, pitch, yaw, altitude), got {values.shape} and {rates.shape}")
        values, rates = values[:need[0], :2], rates[:need[0], :2]
        if not (np.isfinite(values).all() and np.isfinite(rates).all()):
            return None
        return values, rates

    def reset(self) -> None:
        """Forget everything the law carries between steps (the subclass's)."""
        raise NotImplementedError

    def failsafe(self, reason: str) -> ControlResult:
        """The documented safe command: all rotors at 97 % of their 14 V hover trim (a slow, level
        descent: the trims balance roll, pitch and yaw), the observer and warm start reset."""
        self.reset()
        return ControlResult(mv=self.failsafe_mv.copy(), solver_status=SOLVER_NONE, iterations=0,
                             solve_time_s=0.0, cost=0.0, violation=0.0, slack_stage=0.0, slack_terminal=0.0,
                             saturated=False, failsafe_reason=reason)
