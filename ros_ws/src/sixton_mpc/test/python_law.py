"""The MPC law step by step in Python: the test oracle of the generated C step, the product's
law (sixton_mpc.controller.MpcController, step/sixton_mpc_step.c). Each phase here is the
C step's phase of the same name and order; tests/test_codegen.py flies both side by side and
asserts the same commands. It also solves with OSQP (SolverSettings.solver "osqp"), the design's
reference solver, and exposes the per-step terms the formulation tests read.
"""
from __future__ import annotations

import math

import numpy as np
from sixton_core.angles import unwrap_near, wrap_angle
from sixton_core.control_result import (
    SOLVER_INFEASIBLE,
    SOLVER_INVALID_INPUT,
    SOLVER_MAX_ITERATIONS,
    SOLVER_SOLVED,
    ControlResult,
)
from sixton_core.reference_shaper import second_order_plan, second_order_step
from sixton_mpc.design import GPAD_STATUS, TILT_FLOOR_RAD, MpcDesign, SolverSettings, lift_cos_min
from sixton_mpc.formulation import (
    N_U,
    N_X,
    CondensedQP,
    body_rates,
    braking_climb_shift,
    braking_cos_min,
    descent_bound_shift,
    descent_brake_accel,
    lift_limited_tilt,
    rigid_body_terms,
    settled_climb_shift,
)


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



