"""The baseline controller (no ROS): cascaded PID per axis and the eq. 3 mixer.

Per axis (roll, pitch, yaw): angle loop (P) -> rate set-point (+ the reference's rate as
feed-forward) -> rate loop (PID, derivative on measurement, filtered, anti-windup) -> angular
acceleration command. Altitude: position loop (P) -> climb-rate set-point -> rate loop (PID) ->
vertical acceleration, plus the hover feed-forward and the tilt compensation 1/(cos phi cos theta).

Mixer: the four acceleration commands [phi_dd, theta_dd, psi_dd, h_dd] become six MV commands
through the minimum-norm inverse (in MVs normalised by their half range) of the eq. 3 allocation
at the 14 V battery map, around the hover trim. Saturation priority (documented choice, a common
one for multirotors): keep roll and pitch authority, give up collective first (shift all rotors
together within the limits), then yaw, then scale roll/pitch down; the result always lies within
the eq. 1 limits.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from sixton_core.angles import wrap_angle
from sixton_core.control_result import SOLVER_NONE, ControlResult

SAMPLE_TIME_S = 0.01  # the control period the cascade is discretised at [s] (the paper's Ts)


class PidConfigError(ValueError):
    """A gain or limit is out of range."""


@dataclass
class Pid:
    """One PID with derivative on measurement (first-order filter) and conditional-integration
    anti-windup (the integral stops while the output is saturated in the error's direction).
    Units: output per unit of error; ``output_limit`` symmetric."""

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    derivative_filter_s: float = 0.02   # time constant of the derivative filter [s]
    output_limit: float = math.inf
    antiwindup: bool = True

    def __post_init__(self):
        for name in ("kp", "ki", "kd", "derivative_filter_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise PidConfigError(f"PID {name} must be finite and >= 0, got {value}")
        if not self.output_limit > 0:
            raise PidConfigError(f"PID output_limit must be > 0, got {self.output_limit}")
        self.reset()

    def reset(self) -> None:
        self.integral = 0.0
        self._last_measurement = None
        self._derivative = 0.0

    def step(self, setpoint: float, measurement: float, dt: float, feed_forward: float = 0.0) -> float:
        error = setpoint - measurement
        if self._last_measurement is not None and self.kd:
            raw = -(measurement - self._last_measurement) / dt   # on measurement: no kick on set-point steps
            alpha = dt / (self.derivative_filter_s + dt)
            self._derivative += alpha * (raw - self._derivative)
        self._last_measurement = measurement
        u_raw = feed_forward + self.kp * error + self.ki * self.integral + self.kd * self._derivative
        u = min(max(u_raw, -self.output_limit), self.output_limit)
        pushing_further = u != u_raw and (error > 0) == (u_raw > u)
        if self.ki and not (self.antiwindup and pushing_further):
            self.integral += dt * error
        return u


class Mixer:
    """Acceleration commands -> six MVs within the hard limits (see the module docstring)."""

    def __init__(self, vehicle):
        from sixton_sim.vehicle import linear_model

        _, B = linear_model(vehicle)
        gain = vehicle.battery_gain(vehicle.nominal_voltage_v)
        self.allocation = B[[1, 3, 5, 7]] * gain            # accelerations per MV deviation
        self.trim = vehicle.hover_mv(vehicle.nominal_voltage_v)
        self.mv_min, self.mv_max = vehicle.mv_limits()
        self.half_range = (self.mv_max - self.mv_min) / 2
        self.inverse = self.half_range[:, None] * np.linalg.pinv(self.allocation * self.half_range)

    def allocate(self, mv: np.ndarray) -> np.ndarray:
        """The accelerations [phi_dd, theta_dd, psi_dd, h_dd] that an MV command produces (eq. 3)."""
        return self.allocation @ (np.asarray(mv) - self.trim)

    def mix(self, acc: np.ndarray) -> tuple[np.ndarray, bool]:
        """MV command for the acceleration command; (mv, saturated)."""
        acc = np.asarray(acc, dtype=float)
        parts = [self.inverse[:, :2] @ acc[:2], self.inverse[:, 2] * acc[2], self.inverse[:, 3] * acc[3]]
        mv = self.trim + sum(parts)
        if np.all(mv >= self.mv_min) and np.all(mv <= self.mv_max):
            return mv, False
        collective = self.inverse[:, 3]
        attitude, yaw = parts[0], parts[1]
        for yaw_scale, att_scale in self._degradations():
            base = self.trim + att_scale * attitude + yaw_scale * yaw
            interval = self._collective_interval(base, collective)
            if interval is not None:
                lo, hi = interval
                shift = min(max(acc[3], lo), hi)   # as close to the commanded collective as fits
                return np.clip(base + shift * collective, self.mv_min, self.mv_max), True
        return np.clip(self.trim, self.mv_min, self.mv_max), True

    def _collective_interval(self, base: np.ndarray, direction: np.ndarray):
        """The collective accelerations s with mv_min <= base + s*direction <= mv_max, or None."""
        lo, hi = -math.inf, math.inf
        for b, d, mn, mx in zip(base, direction, self.mv_min, self.mv_max, strict=True):
            if abs(d) < 1e-15:
                if not mn <= b <= mx:
                    return None
                continue
            a, c = (mn - b) / d, (mx - b) / d
            lo, hi = max(lo, min(a, c)), min(hi, max(a, c))
        return (lo, hi) if lo <= hi else None

    @staticmethod
    def _degradations():
        """Give up yaw first, then roll/pitch, in 5 % steps."""
        steps = [1 - k / 20 for k in range(21)]
        yield from ((y, 1.0) for y in steps)
        yield from ((0.0, a) for a in steps[1:])


@dataclass(frozen=True)
class PidGains:
    """Cascade gains. Angle loops [1/s], rate loops [1/s] (accel per rate error), integrals
    [1/s^2], limits on the rate set-points [rad/s, m/s] and on the accelerations."""

    # roll, pitch, yaw. Yaw is slow on this vehicle: drag torques give only ~1.5 rad/s^2 at trim
    # (the mixer's yaw column spends the whole MV range on that), so its loop is tuned to it.
    angle_kp: tuple = (6.0, 6.0, 2.0)
    rate_kp: tuple = (25.0, 25.0, 4.0)
    rate_ki: tuple = (10.0, 10.0, 1.0)
    rate_kd: tuple = (0.3, 0.3, 0.0)
    rate_limit: tuple = (3.0, 3.0, 0.8)           # [rad/s]
    angular_acceleration_limit: tuple = (60.0, 60.0, 1.5)  # [rad/s^2]
    altitude_kp: float = 1.5                      # [1/s]
    climb_kp: float = 4.0                         # [1/s]
    climb_ki: float = 2.0                         # [1/s^2]
    climb_limit: float = 10.0                     # [m/s], the paper's maximum climb
    vertical_acceleration_limit: float = 8.0      # [m/s^2]
    derivative_filter_s: float = 0.02
    # Landed logic (as flight stacks do): below this altitude reading the roll/pitch set-points are
    # level, the heading is held and the attitude integrators are held, so that they cannot wind
    # up against the ground.
    takeoff_altitude_m: float = 0.2

    def validate(self) -> None:
        for name in ("angle_kp", "rate_kp", "rate_ki", "rate_kd", "rate_limit", "angular_acceleration_limit"):
            values = getattr(self, name)
            if len(values) != 3 or not all(math.isfinite(v) and v >= 0 for v in values):
                raise PidConfigError(f"PID gain '{name}' must be 3 numbers >= 0 (roll, pitch, yaw), got {values}")
        for name in ("rate_limit", "angular_acceleration_limit"):
            if min(getattr(self, name)) <= 0:
                raise PidConfigError(f"PID gain '{name}' must be > 0")
        for name in ("altitude_kp", "climb_kp", "climb_ki", "climb_limit", "vertical_acceleration_limit",
                     "derivative_filter_s", "takeoff_altitude_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise PidConfigError(f"PID gain '{name}' must be finite and >= 0, got {value}")
        if self.climb_limit <= 0 or self.vertical_acceleration_limit <= 0:
            raise PidConfigError("PID climb_limit and vertical_acceleration_limit must be > 0")


class CascadedPid:
    """The A3R-style baseline law: ``step(x, r)`` -> ControlResult, like MpcController."""

    solver_name = ""
    iteration_limit = 0
    iteration_bound = 0

    def __init__(self, vehicle, gains: PidGains, sample_time_s: float = SAMPLE_TIME_S, failsafe_mv_scale: float = 0.97):
        gains.validate()
        self.gains, self.dt = gains, sample_time_s
        self.gravity = vehicle.gravity_mps2
        self.mixer = Mixer(vehicle)
        self.failsafe_mv = failsafe_mv_scale * self.mixer.trim
        g = gains
        self.angle = [Pid(kp) for kp in g.angle_kp]
        self.rate = [Pid(kp, ki, kd, g.derivative_filter_s, lim)
                     for kp, ki, kd, lim in zip(g.rate_kp, g.rate_ki, g.rate_kd, g.angular_acceleration_limit,
                                                strict=True)]
        self.altitude = Pid(g.altitude_kp)
        self.climb = Pid(g.climb_kp, g.climb_ki, 0.0, g.derivative_filter_s, g.vertical_acceleration_limit)

    def reset(self) -> None:
        for pid in [*self.angle, *self.rate, self.altitude, self.climb]:
            pid.reset()

    def track(self, mv) -> None:
        """The command the plant got in the last step was another controller's (hot standby):
        nothing to do. The cascade's states (integrals, derivative filters) follow the measured
        errors alone, so a standby PID is already where the flying one is."""

    def failsafe(self, reason: str) -> ControlResult:
        self.reset()
        return ControlResult(mv=self.failsafe_mv.copy(), solver_status=SOLVER_NONE, iterations=0,
                             solve_time_s=0.0, cost=0.0, violation=0.0, slack_stage=0.0, slack_terminal=0.0,
                             saturated=False, failsafe_reason=reason)

    def step(self, x, r, battery_voltage_v: float | None = None) -> ControlResult:
        """Motor command for state x and reference r; the battery voltage [V] is not used (the
        cascade's integrators absorb its drop), taken for the MpcController's signature."""
        x, r = np.asarray(x, dtype=float), np.asarray(r, dtype=float)
        for name, v in (("state", x), ("reference", r)):
            if not np.all(np.isfinite(v)):
                return self.failsafe(f"{name} has NaN/inf")
        dt, g = self.dt, self.gains
        acc = np.zeros(4)
        landed = x[6] < g.takeoff_altitude_m
        for axis in range(3):
            angle, rate = x[2 * axis], x[2 * axis + 1]
            angle_ref, rate_ref = r[2 * axis], r[2 * axis + 1]
            if landed:
                # on the gear: level, and the heading held where it points (the gear's friction
                # holds the yaw; a yaw demand there only takes the rotors' range from the lift:
                # heavier vehicles of the robustness campaign never lifted off)
                angle_ref, rate_ref = (0.0, 0.0) if axis < 2 else (angle, 0.0)
                self.rate[axis].integral = 0.0
            error = angle_ref - angle
            if axis == 2:
                error = wrap_angle(error)  # yaw the short way round
            rate_sp = self.angle[axis].step(error, 0.0, dt, feed_forward=rate_ref)
            rate_sp = min(max(rate_sp, -g.rate_limit[axis]), g.rate_limit[axis])
            acc[axis] = self.rate[axis].step(rate_sp, rate, dt)
        climb_sp = self.altitude.step(r[6], x[6], dt, feed_forward=r[7])
        climb_sp = min(max(climb_sp, -g.climb_limit), g.climb_limit)
        a_z = self.climb.step(climb_sp, x[7], dt)
        tilt = max(math.cos(x[0]) * math.cos(x[2]), 0.5)   # beyond 60 degrees: no more compensation
        acc[3] = (self.gravity + a_z) / tilt - self.gravity
        mv, saturated = self.mixer.mix(acc)
        return ControlResult(mv=mv, solver_status=SOLVER_NONE, iterations=0, solve_time_s=0.0, cost=0.0,
                             violation=0.0, slack_stage=0.0, slack_terminal=0.0, saturated=saturated)


def pid_settings_of(params: dict) -> tuple[PidGains, float]:
    """(gains, sample time [s]) of a flat parameter mapping (the PidGains fields and
    ``sample_time_s``, each optional: missing ones keep PidGains' defaults), validated; an
    unknown name or a wrong type is a PidConfigError naming it."""
    import dataclasses

    defaults = {f.name: f.default for f in dataclasses.fields(PidGains)}
    params = dict(params)
    dt = params.pop("sample_time_s", SAMPLE_TIME_S)
    unknown = sorted(set(params) - set(defaults))
    if unknown:
        raise PidConfigError(f"unknown PID parameter(s) {unknown}; allowed: {sorted([*defaults, 'sample_time_s'])}")
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not 0 < dt <= 1:
        raise PidConfigError(f"parameter 'sample_time_s' must be in (0, 1] s, got {dt!r}")
    gains = {}
    for name, value in params.items():
        default = defaults[name]
        if isinstance(default, tuple):
            if not isinstance(value, (list, tuple)) or len(value) != len(default) or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                raise PidConfigError(f"parameter '{name}' must be a list of {len(default)} numbers, got {value!r}")
            value = tuple(float(v) for v in value)
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            raise PidConfigError(f"parameter '{name}' must be a number, got {value!r}")
        gains[name] = value
    result = PidGains(**gains)
    result.validate()
    return result, float(dt)


def build_pid(vehicle, params: dict, failsafe_mv_scale: float = 0.97) -> CascadedPid:
    """A CascadedPid from a flat parameter mapping (pid_settings_of)."""
    gains, dt = pid_settings_of(params)
    return CascadedPid(vehicle, gains, sample_time_s=dt, failsafe_mv_scale=failsafe_mv_scale)


def pid_linear_law(pid: CascadedPid) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C, D) of the cascade linearised at hover, unsaturated and airborne: q+ = A q + B x,
    u = C q + D x, x the measured state (MpcController's order), u the command as normalised MV
    deviations (MV - trim) / half range, positive feedback convention (u = K(z) x). States q: the
    three rate-loop integrals, their three derivative filters and last rates, the climb integral.
    The tilt compensation 1/(cos phi cos theta) has zero slope at hover."""
    g, dt = pid.gains, pid.dt
    alpha = dt / (g.derivative_filter_s + dt)
    nq, nx = 10, 8
    A, B = np.zeros((nq, nq)), np.zeros((nq, nx))
    C_acc, D_acc = np.zeros((4, nq)), np.zeros((4, nx))
    for axis in range(3):
        i_int, i_der, i_last = axis, 3 + axis, 6 + axis
        angle, rate = 2 * axis, 2 * axis + 1
        # e = rate set-point - rate = -kp_angle * angle - rate (zero reference)
        e_x = np.zeros(nx)
        e_x[angle], e_x[rate] = -g.angle_kp[axis], -1.0
        A[i_int, i_int] = 1.0
        B[i_int] = dt * e_x
        kd = g.rate_kd[axis]
        # D_k = (1 - alpha) D_(k-1) + alpha (-(rate_k - last) / dt)
        A[i_der, i_der], A[i_der, i_last] = 1 - alpha, alpha / dt
        B[i_der, rate] = -alpha / dt
        B[i_last, rate] = 1.0
        C_acc[axis, i_int] = g.rate_ki[axis]
        C_acc[axis, [i_der, i_last]] = kd * A[i_der, [i_der, i_last]]
        D_acc[axis] = g.rate_kp[axis] * e_x
        D_acc[axis, rate] += kd * B[i_der, rate]
    e_z = np.zeros(nx)
    e_z[6], e_z[7] = -g.altitude_kp, -1.0
    A[9, 9] = 1.0
    B[9] = dt * e_z
    C_acc[3, 9] = g.climb_ki
    D_acc[3] = g.climb_kp * e_z
    mix = pid.mixer.inverse / pid.mixer.half_range[:, None]   # accelerations -> normalised MVs
    return A, B, mix @ C_acc, mix @ D_acc
