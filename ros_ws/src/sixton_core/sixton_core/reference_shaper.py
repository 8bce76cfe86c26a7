"""Reference shaping (no ROS): per-channel slew-rate limits, optionally with an acceleration
limit (second order), on roll, pitch, yaw and altitude; it also gives the reference rates.

The paper: a meaningful reference respects the vehicle's physics (10 m/s maximum climb, similar
limits on the angular rates); smoothing the user's setpoint through slew-rate limits cut GPAD's
worst case from 340 to 42 iterations without slowing the response.

Channels are in the state order's angle/altitude positions: [roll, pitch, yaw, altitude]
[rad, rad, rad, m]; rates [rad/s, rad/s, rad/s, m/s]; accelerations per s^2.

Yaw lives on the circle: each step its target is taken on the branch nearest the shaped heading,
so a turn goes the short way round (3.0 -> -3.0 rad through pi, 0.28 rad); the shaped heading
is kept continuous inside (its rate has no jump) and given out wrapped to (-pi, pi].
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .angles import unwrap_near, wrap_angle
from .constants import CONTROL_PERIOD_S
from .schema import Param, check, from_settings

CHANNELS = ("roll", "pitch", "yaw", "altitude")
YAW = CHANNELS.index("yaw")


class ShaperConfigError(ValueError):
    """A shaper limit is out of range."""


@dataclass(frozen=True)
class ShaperSettings:
    """Limits per channel [roll, pitch, yaw, altitude]; mode "slew", "second_order" or "off"."""

    mode: str = "slew"
    rate_limits: tuple = (1.0, 1.0, 1.0, 10.0)           # [rad/s, rad/s, rad/s, m/s]; 10 m/s: paper's climb
    acceleration_limits: tuple = (5.0, 5.0, 5.0, 10.0)   # [rad/s^2 ..., m/s^2], second_order only
    # periods of the plan published with each reference (FlightReference's plan_*, plan()); the
    # MPC's tilt_preview reads its lead's and its horizon's (MpcController.plan_steps); 0: none
    plan_steps: int = 30

    def validate(self) -> None:
        if self.mode not in ("slew", "second_order", "off"):
            raise ShaperConfigError(f"shaper mode must be slew, second_order or off, got {self.mode!r}")
        for name in ("rate_limits", "acceleration_limits"):
            values = getattr(self, name)
            if len(values) != 4 or not all(math.isfinite(v) and v > 0 for v in values):
                raise ShaperConfigError(f"shaper {name} must be 4 numbers > 0 (roll, pitch, yaw, altitude), "
                                        f"got {list(values)}")
        steps = self.plan_steps
        if isinstance(steps, bool) or not isinstance(steps, int) or not 0 <= steps <= 1000:
            raise ShaperConfigError(f"shaper plan_steps must be an int in [0, 1000] [periods], got {steps!r}")


SHAPER_LAW_PARAMETERS = from_settings(ShaperSettings(), (
    ("mode", "slew | second_order | off (pass-through)", None, ("slew", "second_order", "off")),
    ("rate_limits", "slew-rate limits roll, pitch, yaw, altitude (10 m/s: the paper's maximum climb) "
     "[rad/s, rad/s, rad/s, m/s]"),
    ("acceleration_limits", "second_order: acceleration limits roll, pitch, yaw, altitude "
     "[rad/s^2, rad/s^2, rad/s^2, m/s^2]"),
    ("plan_steps", "periods of the shaper's plan published with each reference (FlightReference's plan; the "
     "MPC's tilt_preview reads lead + horizon of them); 0: none [periods]", (0, 1000)),
))
# the shaper node's own: how it steps and where its set-points come from
SHAPER_NODE_PARAMETERS = (
    Param("sample_time_s", CONTROL_PERIOD_S, "step per state [s]", (1e-4, 1.0)),
    Param("schedule", [0.0], "setpoint schedule, flat [t [s], roll [rad], pitch [rad], yaw [rad], altitude [m], "
          "...] applied on the state's time (deterministic); [0.0] (no entries): follow /sixton/setpoint instead"),
)
SHAPER_PARAMETERS = SHAPER_LAW_PARAMETERS + SHAPER_NODE_PARAMETERS


def shaper_settings_of(params: dict, where: str = "shaper") -> ShaperSettings:
    """ShaperSettings of a flat mapping of SHAPER_LAW_PARAMETERS (each optional), checked against the
    schema and validated; ShaperConfigError naming the parameter."""
    values = check(params, SHAPER_LAW_PARAMETERS, where, error=ShaperConfigError)
    settings = ShaperSettings(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items()})
    try:
        settings.validate()
    except ShaperConfigError as exc:
        raise ShaperConfigError(f"{where}: {exc}") from None
    return settings


class ReferenceShaper:
    """Call ``step(target, dt)`` once per control period; ``reset(start)`` sets where it starts."""

    def __init__(self, settings: ShaperSettings):
        settings.validate()
        self.settings = settings
        self._rate = np.asarray(settings.rate_limits, dtype=float)
        self._acc = np.asarray(settings.acceleration_limits, dtype=float)
        self.value = None            # shaped [roll, pitch, yaw, altitude], the yaw continuous (unwrapped)
        self.velocity = np.zeros(4)  # its rate

    def reset(self, start) -> None:
        self.value = np.asarray(start, dtype=float).copy()
        self.velocity = np.zeros(4)

    def step(self, target, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Advance by dt [s] towards target; returns (shaped value, shaped rate), the value's yaw
        wrapped to (-pi, pi]."""
        target = np.asarray(target, dtype=float)
        if self.value is not None:
            # the yaw target on the branch nearest the shaped heading: the turn goes the short way
            target = target.copy()
            target[YAW] = unwrap_near(target[YAW], self.value[YAW])
        if self.settings.mode == "off":
            self.value, self.velocity = target.copy(), np.zeros(4)
            return self._output()
        if self.value is None:
            self.reset(target)
        error = target - self.value
        if self.settings.mode == "slew":
            move = np.clip(error, -self._rate * dt, self._rate * dt)
            self.velocity = move / dt
            self.value = self.value + move
        else:
            moved = [second_order_step(float(v), float(w), float(t), float(rl), float(al), dt)
                     for v, w, t, rl, al in zip(self.value, self.velocity, target, self._rate, self._acc, strict=True)]
            self.value = np.array([m[0] for m in moved])
            self.velocity = np.array([m[1] for m in moved])
        return self._output()

    def _output(self) -> tuple[np.ndarray, np.ndarray]:
        """(value, rate) as published: the heading as a REP-103 angle in (-pi, pi]."""
        value = self.value.copy()
        value[YAW] = wrap_angle(value[YAW])
        return value, self.velocity.copy()

    def plan(self, target, steps: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Where the shaper goes next if target stays: its (values, rates) after 1..steps more
        periods of dt [s], each (steps, 4) in the channels' order, from where it is now; the
        shaper itself does not move. A consumer that tracks the shaped reference can see it
        coming (the MPC's stage references, MpcSettings.tilt_preview) instead of holding it."""
        if not (isinstance(steps, int) and steps >= 1):
            raise ShaperConfigError(f"plan steps must be an int >= 1, got {steps!r}")
        saved = (None if self.value is None else self.value.copy(), self.velocity.copy())
        values, rates = np.empty((steps, 4)), np.empty((steps, 4))
        try:
            for k in range(steps):
                values[k], rates[k] = self.step(target, dt)
        finally:
            self.value, self.velocity = saved
        return values, rates


def second_order_step(value: float, velocity: float, target: float, rate_limit: float, accel_limit: float,
                      dt: float) -> tuple[float, float]:
    """One step of the second-order limiter on one channel: (value, velocity) after dt [s]
    towards target, within rate_limit and accel_limit (units per s, per s^2)."""
    # the fastest speed from which braking at a, one step of dt at a time, still stops on the
    # target: n steps cover dt^2 a n (n+1) / 2, so v = a dt (sqrt(1/4 + 2|e|/(a dt^2)) - 1/2)
    error = target - value
    a_dt = accel_limit * dt
    brake = a_dt * (math.sqrt(0.25 + 2 * abs(error) / (a_dt * dt)) - 0.5)
    v_des = math.copysign(min(rate_limit, brake), error) if error != 0 else 0.0
    v_new = velocity + min(max(v_des - velocity, -a_dt), a_dt)
    # the last step lands exactly where that is within the acceleration limit; otherwise it may
    # pass the target by less than a dt^2 and come back
    if abs(v_new * dt) >= abs(error) and abs(error / dt - velocity) <= a_dt:
        return target, error / dt
    return value + v_new * dt, v_new


def second_order_plan(value: float, velocity: float, target: float, rate_limit: float, accel_limit: float,
                      dt: float, steps: int) -> tuple[list, list]:
    """The limiter's next ``steps`` (value, velocity) pairs towards a fixed target, as two lists."""
    values, velocities = [], []
    for _ in range(steps):
        value, velocity = second_order_step(value, velocity, target, rate_limit, accel_limit, dt)
        values.append(value)
        velocities.append(velocity)
    return values, velocities


def as_state_reference(value: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """[phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot] from shaped values and rates."""
    r = np.empty(8)
    r[0::2], r[1::2] = value, rate
    return r
