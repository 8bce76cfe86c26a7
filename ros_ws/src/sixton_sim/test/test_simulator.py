"""Closed behaviour of the simulator: hover, free fall, ground, wind, battery, determinism."""
import numpy as np
import pytest
from sixton_core.vehicle import VehicleParams, default_params_path
from sixton_sim.simulator import CommandError, Disturbances, Profile, ProfileError, SixtonSimulator

PAPER_GUST = Profile.from_points([[0, 0], [10, 0], [20, 5]], "wind")
PAPER_DROP = Profile.from_points([[0, 14.0], [5, 14.0], [15, 11.9]], "battery")


@pytest.fixture(scope="module")
def params():
    return VehicleParams.from_yaml(default_params_path())


def run(sim, mv, seconds):
    for _ in range(round(seconds / sim.period_s)):
        sim.step(mv)
    return sim.measurement()


def test_hover_at_trim_stays_put(params):
    sim = SixtonSimulator(params)
    sim.place_hovering(5.0)
    m = run(sim, params.hover_mv(14.0), 10.0)
    assert np.linalg.norm(m.position_m - [0, 0, 5.0 - 0.10]) < 1e-3
    assert abs(m.roll) < 1e-6 and abs(m.pitch) < 1e-6 and abs(m.yaw) < 1e-6


def test_free_fall_from_altitude(params):
    sim = SixtonSimulator(params)
    sim.place_hovering(50.0)
    sim.x[13:19] = params.speed_min_rps  # motors at idle: thrust well below weight
    low_mv = params.mv_limits()[0]
    m = run(sim, low_mv, 0.5)
    # falling against quadratic drag: m dv/dt = -m a + k v^2, a = g - idle thrust / m, so
    # v(t) = -v_t tanh(a t / v_t), v_t = sqrt(m a / k)
    a = params.gravity_mps2 - params.thrust_coeff @ params.speed_min_rps**2 / params.mass_kg
    v_t = np.sqrt(params.mass_kg * a / params.drag_coeff[2])
    assert m.climb_rate == pytest.approx(-v_t * np.tanh(a * 0.5 / v_t), rel=1e-3)
    assert m.position_m[2] == pytest.approx(49.9 - v_t**2 / a * np.log(np.cosh(a * 0.5 / v_t)), rel=1e-4)


def test_ground_holds_the_vehicle_and_h_reads_the_sensor_offset(params):
    sim = SixtonSimulator(params)
    m = run(sim, params.mv_limits()[0], 2.0)
    assert m.on_ground and m.position_m[2] == 0.0 and m.climb_rate == 0.0
    assert m.altitude == pytest.approx(0.10)
    sim.place_hovering(1.0)
    sim.x[13:19] = params.speed_min_rps
    m = run(sim, params.mv_limits()[0], 3.0)
    assert m.on_ground and m.position_m[2] == 0.0 and m.altitude == pytest.approx(0.10)


def test_upward_wind_lifts_the_vehicle_at_trim(params):
    sim = SixtonSimulator(params, Disturbances(wind_up_mps=PAPER_GUST))
    sim.place_hovering(5.0)
    before = run(sim, params.hover_mv(14.0), 10.0)
    after = run(sim, params.hover_mv(14.0), 10.0)
    assert before.altitude == pytest.approx(5.0, abs=1e-3)
    assert after.altitude > before.altitude + 1.0 and after.climb_rate > 0.5
    assert after.wind_mps[2] == pytest.approx(5.0)


def test_battery_drop_needs_the_papers_new_trims(params):
    sim = SixtonSimulator(params, Disturbances(battery_voltage_v=PAPER_DROP))
    sim.place_hovering(100.0)
    m = run(sim, params.hover_mv(14.0), 15.0)   # old trim on a weak battery: sinks
    assert m.battery_voltage_v == pytest.approx(11.9) and m.climb_rate < -0.5
    sim = SixtonSimulator(params, Disturbances(battery_voltage_v=Profile.constant(11.9)))
    sim.place_hovering(5.0)
    m = run(sim, [1651, 1437] * 3, 5.0)          # the paper's 11.9 V trims hold it
    assert abs(m.altitude - 5.0) < 0.05
    assert m.rotor_speed_rpm[0] == pytest.approx(2218, rel=0.01)
    assert m.rotor_speed_rpm[1] == pytest.approx(2183, rel=0.01)


def test_motor_lag_and_speed_limits(params):
    sim = SixtonSimulator(params)
    sim.step([1e9] * 6)  # far above the MV range: clipped, then the lag
    speeds = sim.measurement().rotor_speed_rpm
    tau = params.motor_time_constant_s
    start, target = params.speed_min_rps * 60, params.speed_max_rps * 60
    assert np.allclose(speeds, target + (start - target) * np.exp(-0.01 / tau), rtol=1e-3)
    m = run(sim, [1e9] * 6, 1.0)
    assert np.allclose(m.rotor_speed_rpm, [2700, 2900, 2700, 2900, 2700, 2900], rtol=1e-6)


def test_two_runs_are_identical_even_with_noise(params):
    def trajectory():
        sim = SixtonSimulator(params, Disturbances(wind_up_mps=PAPER_GUST, altitude_noise_m=0.01, seed=7))
        out = []
        for k in range(300):
            sim.step(params.hover_mv(14.0) * (1.02 if k < 150 else 0.99))
            out.append(sim.measurement().mpc_state())
        return np.array(out)

    assert np.array_equal(trajectory(), trajectory())


def test_a_step_reads_the_same_however_often_it_is_read(params):
    """Lockstep re-sends a state until it is answered: each copy must carry the same noisy values,
    and the noise of later steps must not depend on how many copies there were."""
    def trajectory(reads_per_step):
        sim = SixtonSimulator(params, Disturbances(altitude_noise_m=0.01, attitude_noise_rad=0.01, seed=3))
        out = []
        for k in range(50):
            views = [sim.measurement().mpc_state() for _ in range(reads_per_step(k))]
            assert all(np.array_equal(v, views[0]) for v in views)
            out.append(views[0])
            sim.step(params.hover_mv(14.0))
        return np.array(out)

    once = trajectory(lambda k: 1)
    assert np.array_equal(once, trajectory(lambda k: 1 + k % 4))
    assert np.std(once[:, 6]) > 0.005          # the noise is there: altitude on the ground varies


@pytest.mark.parametrize(("command", "message"), [([1.0] * 5, "needs 6 values"),
                                                  ([1.0, np.nan, 1, 1, 1, 1], "NaN/inf at rotor 2"),
                                                  ([np.inf] * 6, "NaN/inf at rotor 1")])
def test_bad_commands_are_rejected(params, command, message):
    sim = SixtonSimulator(params)
    with pytest.raises(CommandError, match=message):
        sim.step(command)
    assert sim.steps == 0


@pytest.mark.parametrize(("points", "message"), [([[0, 1], [0, 2]], "increase"), ([1, 2, 3], "pairs"),
                                                 ([[0, float("nan")]], "finite")])
def test_bad_profiles_are_rejected(points, message):
    with pytest.raises(ProfileError, match=message):
        Profile.from_points(points, "wind")


def test_profile_accepts_the_flat_ros_parameter_form():
    assert Profile.from_points([0, 0, 10, 0, 20, 5], "wind")(15.0) == pytest.approx(2.5)
