"""The baseline controller (no ROS): cascaded PID per axis and the eq. 3 mixer.

Per axis (roll, pitch, yaw): angle loop (P) -> rate set-point (+ the reference's rate as
feed-forward) -> rate loop (PID, derivative on measurement, filtered, anti-windup) -> angular
acceleration command. Altitude: position loop (P) -> climb-rate set-point -> rate loop (PID) ->
vertical acceleration, plus the hover feed-forward and the tilt compensation 1/(cos phi cos theta).

Mixer: the four acceleration commands [phi_dd, theta_dd, psi_dd, h_dd] become six MV commands
through the minimum-norm inverse (in MVs normalised by their half range) of the eq. 3 allocation
at the 14 V battery map, around the hover trim; the result always lies within the eq. 1 limits.

Priorities when the rotors cannot give what every channel asks: lift first, then roll and pitch,
then yaw (as flight stacks do: PX4's multicopter position control limits the tilt by the thrust
left for lift, its mixer gives up yaw first).

- Lift share: the collective may take (1 - thrust_margin) of the rotors' full thrust, and leaves
  the same share above the rotors' least; the rest is the attitude torques' room.
- Tilt cap: the roll and pitch set-points are shrunk together (their rates 0), the tilt's
  direction kept, until cos(phi) cos(theta) >= m (g + a_stop) / lift share at the battery
  voltage (the full thrust through the vehicle's battery map; an unknown voltage is
  PidGains.design_voltage_v), a_stop the deceleration that stops a sink above the ground: a
  tilt the lift share cannot carry is not asked.
- Saturated mixer, in this order: (1) the collective is kept at least at the lift the vehicle
  needs, within the lift share: what holds the altitude at the measured tilt and voltage, plus
  a_stop while sinking, less what the climb loop would take to stop a climb (its climb rate is
  a reserve); (2) roll and pitch in full, yaw given up towards zero (never reversed) as far as
  they need; if even no yaw leaves room, roll and pitch scaled down together, yaw none; (3) the
  collective asked beyond the needed lift (a faster climb) gets what the torques leave. Every
  integrator whose command the mixer cut stops integrating in the cut direction.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cache

import numpy as np
from sixton_core.angles import wrap_angle
from sixton_core.constants import CONTROL_PERIOD_S, FAILSAFE_MV_SCALE
from sixton_core.control_result import SOLVER_NONE, ControlResult
from sixton_core.schema import Param, check, from_settings
from sixton_core.tilt import lift_tilt_scale, stopping_deceleration

SAMPLE_TIME_S = CONTROL_PERIOD_S  # the control period the cascade is discretised at [s] (the paper's Ts)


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
        self._last_increment = 0.0

    def hold(self, direction: float) -> None:
        """The last output was cut after this PID (a mixer's saturation) in ``direction`` (> 0: it
        got less than it asked upwards): take back the last integration if it pushed that way."""
        if self.antiwindup and self._last_increment * direction > 0:
            self.integral -= self._last_increment
            self._last_increment = 0.0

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
        self._last_increment = 0.0
        if self.ki and not (self.antiwindup and pushing_further):
            self._last_increment = dt * error
            self.integral += self._last_increment
        return u


@cache
def _basic_patterns(n: int, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(bases (k, m), their complements (k, n - m), the 2^(n-m) bound patterns) of an n-variable
    box with m equality rows."""
    bases = np.array(list(itertools.combinations(range(n), m)), dtype=int)
    others = np.array([[j for j in range(n) if j not in b] for b in bases], dtype=int)
    corners = np.array(list(itertools.product((False, True), repeat=n - m)), dtype=bool)
    return bases, others, corners


