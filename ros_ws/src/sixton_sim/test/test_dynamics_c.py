"""The C step (csrc/sixton_dynamics.c) against the Python reference (vehicle.derivative)."""
import numpy as np
import pytest
from sixton_core.vehicle import VehicleParams, default_params_path
from sixton_sim import _dynamics
from sixton_sim.simulator import Disturbances, Profile, SixtonSimulator


@pytest.fixture(scope="module")
def params():
    return VehicleParams.from_yaml(default_params_path())


def test_params_vector_matches_the_c_struct(params):
    assert params.dynamics_vector().shape == (_dynamics.N_PARAMS,)


def test_c_step_follows_the_python_reference_through_take_off_wind_and_battery(params):
    """Same commands into both: take-off from the ground (contact), a climb, wind on every axis
    with turbulence and a battery drop, a hard attitude command and motor saturation; states
    agree to rounding."""
    disturbances = Disturbances(wind_up_mps=Profile.from_points([0, 0, 1, 0, 2, 5], "wind"),
                                wind_east_mps=Profile.from_points([0, 0, 0.5, 0, 1.5, 4], "east"),
                                wind_north_mps=Profile.from_points([0, 0, 1, -3], "north"),
                                turbulence_wind20_mps=7.7, turbulence_seed=3,
                                battery_voltage_v=Profile.from_points([0, 14, 2, 14, 3, 11.9], "battery"))
    c_sim, py_sim = SixtonSimulator(params, disturbances), SixtonSimulator(params, disturbances)
    rng = np.random.default_rng(7)
    hover = params.hover_mv(14.0)
    worst, highest_m, airborne_steps = 0.0, 0.0, 0
    for k in range(400):
        mv = hover * (1.0 if k < 20 else 1.15 if k < 150 else 1.0 + 0.3 * rng.standard_normal(6))
        if 300 <= k < 320:
            mv = params.mv_limits()[1] * np.array([1.0, 1.0, 0.0, 0.0, 1.0, 1.0])  # saturated, tipping
        c_sim.step(mv)
        py_sim.step_reference(mv)
        assert c_sim.on_ground == py_sim.on_ground, k
        scale = np.maximum(1.0, np.abs(py_sim.x))
        worst = max(worst, float(np.max(np.abs(c_sim.x - py_sim.x) / scale)))
        assert c_sim.time_s == py_sim.time_s
        highest_m, airborne_steps = max(highest_m, c_sim.x[2]), airborne_steps + (not c_sim.on_ground)
    assert highest_m > 1.0 and airborne_steps > 200  # it did take off and fly
    assert abs(c_sim.x[0]) > 0.1 and abs(c_sim.x[1]) > 0.1   # the horizontal wind moved it
    assert worst < 1e-9, worst


def test_c_step_holds_the_vehicle_on_the_ground_below_hover_thrust(params):
    sim = SixtonSimulator(params)
    for _ in range(100):
        sim.step(params.hover_mv(14.0) * 0.9)
    assert sim.on_ground and sim.x[2] == 0.0 and np.all(sim.x[3:6] == 0.0)


@pytest.mark.parametrize("bad, message", [
    (dict(x=np.zeros(18)), "x: need 19"),
    (dict(x=np.zeros(19, dtype=np.float32)), "x: need 19"),
    (dict(params=np.zeros(5)), "params: need 33"),
    (dict(cmd=np.zeros(7)), "speed_cmd_rps: need 60"),
    (dict(wind=np.zeros(30)), "wind_mps: need 90"),
    (dict(h=0.0), "h > 0"),
])
def test_binding_rejects_wrong_buffers_with_a_clear_error(params, bad, message):
    args = dict(x=np.zeros(19), params=params.dynamics_vector(), substeps=10, h=1e-3, cmd=np.zeros(60),
                wind=np.zeros(90), on_ground=True)
    args.update(bad)
    with pytest.raises(ValueError, match=message):
        _dynamics.rk4_substeps(args["x"], args["params"], args["substeps"], args["h"], args["cmd"], args["wind"],
                               args["on_ground"])


def test_read_only_state_is_refused(params):
    x = np.zeros(19)
    x.flags.writeable = False
    with pytest.raises((ValueError, BufferError)):
        _dynamics.rk4_substeps(x, params.dynamics_vector(), 1, 1e-3, np.zeros(6), np.zeros(9), True)
