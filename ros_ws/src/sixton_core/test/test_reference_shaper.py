"""Reference shaper: limits never exceeded, the target is reached, pass-through is exact, yaw
turns the short way round."""
import numpy as np
import pytest
from sixton_core.angles import wrap_angle
from sixton_core.reference_shaper import (
    ReferenceShaper,
    ShaperConfigError,
    ShaperSettings,
    as_state_reference,
    second_order_plan,
)

TARGETS = [np.array([0.26, -0.26, 0.785, 5.0]), np.array([-0.5, 0.3, -2.0, 1.0]), np.array([0.0, 0.0, 0.0, 0.1])]


@pytest.mark.parametrize("mode", ["slew", "second_order"])
def test_limits_hold_and_the_target_is_reached(mode):
    settings = ShaperSettings(mode=mode)
    shaper = ReferenceShaper(settings)
    shaper.reset([0, 0, 0, 0.1])
    dt = 0.01
    rate_lim, acc_lim = np.array(settings.rate_limits), np.array(settings.acceleration_limits)
    previous_rate = np.zeros(4)
    for target in TARGETS:
        for _ in range(1500):
            before = shaper.value.copy()
            value, rate = shaper.step(target, dt)
            assert np.all(np.abs(rate) <= rate_lim * (1 + 1e-9))
            assert np.allclose((value - before) / dt, rate)
            if mode == "second_order":
                assert np.all(np.abs(rate - previous_rate) <= acc_lim * dt * (1 + 1e-9) + 1e-12)
            # never beyond the target by more than one step at the acceleration limit
            beyond = 0.0 if mode == "slew" else acc_lim * dt * dt
            assert np.all(np.abs(value - target) <= np.abs(before - target) + beyond + 1e-12)
            previous_rate = rate
        assert np.allclose(value, target, atol=1e-9)
        assert np.allclose(rate, 0.0, atol=1e-6)


def test_climb_takes_as_long_as_the_papers_limit_says():
    shaper = ReferenceShaper(ShaperSettings())
    shaper.reset([0, 0, 0, 0.1])
    steps = 0
    while shaper.step([0, 0, 0, 5.0], 0.01)[0][3] < 5.0:
        steps += 1
    assert steps == pytest.approx(49, abs=1)  # 4.9 m at 10 m/s


def test_pass_through_is_exact():
    shaper = ReferenceShaper(ShaperSettings(mode="off"))
    for target in TARGETS:
        value, rate = shaper.step(target, 0.01)
        assert np.array_equal(value, target) and np.array_equal(rate, np.zeros(4))


def test_state_reference_layout():
    assert np.array_equal(as_state_reference(np.array([1, 2, 3, 4]), np.array([5, 6, 7, 8])),
                          [1, 5, 2, 6, 3, 7, 4, 8])


@pytest.mark.parametrize(("kwargs", "message"), [({"mode": "fast"}, "mode"),
                                                 ({"rate_limits": (1.0, 1.0, 1.0)}, "rate_limits"),
                                                 ({"acceleration_limits": (1.0, 1.0, 1.0, -1.0)}, "acceleration")])
def test_bad_settings_are_named(kwargs, message):
    with pytest.raises(ShaperConfigError, match=message):
        ReferenceShaper(ShaperSettings(**kwargs))


def test_second_order_plan_is_the_shapers_path_ahead():
    """The plan from the shaper's state is exactly the values the shaper then steps through."""
    settings = ShaperSettings(mode="second_order", rate_limits=(0.8, 1, 1, 1), acceleration_limits=(1.2, 1, 1, 1))
    shaper = ReferenceShaper(settings)
    shaper.reset([0.0, 0, 0, 0])
    for _ in range(30):
        shaper.step([0.785, 0, 0, 0], 0.01)
    values, rates = second_order_plan(float(shaper.value[0]), float(shaper.velocity[0]), 0.785, 0.8, 1.2, 0.01, 200)
    for v, w in zip(values, rates, strict=True):
        value, rate = shaper.step([0.785, 0, 0, 0], 0.01)
        assert (value[0], rate[0]) == (v, w)
    assert values[-1] == 0.785 and rates[-1] == 0.0