class BoxSlice:
    """The least and the largest f @ x over {x : E x = e, lo <= x <= hi} for one E and f and any
    e and box (``extremes``). A linear objective over a bounded polytope takes its extremes at
    basic solutions (m free variables, every other one at a bound); with the mixer's at most 8
    variables and 4 rows all of them (at most 1120) are enumerated: exact, and the bases'
    inverses are computed once."""

    def __init__(self, E: np.ndarray, f: np.ndarray, tol: float = 1e-9):
        E = np.asarray(E, dtype=float)
        m, n = E.shape
        self._row_scale = np.linalg.norm(E, axis=1)
        E = E / self._row_scale[:, None]           # rows of unit length: one singularity threshold
        bases, others, self._corners = _basic_patterns(n, m)
        EB = np.moveaxis(E[:, bases], 1, 0)       # (k, m, m)
        keep = np.abs(np.linalg.det(EB)) > 1e-9
        self._bases, self._others = bases[keep], others[keep]
        self._inverse_t = np.linalg.inv(EB[keep]).transpose(0, 2, 1)
        self._EN_t = E[:, self._others].transpose(1, 2, 0)                          # (k, n - m, m)
        self._f_basic, self._f_other = f[self._bases][:, :, None], f[self._others][:, :, None]
        self._n, self._tol = n, tol

    def extremes(self, e: np.ndarray, lo: np.ndarray, hi: np.ndarray):
        """((f_min, x_min), (f_max, x_max)), or None if the set is empty (tol: slack on the box)."""
        xN = np.where(self._corners[None], hi[self._others][:, None, :], lo[self._others][:, None, :])  # (k, p, n-m)
        xB = (np.asarray(e, dtype=float) / self._row_scale - xN @ self._EN_t) @ self._inverse_t      # (k, p, m)
        lo_b, hi_b = lo[self._bases][:, None], hi[self._bases][:, None]
        feasible = ((xB >= lo_b - self._tol) & (xB <= hi_b + self._tol)).all(axis=-1)
        if not feasible.any():
            return None
        value = (xB @ self._f_basic)[..., 0] + (xN @ self._f_other)[..., 0]
        out = []
        for pick in (np.where(feasible, value, np.inf).argmin(), np.where(feasible, value, -np.inf).argmax()):
            k, q = divmod(int(pick), value.shape[1])
            x = np.empty(self._n)
            x[self._bases[k]], x[self._others[k]] = xB[k, q], xN[k, q]
            out.append((float(value[k, q]), x))
        return tuple(out)


