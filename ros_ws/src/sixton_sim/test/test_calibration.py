"""The vehicle model through the simulator: the calibration to the paper's hover and climb
figures, the hover trim at rest, the thrust envelope (sixton_core.vehicle) flown open loop."""
import math

import numpy as np
import pytest
from sixton_core.vehicle import QUAT, ROTORS, VehicleParams, default_params_path, feasible_tilt_rad, quat_from_euler
from sixton_sim.simulator import Disturbances, Profile, SixtonSimulator


@pytest.fixture(scope="module")
def params():
    return VehicleParams.from_yaml(default_params_path())


def combined(roll, pitch):
    return math.acos(math.cos(roll) * math.cos(pitch))


@pytest.mark.parametrize(("voltage", "upper", "lower"), [(14.0, 1546, 1362), (11.9, 1651, 1437)])
def test_hover_trims_reproduce_the_paper(params, voltage, upper, lower):
    # Trim found by physics, not read back: the MV at which thrust equals weight at this voltage.
    sim = SixtonSimulator(params)
    gain = params.battery_gain(voltage)
    weight = params.mass_kg * params.gravity_mps2
    share_u = params.thrust_coeff[0] * params.hover_speed_rps[0] ** 2 * 3 / weight
    mv_u = share_u * weight / 3 / params.thrust_coeff[0] / gain[0]
    mv_d = (1 - share_u) * weight / 3 / params.thrust_coeff[1] / gain[1]
    assert mv_u == pytest.approx(upper, rel=0.01) and mv_d == pytest.approx(lower, rel=0.01)
    speeds = sim.speed_command_rps(np.array([mv_u, mv_d] * 3), voltage) * 60
    assert speeds[0] == pytest.approx(2218, rel=0.01) and speeds[1] == pytest.approx(2183, rel=0.01)


def test_full_thrust_climbs_at_the_papers_maximum(params):
    sim = SixtonSimulator(params)
    for _ in range(1500):
        sim.step(params.mv_limits()[1])
    assert sim.measurement().climb_rate == pytest.approx(10.0, rel=0.01)


def test_the_hover_trim_holds_the_nonlinear_vehicle_still(params):
    # the trim through the whole simulator (ESC map, motor lag, RK4 on the 6-DOF body): 2 s at
    # the 14 V trims from rest at 5 m move it by less than a millimetre and a milliradian; a
    # trim 0.5 % off would sink or climb it ~10 cm in that time
    sim = SixtonSimulator(params)
    sim.place_hovering(5.0)
    start = sim.measurement(noisy=False)
    for _ in range(200):
        sim.step(params.hover_mv(params.nominal_voltage_v))
    end = sim.measurement(noisy=False)
    assert abs(end.altitude - start.altitude) < 1e-3
    assert max(abs(end.roll), abs(end.pitch), abs(end.yaw)) < 1e-3


@pytest.mark.parametrize("voltage", [11.0, 11.9, 12.5, 14.0, 15.0])
def test_rotor_speed_range_is_what_the_simulator_makes_of_the_mv_limits(params, voltage):
    sim = SixtonSimulator(params)
    low, high = params.rotor_speed_range_rps(voltage)
    mv_low, mv_high = params.mv_limits()
    assert np.allclose(low, sim.speed_command_rps(mv_low, voltage), rtol=1e-12)
    assert np.allclose(high, sim.speed_command_rps(mv_high, voltage), rtol=1e-12)


@pytest.mark.parametrize("reserve", [0.0, None])
@pytest.mark.parametrize(("voltage", "climb"), [(11.9, 0.0), (12.5, 2.0), (13.2, 5.0)])
def test_the_simulator_at_full_thrust_climbs_inside_the_edge_and_sinks_outside(params, reserve, voltage, climb):
    # open loop: the rotors at the allocation of max_thrust_n, the attitude fixed at the
    # feasible tilt -+ 0.03 rad split over roll and pitch, climbing at `climb`
    edge = feasible_tilt_rad(params, voltage, climb, yaw_torque_reserve_nm=reserve)
    speeds = params.max_thrust_allocation(voltage, reserve)
    mv = speeds**2 / params.battery_gain(voltage)
    for offset, sign in ((-0.03, +1), (+0.03, -1)):
        sim = SixtonSimulator(params, Disturbances(battery_voltage_v=Profile.constant(voltage)))
        sim.place_hovering(20.0)
        axis = math.acos(math.sqrt(math.cos(edge + offset)))    # cos(roll) cos(pitch) = cos(tilt)
        sim.x[QUAT] = quat_from_euler(axis, -axis, 0.0)
        sim.x[5] = climb
        sim.x[ROTORS] = speeds
        for _ in range(5):
            sim.step(mv)
        m = sim.measurement(noisy=False)
        assert np.sign(m.climb_rate - climb) == sign
        assert combined(m.roll, m.pitch) == pytest.approx(edge + offset, abs=1e-6)   # the attitude held
        if reserve == 0.0:
            assert abs(m.yaw_rate) < 1e-9                                           # and the yaw