@pytest.mark.parametrize("mode", ["slew", "second_order"])
def test_a_yaw_step_across_the_seam_goes_through_pi_not_zero(mode):
    """-3.0 -> 3.0 rad is 0.28 rad the short way, down through -pi = pi: the shaped heading never
    comes near 0, it is given out in (-pi, pi], and its rate is what it moves by, the seam too
    (the heading inside stays continuous), within the same limits."""
    settings = ShaperSettings(mode=mode)
    shaper = ReferenceShaper(settings)
    shaper.reset([0, 0, -3.0, 4.0])
    dt, yaw_rate_limit, yaw_acc_limit = 0.01, settings.rate_limits[2], settings.acceleration_limits[2]
    values, rates = [-3.0], [0.0]
    for _ in range(200):
        value, rate = shaper.step([0, 0, 3.0, 4.0], dt)
        values.append(value[2])
        rates.append(rate[2])
    values, rates = np.array(values), np.array(rates)
    assert np.all((values > -np.pi) & (values <= np.pi))
    beyond = 0.0 if mode == "slew" else yaw_acc_limit * dt * dt      # as in the test above
    assert np.all(np.abs(values) >= 3.0 - beyond - 1e-9)            # not through 0
    assert np.any(np.diff(values) > np.pi)                          # across the seam, as published
    moved = wrap_angle(np.diff(values))
    assert np.allclose(moved, rates[1:] * dt, atol=1e-12)
    assert np.all(np.abs(rates) <= yaw_rate_limit * (1 + 1e-9))
    assert np.all(rates <= beyond / dt + 1e-12)                     # down through pi (but the come-back)
    if mode == "second_order":
        assert np.all(np.abs(np.diff(rates)) <= yaw_acc_limit * dt * (1 + 1e-9) + 1e-12)
    assert values[-1] == pytest.approx(3.0, abs=1e-9) and rates[-1] == pytest.approx(0.0, abs=1e-6)
    assert np.sum(np.abs(moved)) == pytest.approx(2 * np.pi - 6.0, abs=2 * beyond + 1e-9)
    assert shaper.value[2] == pytest.approx(3.0 - 2 * np.pi)        # inside: continuous


def test_pass_through_takes_the_yaw_on_the_circle():
    shaper = ReferenceShaper(ShaperSettings(mode="off"))
    shaper.step([0, 0, -3.0, 1.0], 0.01)
    value, rate = shaper.step([0, 0, 3.0, 1.0], 0.01)
    assert value[2] == pytest.approx(3.0, abs=1e-15) and np.array_equal(rate, np.zeros(4))
    assert shaper.value[2] == pytest.approx(3.0 - 2 * np.pi)        # the next step starts from the near branch


@pytest.mark.parametrize("mode", ["slew", "second_order", "off"])
def test_the_plan_is_where_the_shaper_goes_and_leaves_it_where_it_is(mode):
    """plan(target, n, dt): the (value, rate) pairs of the next n steps towards a held target,
    from the shaper's present state, which stays as it was."""
    shaper = ReferenceShaper(ShaperSettings(mode=mode))
    shaper.reset([0.0, 0.1, 0.2, 1.0])
    for _ in range(7):    # under way: moving, with a rate
        shaper.step(TARGETS[1], 0.01)
    value, velocity = shaper.value.copy(), shaper.velocity.copy()
    values, rates = shaper.plan(TARGETS[0], 60, 0.01)
    assert np.array_equal(shaper.value, value) and np.array_equal(shaper.velocity, velocity)
    twin = ReferenceShaper(ShaperSettings(mode=mode))
    twin.value, twin.velocity = value.copy(), velocity.copy()
    expected = [twin.step(TARGETS[0], 0.01) for _ in range(60)]
    assert np.array_equal(values, np.array([v for v, _ in expected]))
    assert np.array_equal(rates, np.array([w for _, w in expected]))
    assert values.shape == rates.shape == (60, 4)
    with pytest.raises(ShaperConfigError, match="plan steps"):
        shaper.plan(TARGETS[0], 0, 0.01)
