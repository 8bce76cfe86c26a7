"""Angles on the circle (no ROS): the one home of the wrap every angle difference goes through.

Headings are REP-103 angles in (-pi, pi] [rad]; a difference of two of them is taken the short
way round with ``wrap_angle``, and ``unwrap_near`` gives the equivalent of an angle nearest a
reference, so that a quantity that must stay continuous (a shaped heading, a controller's
internal yaw) never sees the 2 pi jump of a wrapped one.
"""
from __future__ import annotations

import math

import numpy as np

TWO_PI = 2 * math.pi


def wrap_angle(angle):
    """``angle`` [rad] wrapped to (-pi, pi] (a float for a scalar, an array for an array).

    Exact: an angle already in (-pi, pi] comes back unchanged (bit for bit), and every other is
    moved by a whole number of the float 2 pi; -pi becomes pi; NaN or inf gives NaN."""
    if np.ndim(angle) == 0:
        if not math.isfinite(angle):
            return math.nan
        r = math.fmod(float(angle), TWO_PI)   # exact, in (-2 pi, 2 pi) with angle's sign
        # both corrections are exact (Sterbenz: r and 2 pi within a factor of two)
        if r > math.pi:
            return r - TWO_PI
        if r <= -math.pi:
            return r + TWO_PI
        return r
    with np.errstate(invalid="ignore"):   # inf -> NaN, as for a scalar
        r = np.fmod(np.asarray(angle, dtype=float), TWO_PI)
    r = np.where(r > math.pi, r - TWO_PI, r)
    return np.where(r <= -math.pi, r + TWO_PI, r)


def unwrap_near(angle, reference):
    """The equivalent of ``angle`` [rad] (it plus a whole number of turns) nearest ``reference``
    [rad]: within (-pi, pi] of it; ``angle`` itself, bit for bit, when it already is. Scalars or
    arrays (broadcast)."""
    offset = np.subtract(angle, reference)
    wrapped = wrap_angle(offset)
    if np.ndim(offset) == 0:
        return float(angle) if wrapped == offset else float(reference + wrapped)
    return np.where(wrapped == offset, angle, reference + wrapped)


def unwrap(angles) -> np.ndarray:
    """A sequence of angles [rad] made continuous: each change taken the short way round (wrapped
    to (-pi, pi]), the first angle kept; the input itself, bit for bit, where no change needs it."""
    angles = np.asarray(angles, dtype=float)
    if angles.size < 2:
        return angles.copy()
    change = np.diff(angles)
    turns = wrap_angle(change) - change   # exactly 0 where the change is already the short way
    return angles + np.concatenate([[0.0], np.cumsum(turns)])