class Mixer:
    """Acceleration commands -> six MVs within the hard limits, with the priorities of the module
    docstring. ``thrust_margin``: the share of the full thrust the collective leaves to the
    attitude torques at the top and at the bottom of its range (PidGains.thrust_margin)."""

    def __init__(self, vehicle, thrust_margin: float = 0.0):
        from sixton_core.vehicle import linear_model

        _, B = linear_model(vehicle)
        gain = vehicle.battery_gain(vehicle.nominal_voltage_v)
        self.allocation = B[[1, 3, 5, 7]] * gain            # accelerations per MV deviation
        self.trim = vehicle.hover_mv(vehicle.nominal_voltage_v)
        self.mv_min, self.mv_max = vehicle.mv_limits()
        self.half_range = (self.mv_max - self.mv_min) / 2
        self.inverse = self.half_range[:, None] * np.linalg.pinv(self.allocation * self.half_range)
        # in MV deviations from trim normalised by the half range, w = (mv - trim) / half_range:
        # accelerations G w within the box [lo, hi]
        G = self._G = self.allocation * self.half_range
        self._lo, self._hi = (self.mv_min - self.trim) / self.half_range, (self.mv_max - self.trim) / self.half_range
        self._pinv = np.linalg.pinv(G)
        # roll and pitch as asked, yaw s_y and collective s_c within bounds (x = [w, s_y, s_c]),
        # the yaw the objective; the collective given the torques
        E = np.zeros((4, 8))
        E[:, :6], E[2, 6], E[3, 7] = G, -1.0, -1.0
        self._torques = BoxSlice(E, np.eye(8)[6])
        self._collective = BoxSlice(G[:3], G[3])
        # the nearest command to the minimum-norm one: w0 + N z, N the null space of G; the box
        # is a z <= b; the optimum is the origin's projection onto an edge's line or a vertex
        N = np.linalg.svd(G)[2][4:].T
        a = np.vstack([N, -N])
        self._null, self._a, self._edges = N, a, a / np.einsum("ij,ij->i", a, a)[:, None]
        i, j = np.triu_indices(len(a), 1)
        det = a[i, 0] * a[j, 1] - a[i, 1] * a[j, 0]
        i, j, det = i[np.abs(det) > 1e-12], j[np.abs(det) > 1e-12], det[np.abs(det) > 1e-12]
        self._pairs = (i, j, a[j, 1] / det, a[i, 1] / det, a[i, 0] / det, a[j, 0] / det)
        # the collective of all rotors at their least and their largest command (the 14 V map's
        # accelerations: thrust is linear in the MV, so its shares hold at every voltage)
        g = vehicle.gravity_mps2
        c_empty, c_full = float(G[3] @ self._lo), float(G[3] @ self._hi)
        alone = self._collective.extremes(np.zeros(3), self._lo, self._hi)
        self.collective_range = (alone[0][0], alone[1][0])   # with zero torques: the collective alone
        # the lift share: thrust_margin of the full thrust kept from the collective, at the top
        # and at the bottom, for the torques
        self.lift_range = (max(c_empty + thrust_margin * (g + c_full), self.collective_range[0]),
                           min((1 - thrust_margin) * (g + c_full) - g, self.collective_range[1]))

    def allocate(self, mv: np.ndarray) -> np.ndarray:
        """The accelerations [phi_dd, theta_dd, psi_dd, h_dd] that an MV command produces (eq. 3)."""
        return self.allocation @ (np.asarray(mv) - self.trim)

    def mix(self, acc: np.ndarray, hold: float = math.inf) -> tuple[np.ndarray, bool]:
        """MV command for the acceleration command; (mv, saturated). ``hold``: the collective
        [m/s^2, as acc[3]] that keeps the vehicle from sinking; the collective is kept at least
        at it (within the lift share) before the torques, what it asks beyond only gets what they
        leave."""
        acc = np.asarray(acc, dtype=float)
        parts = [self.inverse[:, :2] @ acc[:2], self.inverse[:, 2] * acc[2], self.inverse[:, 3] * acc[3]]
        mv = self.trim + sum(parts)
        if np.all(mv >= self.mv_min) and np.all(mv <= self.mv_max):
            return mv, False
        low, high = self.lift_range
        need = max(min(hold, high), low)
        # while the torques are settled the collective lies between the lift it needs and the
        # one asked (a smaller one than asked when the lift share is short: never below the need)
        collective = (max(min(acc[3], need), low), max(acc[3], need))
        # roll and pitch in full, the yaw torque given up towards zero (never reversed): the one
        # closest to the yaw asked
        yaw = (min(acc[2], 0.0), max(acc[2], 0.0))
        x_lo, x_hi = np.r_[self._lo, yaw[0], collective[0]], np.r_[self._hi, yaw[1], collective[1]]
        full = self._torques.extremes(np.array([acc[0], acc[1], 0.0, 0.0]), x_lo, x_hi)
        if full is not None:
            got = np.array([acc[0], acc[1], (full[1] if acc[2] >= 0 else full[0])[1][6], acc[3]])
        else:
            k = self._roll_pitch_share(acc[:2], collective)
            got = np.array([k * acc[0], k * acc[1], 0.0, acc[3]])
        # the collective: as close to the one asked as the torques leave (a point between the
        # two extremes gives it within the box: the fallback where rounding leaves no nearer one)
        more = self._collective.extremes(got[:3], self._lo, self._hi)
        if more is None:     # only within rounding of the torques' own limits
            got[3] = float(self._G[3] @ np.clip(self._pinv @ got, self._lo, self._hi))
            fallback = np.clip(self._pinv @ got, self._lo, self._hi)
        else:
            (c_min, w_min), (c_max, w_max) = more
            got[3] = min(max(acc[3], c_min), c_max)
            share = (got[3] - c_min) / (c_max - c_min) if c_max > c_min else 0.0
            fallback = w_min + share * (w_max - w_min)
        w = self._nearest_to_minimum_norm(got, fallback)
        return np.clip(self.trim + self.half_range * w, self.mv_min, self.mv_max), True

    def _roll_pitch_share(self, roll_pitch: np.ndarray, collective: tuple[float, float]) -> float:
        """Yaw dropped: the largest k in [0, 1] with k x (roll, pitch) torques, no yaw torque and
        the collective within ``collective`` [m/s^2] that the limits allow."""
        d = np.asarray(roll_pitch, dtype=float)
        size = float(d @ d)
        if size == 0:
            return 0.0
        G = self._G
        # x = [w, s_c]: on the ray (d1 roll - d0 pitch = 0), no yaw, the collective s_c within
        # its bounds; as far along d as fits
        E = np.zeros((3, 7))
        E[0, :6], E[1, :6], E[2, :6], E[2, 6] = d[1] * G[0] - d[0] * G[1], G[2], G[3], -1.0
        best = BoxSlice(E, np.r_[d @ G[:2] / size, 0.0]).extremes(
            np.zeros(3), np.r_[self._lo, collective[0]], np.r_[self._hi, collective[1]])
        return 0.0 if best is None else min(max(best[1][0], 0.0), 1.0)

    def _nearest_to_minimum_norm(self, acc: np.ndarray, fallback: np.ndarray) -> np.ndarray:
        """The normalised command within the box giving ``acc`` nearest to its minimum-norm one
        (w0 + N z with the least |z|: exact, a 2-D projection onto a polygon), so that the command
        moves continuously while saturated; ``fallback`` (a box point giving acc) where rounding
        leaves none."""
        w0 = self._pinv @ acc
        b = np.concatenate([self._hi - w0, w0 - self._lo])
        tol = 1e-9
        if (b >= -tol).all():
            return w0
        i, j, aj1, ai1, ai0, aj0 = self._pairs
        bi, bj = b[i], b[j]
        z = np.concatenate([self._edges * b[:, None], np.stack([bi * aj1 - bj * ai1, ai0 * bj - aj0 * bi], axis=1)])
        ok = (z @ self._a.T <= b + tol).all(axis=1)
        if not ok.any():
            return fallback
        z = z[ok]
        return w0 + self._null @ z[np.argmin((z * z).sum(axis=1))]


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
    # Priorities under saturation (module docstring): the share of the rotors' full thrust the
    # collective leaves to the attitude torques at the top (and at the bottom) of its range; the
    # tilt set-point is capped so that the rest still carries the weight at the battery voltage.
    # 15 %: the flight stacks' usual thrust ceiling (PX4 recommends 0.8-0.9 of full thrust, so
    # that the motors keep a spread), and the MPC flight profile's thrust_margin, so that both
    # controllers' tilt envelopes rest on one share. It must keep the lift share below the top
    # of the collective alone (no torques: the upper rotors reach their limit first), where the
    # torques have the least room; what it leaves roll and pitch: test_pid.py, the lift share test.
    thrust_margin: float = 0.15
    # the battery voltage [V] the tilt cap assumes when none is measured (None, NaN or <= 0): the
    # paper's low-battery point, the lowest the battery map is measured at (below it the map is
    # extrapolated); a measured voltage above it loosens the cap
    design_voltage_v: float = 11.9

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
        if not (math.isfinite(self.thrust_margin) and 0 <= self.thrust_margin <= 0.49):
            raise PidConfigError(f"PID gain 'thrust_margin' must be in [0, 0.49] (a share of the full thrust), "
                                 f"got {self.thrust_margin}")
        if not (math.isfinite(self.design_voltage_v) and self.design_voltage_v > 0):
            raise PidConfigError(f"PID gain 'design_voltage_v' must be a voltage > 0 V, got {self.design_voltage_v}")


