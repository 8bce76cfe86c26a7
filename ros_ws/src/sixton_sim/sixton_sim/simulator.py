"""Fixed-step simulation of the Sixton: RK4 substeps under a zero-order hold of the motor command,
motor limits and battery map, ground contact, disturbance profiles and sensor noise (no ROS)."""
from __future__ import annotations

import collections
import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from sixton_core.angles import wrap_angle
from sixton_core.constants import CONTROL_PERIOD_S
from sixton_core.vehicle import (
    POS,
    QUAT,
    RATES,
    ROTORS,
    VEL,
    VehicleParams,
    derivative,
    euler_rates,
    euler_zyx,
    quat_from_euler,
    quat_to_rotation,
)

from . import _dynamics
from .turbulence import DrydenTurbulence


class ProfileError(ValueError):
    """A disturbance profile is malformed."""


@dataclass(frozen=True)
class Profile:
    """Piecewise-linear time profile through (time [s], value) points; constant outside them."""

    times_s: tuple[float, ...]
    values: tuple[float, ...]

    @classmethod
    def from_points(cls, points, name: str) -> Profile:
        """From [[t0, v0], [t1, v1], ...] or the flat [t0, v0, t1, v1, ...] a ROS parameter holds."""
        flat = [float(v) for row in points for v in (row if isinstance(row, (list, tuple)) else [row])]
        if len(flat) < 2 or len(flat) % 2:
            raise ProfileError(f"{name}: need time/value pairs, got {len(flat)} numbers")
        times, values = tuple(flat[0::2]), tuple(flat[1::2])
        if not all(math.isfinite(v) for v in flat):
            raise ProfileError(f"{name}: values must be finite")
        if any(b <= a for a, b in itertools.pairwise(times)):
            raise ProfileError(f"{name}: times must increase strictly, got {list(times)}")
        return cls(times, values)

    @classmethod
    def constant(cls, value: float) -> Profile:
        return cls((0.0,), (float(value),))

    def __call__(self, t: float) -> float:
        return float(np.interp(t, self.times_s, self.values))

    def at(self, t: np.ndarray) -> np.ndarray:
        """The profile at every time of an array (same shape)."""
        return np.interp(t, self.times_s, self.values)


@dataclass(frozen=True)
class Disturbances:
    """Unmodelled inputs: the mean wind per axis [m/s, world ENU], Dryden turbulence over it
    (turbulence.py), battery voltage [V], sensor noise."""

    wind_up_mps: Profile = field(default_factory=lambda: Profile.constant(0.0))
    wind_east_mps: Profile = field(default_factory=lambda: Profile.constant(0.0))
    wind_north_mps: Profile = field(default_factory=lambda: Profile.constant(0.0))
    turbulence_wind20_mps: float = 0.0   # Dryden intensity: the wind speed at 20 ft [m/s]; 0: none
    turbulence_seed: int = 0
    battery_voltage_v: Profile = field(default_factory=lambda: Profile.constant(14.0))
    attitude_noise_rad: float = 0.0      # std of the noise on roll, pitch, yaw
    rate_noise_radps: float = 0.0        # std of the noise on their rates
    altitude_noise_m: float = 0.0        # std of the noise on h
    climb_rate_noise_mps: float = 0.0    # std of the noise on h_dot
    seed: int = 0


@dataclass
class Measurement:
    """What the simulator publishes for one instant (see sixton_msgs/VehicleState)."""

    time_s: float
    roll: float
    pitch: float
    yaw: float
    roll_rate: float
    pitch_rate: float
    yaw_rate: float
    altitude: float
    climb_rate: float
    position_m: np.ndarray
    velocity_mps: np.ndarray
    orientation_wxyz: np.ndarray
    body_rates_radps: np.ndarray
    rotor_speed_rpm: np.ndarray
    battery_voltage_v: float
    wind_mps: np.ndarray
    on_ground: bool

    def mpc_state(self) -> np.ndarray:
        """x = [phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot] of the paper."""
        return np.array([self.roll, self.roll_rate, self.pitch, self.pitch_rate, self.yaw, self.yaw_rate,
                         self.altitude, self.climb_rate])


class CommandError(ValueError):
    """A motor command that cannot be applied (wrong length, NaN/inf)."""


