"""Tilt against lift: how far a tilt set-point may go before the rotors stop carrying the vehicle,
and the lift a sink asks for. Shared by both controllers (the MPC's lift-limited tilt rows, the
PID's tilt cap)."""
from __future__ import annotations

import math


def stopping_deceleration(climb_rate_mps: float, height_m: float, least_height_m: float) -> float:
    """The upward deceleration [m/s^2] that stops the present sink (-climb_rate [m/s]) within
    ``height_m`` [m], taken as at least ``least_height_m`` (at the ground itself any sink would ask
    for infinite lift): sink^2 / (2 height); 0 while climbing."""
    sink = max(-climb_rate_mps, 0.0)
    return sink * sink / (2 * max(height_m, least_height_m))


def lift_tilt_scale(roll_rad: float, pitch_rad: float, cos_min: float) -> float:
    """Largest s in [0, 1] with cos(s roll) cos(s pitch) >= cos_min: the share of a tilt
    set-point, both axes shrunk together (the tilt's direction kept), at which the thrust's
    vertical share cos(phi) cos(theta) still reaches cos_min. 1 when the set-point meets it
    already, 0 when nothing but level does (cos_min >= 1). Only tilts up to pi/2 count (beyond,
    the product turns positive again while the thrust points down)."""
    largest = max(abs(roll_rad), abs(pitch_rad))
    top = 1.0 if largest <= math.pi / 2 else math.pi / 2 / largest
    if top == 1.0 and math.cos(roll_rad) * math.cos(pitch_rad) >= cos_min:
        return 1.0
    lo, hi = 0.0, top          # cos(s a) cos(s b) = cos_min, decreasing in s
    for _ in range(40):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if math.cos(mid * roll_rad) * math.cos(mid * pitch_rad) >= cos_min else (lo, mid)
    return lo