class CascadedPid:
    """The A3R-style baseline law: ``step(x, r)`` -> ControlResult, like MpcController."""

    solver_name = ""
    iteration_limit = 0
    iteration_bound = 0

    def __init__(self, vehicle, gains: PidGains, sample_time_s: float = SAMPLE_TIME_S,
                 failsafe_mv_scale: float = FAILSAFE_MV_SCALE):
        gains.validate()
        self.gains, self.dt = gains, sample_time_s
        self.gravity = vehicle.gravity_mps2
        self.mixer = Mixer(vehicle, gains.thrust_margin)
        self._vehicle = vehicle
        self._lift_at_voltage = (math.nan, None)   # (voltage [V], _lift_at there): the last one computed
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

    def voltage(self, battery_voltage_v: float | None) -> float:
        """The battery voltage [V] the lift is reckoned at: the measured one, or where it is
        unknown (None, NaN or <= 0) PidGains.design_voltage_v."""
        if battery_voltage_v is None or not math.isfinite(battery_voltage_v) or battery_voltage_v <= 0:
            return self.gains.design_voltage_v
        return float(battery_voltage_v)

    def _lift_at(self, voltage_v: float) -> tuple[float, float]:
        """(the lift share [N], the hover collective's factor (g + hover collective) / g in the
        mixer's 14 V terms) at this battery voltage [V]."""
        if self._lift_at_voltage[0] != voltage_v:   # the pack voltage changes slowly
            v = self._vehicle
            lift_n = (1 - self.gains.thrust_margin) * v.full_thrust_n(voltage_v)
            hover = 1 + self.mixer.allocate(v.hover_mv(voltage_v))[3] / self.gravity
            self._lift_at_voltage = (voltage_v, (lift_n, hover))
        return self._lift_at_voltage[1]

    def lift_cos_min(self, battery_voltage_v: float | None, vertical_acceleration_mps2: float = 0.0) -> float:
        """The least cos(phi) cos(theta) of a tilt set-point: the lift share (1 - thrust_margin of
        the full thrust at this battery voltage [V], see ``voltage``) still carries the weight and
        this upward acceleration [m/s^2] there (> 1: not even level)."""
        lift_n, _ = self._lift_at(self.voltage(battery_voltage_v))
        v = self._vehicle
        return v.mass_kg * (self.gravity + vertical_acceleration_mps2) / lift_n

    def braking_acceleration(self, altitude_m: float, climb_rate_mps: float) -> float:
        """The upward acceleration [m/s^2] that stops the present sink before the ground reading
        (the vehicle's altitude offset): sink^2 / (2 height left); 0 while climbing."""
        # a millimetre at least: at the ground reading itself any sink asks for all the lift
        return stopping_deceleration(climb_rate_mps, altitude_m - self._vehicle.altitude_offset_m, 1e-3)

    def lift_limited_reference(self, x, r, battery_voltage_v: float | None = None) -> np.ndarray:
        """The tilt cap: the reference r with its roll and pitch shrunk together, the tilt's
        direction kept, to cos(phi) cos(theta) >= lift_cos_min at this battery voltage [V] and the
        deceleration that stops the measured state x's sink (braking_acceleration), their rates
        0 there (the capped tilt holds still: a rate feed-forward would carry it past the cap);
        r itself where it already meets the cap."""
        r = np.asarray(r, dtype=float)
        cos_min = self.lift_cos_min(battery_voltage_v, self.braking_acceleration(x[6], x[7]))
        share = lift_tilt_scale(r[0], r[2], cos_min)
        if share < 1:
            r = r.copy()
            r[[0, 2]] *= share
            r[[1, 3]] = 0.0
        return r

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
        """Motor command for state x and reference r; battery_voltage_v [V]: the measured pack
        voltage the tilt cap is computed at (None, NaN or <= 0: PidGains.design_voltage_v; the
        cascade's integrators absorb the voltage's effect on the rotors)."""
        x, r = np.asarray(x, dtype=float), np.asarray(r, dtype=float)
        for name, v in (("state", x), ("reference", r)):
            if not np.all(np.isfinite(v)):
                return self.failsafe(f"{name} has NaN/inf")
        dt, g = self.dt, self.gains
        acc = np.zeros(4)
        landed = x[6] < g.takeoff_altitude_m
        voltage = self.voltage(battery_voltage_v)
        stop = self.braking_acceleration(x[6], x[7])
        r = self.lift_limited_reference(x, r, voltage)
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
        # the collective that holds the altitude (and stops a sink before the ground) at this tilt
        # and voltage: kept before the torques; a faster climb is not, and a climbing vehicle may
        # lose what the climb loop would take to stop its climb
        reserve = g.climb_kp * max(x[7], 0.0)
        hold = (self.gravity + stop - reserve) * self._lift_at(voltage)[1] / tilt - self.gravity
        mv, saturated = self.mixer.mix(acc, hold)
        if saturated:
            # what the mixer cut: those integrators stop winding in that direction
            short = acc - self.mixer.allocate(mv)
            for pid, cut, asked in zip([*self.rate, self.climb], short, acc, strict=True):
                if abs(cut) > 1e-9 * (1 + abs(asked)):
                    pid.hold(cut)
        return ControlResult(mv=mv, solver_status=SOLVER_NONE, iterations=0, solve_time_s=0.0, cost=0.0,
                             violation=0.0, slack_stage=0.0, slack_terminal=0.0, saturated=saturated)