class SixtonSimulator:
    """The vehicle from rest on the ground; ``step(mv)`` advances one control period."""

    def __init__(self, params: VehicleParams, disturbances: Disturbances | None = None,
                 period_s: float = CONTROL_PERIOD_S, substep_s: float = 0.001, initial_yaw_rad: float = 0.0,
                 command_delay_steps: int = 0):
        if not (period_s > 0 and substep_s > 0 and substep_s <= period_s):
            raise ValueError(f"need 0 < substep_s <= period_s, got {substep_s}, {period_s}")
        if isinstance(command_delay_steps, bool) or not isinstance(command_delay_steps, int) \
                or command_delay_steps < 0:
            raise ValueError(f"command_delay_steps must be an int >= 0, got {command_delay_steps!r}")
        self.params = params
        self.disturbances = disturbances or Disturbances()
        self.period_s = period_s
        self.substeps = max(1, round(period_s / substep_s))
        self.time_s = 0.0
        self.steps = 0
        self._rng = np.random.default_rng(self.disturbances.seed)
        self._turbulence = DrydenTurbulence(self.disturbances.turbulence_wind20_mps, self.disturbances.turbulence_seed)
        self._gust = np.zeros(3)   # the turbulence of this period [m/s, ENU], held over its substeps
        self._noise_step, self._noise = -1, np.zeros(8)   # the draw of step _noise_step
        self.x = np.zeros(19)
        self.x[QUAT] = quat_from_euler(0.0, 0.0, initial_yaw_rad)
        # motors idle at their lower speed limit on the ground
        self.x[ROTORS] = params.speed_min_rps
        self.on_ground = True
        self.mv_min, self.mv_max = params.mv_limits()
        self._gust = self._turbulence.gust(self.x[2] + params.altitude_offset_m, self.mean_wind_mps(0.0))
        self._dynamics_params = params.dynamics_vector()
        # transport delay between controller and ESCs: a command acts command_delay_steps periods
        # after it is given; until then the motors idle at their lower limit (rest on the ground)
        self.command_delay_steps = command_delay_steps
        self._queued = collections.deque([self.mv_min.copy()] * command_delay_steps)

    def _delayed(self, mv: np.ndarray) -> np.ndarray:
        """The command that acts this period (mv itself without a delay)."""
        if not self.command_delay_steps:
            return mv
        self._queued.append(mv)
        return self._queued.popleft()

    def place_hovering(self, altitude_m: float) -> None:
        """Put the vehicle in the air at rest, rotors at their hover speeds (for tests and trims)."""
        self.x[2] = altitude_m - self.params.altitude_offset_m
        self.x[VEL] = 0.0
        self.x[RATES] = 0.0
        self.x[ROTORS] = self.params.hover_speed_rps
        self.on_ground = self.x[2] <= 0.0

    @staticmethod
    def check_command(mv) -> np.ndarray:
        """The command as a float array of 6, or CommandError saying what is wrong."""
        arr = np.asarray(mv, dtype=float)
        if arr.shape != (6,):
            raise CommandError(f"motor command needs 6 values, got {arr.size}")
        if not np.all(np.isfinite(arr)):
            raise CommandError(f"motor command has NaN/inf at rotor {int(np.argmin(np.isfinite(arr))) + 1}")
        return arr

    def speed_command_rps(self, mv: np.ndarray, voltage_v) -> np.ndarray:
        """What the ESCs make of an MV command: clipped to the MV range, through the battery map,
        within the eq. 1 speed limits. ``voltage_v`` may be an (n, 1) array: then (n, 6)."""
        mv = np.clip(mv, self.mv_min, self.mv_max)
        speed = np.sqrt(self.params.battery_gain(voltage_v) * mv)
        return np.clip(speed, self.params.speed_min_rps, self.params.speed_max_rps)

    def mean_wind_mps(self, t) -> np.ndarray:
        """The profiles' wind [m/s, world ENU] at the time(s) ``t`` [s]: shape t.shape + (3,)."""
        d = self.disturbances
        return np.stack([d.wind_east_mps.at(np.asarray(t, float)), d.wind_north_mps.at(np.asarray(t, float)),
                         d.wind_up_mps.at(np.asarray(t, float))], axis=-1)

    def wind_mps(self, t: float) -> np.ndarray:
        """The air's velocity at the vehicle [m/s, world ENU]: the profiles' mean wind and this
        period's turbulence."""
        return self.mean_wind_mps(t) + self._gust

    def _advance_turbulence(self) -> None:
        """The next period's gust (held over it), the field flown through at the airspeed the
        vehicle has at the end of this one."""
        if self._turbulence.wind20_mps == 0:
            return
        mean = self.mean_wind_mps(self.time_s)
        airspeed = float(np.linalg.norm(self.x[VEL] - mean - self._gust))
        altitude = float(self.x[2] + self.params.altitude_offset_m)
        self._gust = self._turbulence.step(self.period_s, altitude, airspeed, mean)

    def _substep_inputs(self, mv: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """Per RK4 substep of this period: the speed command [RPS] (the battery map at the
        substep's start, (n, 6)), the wind [m/s, ENU] at its start, middle and end (n, 3, 3),
        and the substep h [s]."""
        h = self.period_s / self.substeps
        starts = [self.time_s]
        for _ in range(self.substeps - 1):
            starts.append(starts[-1] + h)  # summed as the clock advances, not j * h
        t = np.array(starts)
        voltage = self.disturbances.battery_voltage_v.at(t)
        wind = self.mean_wind_mps(np.column_stack([t, t + h / 2, t + h])) + self._gust
        return self.speed_command_rps(mv, voltage[:, None]), wind, h

    def step(self, mv) -> None:
        """Advance one period with the command held (zero-order hold), RK4 substeps: in C
        (csrc/sixton_dynamics.c, about 40x faster than step_reference, which it is tested against)."""
        cmd, wind, h = self._substep_inputs(self._delayed(self.check_command(mv)))
        self.on_ground = _dynamics.rk4_substeps(self.x, self._dynamics_params, self.substeps, h, cmd.ravel(),
                                                wind.ravel(), self.on_ground)
        self._end_period()

    def step_reference(self, mv) -> None:
        """The same period in Python (vehicle.derivative): the reference of the C step."""
        cmd, wind, h = self._substep_inputs(self._delayed(self.check_command(mv)))
        p = self.params
        for j in range(self.substeps):
            wind0, wind_h, wind1 = wind[j]
            x = self.x
            k1 = derivative(p, x, cmd[j], wind0)
            k2 = derivative(p, x + h / 2 * k1, cmd[j], wind_h)
            k3 = derivative(p, x + h / 2 * k2, cmd[j], wind_h)
            k4 = derivative(p, x + h * k3, cmd[j], wind1)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            x[QUAT] /= np.linalg.norm(x[QUAT])
            self.x = x
            self._ground_contact()
        self._end_period()

    def _end_period(self) -> None:
        self.steps += 1
        # keep the clock an exact multiple of the period (no drift from summing substeps)
        self.time_s = self.steps * self.period_s
        self._advance_turbulence()

    def _ground_contact(self) -> None:
        """The landing gear cannot sink; while the rotors do not carry the weight it holds the
        vehicle still (friction of the gear on the ground)."""
        x = self.x
        if x[2] > 0.0:
            self.on_ground = False
            return
        x[2] = 0.0
        thrust_up = float(self.params.thrust_coeff @ (x[ROTORS] ** 2))
        lift = thrust_up * quat_to_rotation(x[QUAT])[2, 2]
        if lift <= self.params.mass_kg * self.params.gravity_mps2 or x[5] <= 0.0:
            x[VEL] = 0.0
            x[RATES] = 0.0
            self.on_ground = True

    def measurement(self, noisy: bool = True) -> Measurement:
        """Sensor view of the current state (noise from the seeded generator if configured). The
        noise is drawn once per step: every view of one step is the same (a state re-sent in
        lockstep, or read twice, carries the same values), and step k's noise is the k-th draw
        however often the step was read."""
        x, d = self.x, self.disturbances
        roll, pitch, yaw = euler_zyx(x[QUAT])
        rates = euler_rates(roll, pitch, x[RATES])
        altitude = x[2] + self.params.altitude_offset_m
        climb = x[5]
        if noisy and (d.attitude_noise_rad or d.rate_noise_radps or d.altitude_noise_m or d.climb_rate_noise_mps):
            if self._noise_step != self.steps:
                self._noise_step, self._noise = self.steps, self._rng.standard_normal(8)
            n = self._noise
            roll, pitch, yaw = roll + d.attitude_noise_rad * n[0], pitch + d.attitude_noise_rad * n[1], \
                yaw + d.attitude_noise_rad * n[2]
            rates = rates + d.rate_noise_radps * n[3:6]
            altitude += d.altitude_noise_m * n[6]
            climb += d.climb_rate_noise_mps * n[7]
        return Measurement(
            time_s=self.time_s, roll=roll, pitch=pitch, yaw=wrap_angle(yaw),
            roll_rate=float(rates[0]), pitch_rate=float(rates[1]), yaw_rate=float(rates[2]),
            altitude=float(altitude), climb_rate=float(climb), position_m=x[POS].copy(),
            velocity_mps=x[VEL].copy(), orientation_wxyz=x[QUAT].copy(), body_rates_radps=x[RATES].copy(),
            rotor_speed_rpm=60.0 * x[ROTORS], battery_voltage_v=d.battery_voltage_v(self.time_s),
            wind_mps=self.wind_mps(self.time_s), on_ground=self.on_ground)
