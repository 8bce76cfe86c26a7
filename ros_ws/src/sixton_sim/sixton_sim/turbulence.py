"""Dryden turbulence (MIL-F-8785C, low altitude), seeded, at the vehicle's airspeed: the gust
velocity [m/s, world ENU] the simulator adds to the mean wind (issue #34, item 1).

The spectra are the specification's, in spatial frequency Omega [rad/m] (Taylor's frozen field:
the vehicle flies through the gust field at its airspeed V, so a time step T covers V T of it):

    longitudinal  Phi_u = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2)
    lateral       Phi_v = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2
    vertical      Phi_w   likewise with sigma_w, L_w

with, below 1000 ft (h in ft, at least 10 ft): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, W20 the wind speed at
20 ft (light turbulence: 15 kt = 7.7 m/s; moderate: 30 kt; severe: 45 kt).

Each filter is advanced exactly over the distance flown, delta = V T / L in its own length
scale: the longitudinal one as a first-order Gauss-Markov process, the others as the two-state
realisation of (1 + sqrt(3) s) / (1 + s)^2 with their noise covariance integrated in closed form,
so the stationary standard deviations are sigma_u, sigma_v, sigma_w for any T and any V (no
discretisation error). The u axis lies along the mean horizontal wind (east without one), v to
its left, w up. Below AIRSPEED_FLOOR_MPS the field is still flown through at that speed: the
specification assumes V well above the gusts, and at hover in still air a frozen field would not
move at all.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

FT_M = 0.3048
AIRSPEED_FLOOR_MPS = 1.0        # the least speed the gust field passes the vehicle at [m/s]
ALTITUDE_FLOOR_FT = 10.0        # the specification's low-altitude model holds from 10 ft


@dataclass(frozen=True)
class DrydenScales:
    """Standard deviations [m/s] and length scales [m] of the three gust components at one altitude."""

    sigma_mps: tuple[float, float, float]
    length_m: tuple[float, float, float]


def dryden_scales(wind20_mps: float, altitude_m: float) -> DrydenScales:
    """MIL-F-8785C low-altitude intensities and scales for the wind speed at 20 ft ``wind20_mps``
    [m/s] at the altitude ``altitude_m`` [m] (at least 10 ft)."""
    h_ft = max(altitude_m / FT_M, ALTITUDE_FLOOR_FT)
    shape = 0.177 + 0.000823 * h_ft
    sigma_w = 0.1 * wind20_mps
    sigma_uv = sigma_w / shape ** 0.4
    length_uv = h_ft / shape ** 1.2 * FT_M
    return DrydenScales((sigma_uv, sigma_uv, sigma_w), (length_uv, length_uv, h_ft * FT_M))


def _second_order_step(delta: float) -> tuple[np.ndarray, np.ndarray]:
    """Transition and noise covariance of the states [z, z'] of (1 + s)^2 z = n (unit white noise)
    over ``delta`` length scales: z'' = n - z - 2 z'."""
    e = math.exp(-delta)
    phi = e * np.array([[1 + delta, delta], [-delta, 1 - delta]])
    e2 = e * e
    i0 = (1 - e2) / 2
    i1 = (1 - e2 * (1 + 2 * delta)) / 4
    i2 = (1 - e2 * (1 + 2 * delta + 2 * delta * delta)) / 4
    q = np.array([[i2, i1 - i2], [i1 - i2, i0 - 2 * i1 + i2]])
    return phi, q


def _cholesky2(q: np.ndarray) -> np.ndarray:
    """Lower factor of a 2x2 covariance (a semi-definite one, as delta -> 0, without a NaN)."""
    a = math.sqrt(max(q[0, 0], 0.0))
    b = q[1, 0] / a if a > 0 else 0.0
    c = math.sqrt(max(q[1, 1] - b * b, 0.0))
    return np.array([[a, 0.0], [b, c]])


class DrydenTurbulence:
    """The three Dryden gust components, advanced one period at a time.

    ``wind20_mps`` [m/s]: the wind speed at 20 ft that sets the intensity (0: no turbulence);
    ``seed``: the generator's seed (the same seed, the same gusts)."""

    def __init__(self, wind20_mps: float, seed: int = 0):
        if not (math.isfinite(wind20_mps) and wind20_mps >= 0):
            raise ValueError(f"turbulence wind20_mps must be a finite number >= 0 [m/s], got {wind20_mps!r}")
        self.wind20_mps = float(wind20_mps)
        self._rng = np.random.default_rng(seed)
        self._u = 0.0                       # longitudinal, in units of sigma_u
        self._v = np.zeros(2)               # lateral filter states [z, z']
        self._w = np.zeros(2)               # vertical filter states
        self._started = False

    def _start(self) -> None:
        """Draw the filters from their stationary distributions (no transient at the start)."""
        self._u = float(self._rng.standard_normal())
        self._v = np.array([0.5, 0.5]) * self._rng.standard_normal(2)   # stationary covariance diag(1/4, 1/4)
        self._w = np.array([0.5, 0.5]) * self._rng.standard_normal(2)
        self._started = True

    def gust(self, altitude_m: float, mean_wind_mps) -> np.ndarray:
        """The gust velocity now [m/s, world ENU] at ``altitude_m`` [m], the u axis along the
        horizontal part of ``mean_wind_mps``; the first call draws the filters' stationary state."""
        if self.wind20_mps == 0:
            return np.zeros(3)
        if not self._started:
            self._start()
        return self._gust(dryden_scales(self.wind20_mps, altitude_m), mean_wind_mps)

    def step(self, period_s: float, altitude_m: float, airspeed_mps: float, mean_wind_mps) -> np.ndarray:
        """Fly ``period_s`` [s] at ``airspeed_mps`` [m/s] through the field at ``altitude_m`` [m];
        then the gust as ``gust`` gives it."""
        if self.wind20_mps == 0:
            return np.zeros(3)
        if not self._started:
            self._start()
        scales = dryden_scales(self.wind20_mps, altitude_m)
        distance = max(airspeed_mps, AIRSPEED_FLOOR_MPS) * period_s
        a = math.exp(-distance / scales.length_m[0])
        self._u = a * self._u + math.sqrt(1 - a * a) * float(self._rng.standard_normal())
        for axis, states in ((1, self._v), (2, self._w)):
            phi, q = _second_order_step(distance / scales.length_m[axis])
            states[:] = phi @ states + _cholesky2(q) @ self._rng.standard_normal(2)
        return self._gust(scales, mean_wind_mps)

    def _gust(self, scales: DrydenScales, mean_wind_mps) -> np.ndarray:
        # (1 + sqrt(3) s) z of the lateral and vertical filters: unit stationary variance
        v, w = (states[0] + math.sqrt(3) * states[1] for states in (self._v, self._w))
        u, v, w = (s * g for s, g in zip(scales.sigma_mps, (self._u, v, w), strict=True))
        east, north = float(mean_wind_mps[0]), float(mean_wind_mps[1])
        speed = math.hypot(east, north)
        cos_h, sin_h = (east / speed, north / speed) if speed > 0 else (1.0, 0.0)
        return np.array([u * cos_h - v * sin_h, u * sin_h + v * cos_h, w])