# the PID node's law parameters: the one schema (sixton_core.schema), defaults from PidGains
PID_PARAMETERS = (*from_settings(PidGains(), (
    ("angle_kp", "angle loop P gains roll, pitch, yaw [1/s]"),
    ("rate_kp", "rate loop P gains roll, pitch, yaw [rad/s^2 per rad/s]"),
    ("rate_ki", "rate loop I gains roll, pitch, yaw [rad/s^2 per rad]"),
    ("rate_kd", "rate loop D gains roll, pitch, yaw [rad/s^2 per rad/s^2]"),
    ("rate_limit", "rate set-point limits roll, pitch, yaw [rad/s]"),
    ("angular_acceleration_limit", "rate loop output limits roll, pitch, yaw [rad/s^2]"),
    ("altitude_kp", "altitude loop P gain [1/s]", (0.0, 1e3)),
    ("climb_kp", "climb-rate loop P gain [1/s]", (0.0, 1e3)),
    ("climb_ki", "climb-rate loop I gain [1/s^2]", (0.0, 1e3)),
    ("climb_limit", "climb-rate set-point limit [m/s]", (1e-3, 1e3)),
    ("vertical_acceleration_limit", "vertical acceleration limit [m/s^2]", (1e-3, 1e3)),
    ("derivative_filter_s", "derivative filter time constant [s]", (0.0, 10.0)),
    ("takeoff_altitude_m", "below this altitude: level set-points, integrators held [m]", (0.0, 1000.0)),
    ("thrust_margin", "share of the full thrust the collective leaves to the attitude torques; the tilt "
     "set-point is capped so that the rest carries the weight [-]", (0.0, 0.49)),
    ("design_voltage_v", "battery voltage the tilt cap assumes when none is measured [V]", (1.0, 100.0)),
)), Param("sample_time_s", SAMPLE_TIME_S, "control period [s]", (1e-4, 1.0)))


def pid_settings_of(params: dict) -> tuple[PidGains, float]:
    """(gains, sample time [s]) of a flat parameter mapping (PID_PARAMETERS, each optional:
    missing ones keep their defaults), checked against the schema and validated; an unknown
    name, a wrong type or a value out of range is a PidConfigError naming it."""
    unknown = sorted(set(params) - {p.name for p in PID_PARAMETERS})
    if unknown:
        raise PidConfigError(f"unknown PID parameter(s) {unknown}; allowed: {sorted(p.name for p in PID_PARAMETERS)}")
    values = check(params, PID_PARAMETERS, "", error=PidConfigError)
    dt = values.pop("sample_time_s", SAMPLE_TIME_S)
    result = PidGains(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items()})
    result.validate()
    return result, float(dt)


def build_pid(vehicle, params: dict, failsafe_mv_scale: float = FAILSAFE_MV_SCALE) -> CascadedPid:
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