class PythonMpcLaw(MpcDesign):
    """The law of MpcDesign in Python: configure once, then ``step(x, r)`` every period."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        if self.solver_settings.solver == "osqp":
            self._osqp = _OsqpSolver(self.qp, self.solver_settings)

    def _commanded_speed(self) -> np.ndarray:
        """The rotors' speeds [sqrt(MV)] at the command u_prev holds (within the hard limits)."""
        return np.sqrt(self.model.mv_from_normalised(self.u_prev))

    def _acting_input(self) -> np.ndarray:
        """The normalised input the plant got over the last period: u_prev itself, or with
        ObserverSettings.motor_lag the mean thrust of rotors whose speed (sqrt(MV) here: the
        battery's gain cancels) follows u_prev's from where the model left it."""
        if self._motor_lag is None:
            return self.u_prev
        a, w1, w2 = self._motor_lag
        command = self._commanded_speed()
        e = self._rotor_speed - command
        self._rotor_speed = command + a * e
        return self.model.normalised_from_mv(command * command + 2 * w1 * command * e + w2 * e * e)

    def reset(self) -> None:
        """Forget the observer state, the previous input and the solver's warm start."""
        self._xa = None
        self._known = np.zeros(4)        # eq. 4's f of the last state: acceleration drift
        self._angle_drift = np.zeros(3)  # and angle drift (kinematics "body", RigidBodyTerms)
        self._released_tilt = None
        self._yaw_state = None           # the yaw limiter's (heading [rad], rate [rad/s])
        self._yaw_target = None          # and the heading it moves to [rad] (the preview)
        self._yaw_reference = None       # the last step's reference heading, continuous [rad]
        self.u_prev = np.zeros(N_U)
        if self.solver_settings.solver == "gpad":
            self._gpad.reset_duals()

    @property
    def disturbance(self) -> np.ndarray:
        return np.zeros(4) if self._xa is None else self._xa[N_X:].copy()

    def _observe(self, x: np.ndarray, known: np.ndarray, angle_drift: np.ndarray) -> np.ndarray:
        """The disturbance d the prediction carries: the known acceleration drift of the state
        (eq. 4's f) plus the observer's estimate of the rest."""
        known_prev, drift_prev = self._known, self._angle_drift
        self._known, self._angle_drift = known, angle_drift
        if not self._observer.enabled:
            return known.copy()
        if self._xa is None:
            self._xa = np.concatenate([x, np.zeros(4)])
            self._rotor_speed = self._commanded_speed()   # the rotors at the last command's speed
        else:
            pred = self._Aa @ self._xa + self._Ba @ self._acting_input()
            pred[:N_X] += self.model.E @ known_prev
            pred[[0, 2, 4]] += self.settings.sample_time_s * drift_prev
            self._xa = pred + self._L @ (x - self._C @ pred)
        return self._xa[N_X:] + known

    def _feasible_yaw(self, x: np.ndarray, r: np.ndarray) -> np.ndarray:
        """The yaw reference through the rate and acceleration limiter (yaw_reference_limits),
        started where the vehicle points; the short way round to the given reference."""
        if self._yaw_state is None:
            self._yaw_state = (float(x[4]), 0.0)
        value, rate = self._yaw_state
        target = value + wrap_angle(r[4] - value)
        value, rate = second_order_step(value, rate, target, *self.settings.yaw_reference_limits,
                                        self.settings.sample_time_s)
        lead = self.settings.yaw_reference_lead_rad
        if lead > 0 and abs(value - x[4]) > lead:
            # the vehicle lags (the rotors busy with lift or tilt): the limiter waits for it rather
            # than run ahead and have it catch up at a rate it then cannot brake
            value = float(x[4]) + math.copysign(lead, value - x[4])
        self._yaw_state = (value, rate)
        self._yaw_target = target
        r = r.copy()
        r[4], r[5] = self._yaw_state
        return r

    def _yaw_preview_term(self, r: np.ndarray) -> np.ndarray:
        """c's part from the yaw limiter's plan over stages 1..N (yaw_preview): each stage's
        heading and rate away from r's (which c_r holds for all N), the rate as body rates at
        the reference attitude (kinematics "body") or as psi_dot (hover)."""
        s = self.settings
        headings, rates = second_order_plan(*self._yaw_state, self._yaw_target, *s.yaw_reference_limits,
                                            s.sample_time_s, s.horizon)
        d_heading = np.asarray(headings) - r[4]
        d_rate = np.asarray(rates) - self._yaw_state[1]
        axis = np.array([0.0, 0.0, 1.0])
        if s.kinematics == "body":
            axis = body_rates(r[0], r[2], axis)
        c = self.qp.c_yaw @ d_heading + self.qp.c_rate @ axis @ d_rate
        if s.yaw_preview_drift:
            # the QP holds the present angle drift over the horizon; as the planned yaw rate grows,
            # so does v = eta_dot - w = (e_psi - axis) psi_dot at the reference attitude: stage k's
            # angles move by Ts sum_{j<k} (psi_dot_j - psi_dot_0) (e_psi - axis), which the cost
            # sees as its references shifted the other way
            grown = s.sample_time_s * np.cumsum(np.concatenate([[0.0], np.asarray(rates)[:-1] - self._yaw_state[1]]))
            drift = np.array([0.0, 0.0, 1.0]) - axis
            c = c - (self.qp.c_tilt @ drift[:2] + self.qp.c_yaw * drift[2]) @ grown
        return c

    def _tilt_preview_term(self, r: np.ndarray, stage_values: np.ndarray, stage_rates: np.ndarray,
                           tilt_limits: np.ndarray) -> np.ndarray:
        """c's part from the plan's roll and pitch over stages 1..N (tilt_preview): each stage's
        angles and rates away from r's (which c_r holds for all N), within the target's tilt
        limits (a stage beyond one is held there at rest); the rates as body rates at the
        reference attitude (kinematics "body"). r: the reference after the target calculation,
        its rates still Euler rates."""
        values = np.clip(stage_values, -tilt_limits, tilt_limits)
        rates = np.where(values == stage_values, stage_rates, 0.0)
        d_angle = values - r[[0, 2]]
        d_euler = np.zeros((len(values), 3))
        d_euler[:, :2] = rates - r[[1, 3]]
        if self.settings.kinematics == "body":
            d_euler = d_euler @ body_rates(r[0], r[2], np.eye(3)).T
        return (np.einsum("nkc,kc->n", self.qp.c_tilt, d_angle)
                + np.einsum("nkc,kc->n", self.qp.c_rate, d_euler))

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
            if self.settings.takeoff_hold_heading:
                r[4], r[5] = x[4], 0.0
                self._yaw_state = None   # after lift-off the yaw limiter starts where the vehicle points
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

    def track(self, mv) -> None:
        """The command the plant got in the last step was another controller's (hot standby):
        the disturbance observer predicts with it, and the input-rate term starts from it, so a
        standby's estimate does not wind up against commands that never acted (bumpless
        transfer). ``mv`` [(RPS)^2], clipped to the hard limits as the simulator applies it."""
        mv = np.clip(np.asarray(mv, dtype=float), self.model.mv_min, self.model.mv_max)
        self.u_prev = self.model.normalised_from_mv(mv)

    def step(self, x, r, battery_voltage_v: float | None = None, plan=None) -> ControlResult:
        """Motor command for measured state x and reference r (both in STATE_NAMES order);
        battery_voltage_v [V]: the measured pack voltage the lift-limited tilt is computed at
        (None, NaN or <= 0: MpcSettings.design_voltage_v); plan: where the reference goes next,
        (values, rates) after 1..M more periods, each (M, 4) [roll, pitch, yaw, altitude] with
        M >= plan_steps (ReferenceShaper.plan), read with tilt_preview (None: r alone).

        One function of 138 lines, on purpose: it is the oracle of sixton_mpc_step_planned and
        keeps the C step's phases in the C step's order, line for line, so that a difference
        between the two points at one line (tests/test_codegen.py)."""
        x = np.asarray(x, dtype=float)
        r = np.asarray(r, dtype=float)
        if not (np.isfinite(x).all() and np.isfinite(r).all()):
            return self.failsafe(f"{'state' if not np.isfinite(x).all() else 'reference'} has NaN/inf")
        if plan is not None and self.settings.tilt_preview:
            plan = self.checked_plan(plan)
            if plan is None:
                return self.failsafe("reference plan has NaN/inf")
        x, r = x.copy(), r.copy()
        if self._yaw_reference is not None:
            # the reference heading comes wrapped to (-pi, pi]: continued across the seam, so that
            # the observer, the lag prediction and the yaw limiter never see its 2 pi jump
            r[4] = unwrap_near(r[4], self._yaw_reference)
        self._yaw_reference = float(r[4])
        x[4] = r[4] + wrap_angle(x[4] - r[4])  # yaw error the short way round
        yaw_error = float(r[4] - x[4])   # the heading's against the one given (settled_climb_shift)
        if self.settings.takeoff_altitude_m > 0:
            r = self._takeoff_reference(x, r)
        lead = self.settings.tilt_reference_lead_s
        preview = None
        if (self.settings.tilt_preview and plan is not None and self._released_tilt is None
                and x[6] >= self.settings.takeoff_altitude_m):
            # the plan's stages lead s..s+N periods ahead of r: the QP sees the ramp go on and stop
            s, n = self._lead_steps, self.settings.horizon
            values, rates = plan
            preview = values[s:s + n], rates[s:s + n]
            if s > 0:
                r = r.copy()
                r[[0, 2]], r[[1, 3]] = values[s - 1], rates[s - 1]
        elif lead > 0:
            # where the tilt references are going: the QP holds them over its horizon
            r = r.copy()
            r[0] += lead * r[1]
            r[2] += lead * r[3]
        if self._yaw_limited:
            r = self._feasible_yaw(x, r)
        tilt_limits = np.full(2, self.settings.max_tilt_rad)
        cos_min = 1.0   # the lift-limited tilt's cosine at the measured voltage (thrust_margin > 0)
        if self._cos_min is not None:
            cos_min = self._cos_min
            if battery_voltage_v is not None and math.isfinite(battery_voltage_v) and battery_voltage_v > 0:
                if self._cos_min_at[0] != battery_voltage_v:   # the pack voltage changes slowly
                    self._cos_min_at = (battery_voltage_v, lift_cos_min(self._vehicle, self.settings,
                                                                        battery_voltage_v))
                cos_min = self._cos_min_at[1]
            tilt_cos_min = cos_min
            if self.settings.tilt_yields_to_braking:
                tilt_cos_min = braking_cos_min(cos_min, x[7], x[6] - self.settings.min_altitude_m, self._gravity)
            tilt_reference = r[0:3:2]
            if preview is not None:
                # the lift budget shared for the tilt the plan reaches within the horizon, not the
                # present one's: a plan ramping on past the lift-limited tilt is held at it
                tilt_reference = np.maximum(np.abs(tilt_reference), np.abs(preview[0]).max(axis=0))
            tilt_limits = lift_limited_tilt(tilt_reference, self.settings.max_tilt_rad, tilt_cos_min,
                                            TILT_FLOOR_RAD)
        if self.settings.feasible_target and (abs(r[0]) > tilt_limits[0] or abs(r[2]) > tilt_limits[1]):
            # the closest steady state the constraints allow (target calculation): a tilt beyond
            # the soft limit is held at the limit, not chased with the slack
            r = r.copy()
            for angle, limit in ((0, tilt_limits[0]), (2, tilt_limits[1])):
                if abs(r[angle]) > limit:
                    r[angle], r[angle + 1] = math.copysign(limit, r[angle]), 0.0
        limit = self.settings.altitude_error_limit_m
        if limit > 0 and abs(r[6] - x[6]) > limit:
            r = r.copy()
            r[6] = x[6] + math.copysign(limit, r[6] - x[6])
        c_preview = None
        if preview is not None:
            c_preview = self._tilt_preview_term(r, *preview, tilt_limits if self.settings.feasible_target
                                                else np.full(2, np.inf))
        known, angle_drift = np.zeros(4), np.zeros(3)
        if self.settings.kinematics == "body":
            # body rates as the rate states, the rest of the kinematics as eq. 4's f
            terms = rigid_body_terms(x, self._inertia, self._gravity)
            x, known, angle_drift = terms.state, terms.accel_drift, terms.angle_drift
            r = r.copy()
            r[1:6:2] = body_rates(r[0], r[2], r[1:6:2])
        d = self._observe(x, known, angle_drift)
        x_qp = x
        if self.settings.lag_compensation_steps:
            # the state the first move will act on: the last command still acting for the lag
            x_qp = self.lag.predict(x, self.u_prev, d, angle_drift)
        c = self.qp.linear_term(x_qp, r, d, self.u_prev, angle_drift)
        if self.settings.yaw_preview and self._yaw_state is not None:
            c = c + self._yaw_preview_term(r)
        if c_preview is not None:
            c = c + c_preview
        b = self.qp.bounds(x_qp, d, known[3], angle_drift)
        if self.settings.takeoff_climb_accel_mps2 > 0 and x[6] < self.settings.takeoff_altitude_m:
            b[self.qp.climb_rows] += self.settings.takeoff_climb_accel_mps2 - self.settings.acceleration_limits[3]
        s = self.settings
        b[self.qp.climb_rows] += braking_climb_shift(s, x_qp[7])
        b[self.qp.climb_rows] += settled_climb_shift(s, r[0] - x_qp[0], r[2] - x_qp[2], yaw_error, r[5], x_qp[7])
        if self._cos_min is not None:
            b[self._tilt_rows] += tilt_limits[self._tilt_row_axis] - self.settings.max_tilt_rad
        if self.settings.descent_brake_share > 0:
            floor = None if s.descent_floor_band_m < 0 else x_qp[6] - max(r[6] - s.descent_floor_band_m,
                                                                          s.min_altitude_m)
            brake = descent_brake_accel(s.descent_brake_share, cos_min, s.thrust_margin,
                                        math.cos(r[0]) * math.cos(r[2]), self._gravity)
            b[self.qp.descent_rows] += descent_bound_shift(x_qp[6] - s.min_altitude_m, s.descent_rate_gain,
                                                           brake, floor)
        info = None
        if self.solver_settings.solver == "gpad":
            c, b = c.astype(self._dtype), b.astype(self._dtype)
            w, info = self._gpad.solve(c, b)
            status = GPAD_STATUS.get(info.status, SOLVER_INVALID_INPUT)
            iterations, elapsed, gap = info.iterations, info.solve_time, float(info.gap)
            exact_finish_steps = int(info.exact_finish_steps)
        else:
            w, status, iterations, elapsed = self._osqp.solve(c, b)
            gap, exact_finish_steps = -1.0, 0
        if self.on_solve is not None:
            self.on_solve(c, b, w, info)
        if status in (SOLVER_INFEASIBLE, SOLVER_INVALID_INPUT) or w is None or not np.all(np.isfinite(w)):
            result = self.failsafe("QP infeasible" if status == SOLVER_INFEASIBLE else "solver failed")
            result.solver_status = status if status != SOLVER_SOLVED else SOLVER_INVALID_INPUT
            result.iterations, result.exact_finish_steps = iterations, exact_finish_steps
            return result
        w = np.asarray(w, dtype=float)
        u = w[:N_U]
        mv_raw = self.model.mv_from_normalised(u)
        mv = np.clip(mv_raw, self.model.mv_min, self.model.mv_max)  # hard limits hold, whatever the solver did
        saturated = bool(np.any(np.abs(mv - mv_raw) > 1e-9 * self.model.mv_half_range))
        self.u_prev = self.model.normalised_from_mv(mv)
        cost = float(0.5 * w @ self.qp.H @ w + c @ w)
        violation = float(max(0.0, np.max(self.qp.G @ w - b)))
        nu = self.qp.n_inputs
        return ControlResult(mv=mv, solver_status=status, iterations=int(iterations),
                             exact_finish_steps=exact_finish_steps,
                             solve_time_s=float(elapsed),
                             cost=cost, violation=violation, slack_stage=float(max(w[nu], 0.0)),
                             slack_terminal=float(max(w[nu + 1], 0.0)), saturated=saturated, disturbance=d.copy(),
                             within_envelope=self.envelope.contains(x, r, d),
                             suboptimality_bound=max(gap, 0.0) if gap != -1 else -1.0)
