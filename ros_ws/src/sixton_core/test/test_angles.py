"""Angles on the circle: wrap_angle's range (-pi, pi] exactly, at its boundary too; unwrap_near
and unwrap give the equivalent nearest a reference, and leave an angle alone when it already is."""
import math

import numpy as np
import pytest
from sixton_core.angles import TWO_PI, unwrap, unwrap_near, wrap_angle


def test_wrap_angle_lands_in_minus_pi_exclusive_to_pi_inclusive():
    assert wrap_angle(math.pi) == math.pi
    assert wrap_angle(-math.pi) == math.pi          # math.remainder keeps -pi; the range excludes it
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    below = math.nextafter(-math.pi, 0.0)
    assert wrap_angle(below) == below                # just inside: unchanged
    beyond = math.nextafter(math.pi, 4.0)
    assert -math.pi < wrap_angle(beyond) < -math.pi + 1e-15
    assert wrap_angle(TWO_PI) == 0.0 and wrap_angle(-TWO_PI) == 0.0
    assert wrap_angle(6.0) == pytest.approx(6.0 - TWO_PI, abs=1e-15)
    assert wrap_angle(-3.3) == pytest.approx(TWO_PI - 3.3, abs=1e-15)
    assert math.isnan(wrap_angle(math.inf)) and math.isnan(wrap_angle(math.nan))


def test_wrap_angle_is_exact_and_the_same_for_scalars_and_arrays():
    rng = np.random.default_rng(3)
    angles = np.concatenate([rng.uniform(-40, 40, 2000), rng.uniform(-1e6, 1e6, 200), [math.pi, -math.pi, 0.0]])
    wrapped = wrap_angle(angles)
    assert wrapped.shape == angles.shape
    assert np.all((wrapped > -math.pi) & (wrapped <= math.pi))
    assert [wrap_angle(float(a)) for a in angles] == wrapped.tolist()
    # the IEEE remainder by the float 2 pi, except at its -pi
    expected = [math.remainder(a, TWO_PI) for a in angles]
    assert [math.pi if e == -math.pi else e for e in expected] == wrapped.tolist()
    inside = angles[np.abs(angles) < math.pi]
    assert np.array_equal(wrap_angle(inside), inside)
    assert np.isnan(wrap_angle(np.array([np.inf, np.nan]))).all()


def test_unwrap_near_gives_the_equivalent_nearest_the_reference():
    assert unwrap_near(-3.0, 3.0) == pytest.approx(TWO_PI - 3.0)
    assert unwrap_near(3.0, -3.0) == pytest.approx(3.0 - TWO_PI)
    assert unwrap_near(0.1, 4 * TWO_PI) == pytest.approx(0.1 + 4 * TWO_PI)
    assert unwrap_near(0.3, 0.1) == 0.3              # already nearest: itself, bit for bit
    assert unwrap_near(math.pi, 0.0) == math.pi     # pi from 0 is within (-pi, pi]
    rng = np.random.default_rng(5)
    angle, reference = rng.uniform(-20, 20, 500), rng.uniform(-20, 20, 500)
    near = unwrap_near(angle, reference)
    offset = near - reference
    assert np.all((offset > -math.pi - 1e-12) & (offset <= math.pi + 1e-12))
    assert np.allclose(wrap_angle(near - angle), 0.0, atol=1e-12) | np.allclose(np.abs(wrap_angle(near - angle)),
                                                                                   math.pi, atol=1e-12)
    assert np.allclose(np.cos(near), np.cos(angle)) and np.allclose(np.sin(near), np.sin(angle))
    assert near.tolist() == [unwrap_near(float(a), float(r)) for a, r in zip(angle, reference, strict=True)]


def test_unwrap_makes_a_spinning_heading_continuous():
    heading = np.arange(0, 20, 0.05)                   # four turns and more
    unwrapped = unwrap(wrap_angle(heading))
    assert np.allclose(unwrapped, heading, atol=1e-12)
    assert np.allclose(unwrapped, np.unwrap(wrap_angle(heading)))
    calm = np.array([0.1, 0.5, -0.4, 2.0, 3.1])
    assert np.array_equal(unwrap(calm), calm)        # no change needs it: unchanged
    assert unwrap(np.array([3.0])).tolist() == [3.0] and unwrap(np.array([])).size == 0
