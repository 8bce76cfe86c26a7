"""PID building blocks, the mixer, and the cascade on the nonlinear simulator."""
import math

import numpy as np
import pytest
from sixton_baseline.pid import CascadedPid, Mixer, Pid, PidConfigError, PidGains, pid_settings_of
from sixton_core.paper import EQ7_REFERENCE
from sixton_core.vehicle import VehicleParams, default_params_path
from sixton_sim.simulator import SixtonSimulator


@pytest.fixture(scope="module")
def vehicle():
    return VehicleParams.from_yaml(default_params_path())


def test_pid_controls_a_double_integrator_to_its_setpoint():
    # unit-mass double integrator with a constant disturbance: x'' = u - 0.5; only the integral
    # removes the offset
    pid = Pid(kp=9.0, ki=3.0, kd=6.0, derivative_filter_s=0.005)
    x, v, dt = 0.0, 0.0, 0.001
    trace = []
    for _ in range(30000):
        u = pid.step(1.0, x, dt)
        v += (u - 0.5) * dt
        x += v * dt
        trace.append(x)
    trace = np.array(trace)
    assert abs(trace[-1] - 1.0) < 1e-3
    assert trace.max() < 1.25  # well damped: derivative on measurement, no set-point kick
    assert np.argmax(trace > 0.9) * dt < 4.0


def test_derivative_on_measurement_does_not_kick_on_setpoint_steps():
    pid = Pid(kp=0.0, kd=10.0)
    pid.step(0.0, 0.0, 0.01)
    assert pid.step(100.0, 0.0, 0.01) == 0.0


def test_antiwindup_bounds_the_integral_under_saturation():
    wound = Pid(kp=0.05, ki=5.0, output_limit=1.0, antiwindup=False)
    guarded = Pid(kp=0.05, ki=5.0, output_limit=1.0)
    for _ in range(1000):  # a large error the output can never remove
        wound.step(10.0, 0.0, 0.01)
        guarded.step(10.0, 0.0, 0.01)
    assert wound.integral > 90
    assert guarded.integral <= 0.2 + 1e-9  # stopped when the output saturated (5 * I + 0.5 = 1)
    # and it recovers as soon as the error reverses; the wound one stays saturated
    assert guarded.step(-2.0, 0.0, 0.01) < 1.0
    assert wound.step(-2.0, 0.0, 0.01) == 1.0


def test_pid_rejects_bad_gains():
    with pytest.raises(PidConfigError, match="kp"):
        Pid(kp=-1.0)
    with pytest.raises(PidConfigError, match="output_limit"):
        Pid(kp=1.0, output_limit=0.0)
    with pytest.raises(PidConfigError, match="rate_kp"):
        CascadedPid(VehicleParams.from_yaml(default_params_path()), PidGains(rate_kp=(1.0, 2.0)))


def physical_accelerations(vehicle, mv) -> np.ndarray:
    """[phi_dd, theta_dd, psi_dd, h_dd] the simulator's physics gives an MV command at level
    hover, at rest, 14 V: the ESC map to rotor speeds, rotor_forces' geometry, J and m; an
    independent path from the mixer's allocation matrix (eq. 3's linear model)."""
    from sixton_core.vehicle import rotor_forces

    speeds = SixtonSimulator(vehicle).speed_command_rps(np.asarray(mv), vehicle.nominal_voltage_v)
    thrust, torque = rotor_forces(vehicle, speeds)
    return np.concatenate([torque / np.asarray(vehicle.inertia_kgm2),
                           [thrust / vehicle.mass_kg - vehicle.gravity_mps2]])


def test_the_mixer_commands_the_accelerations_the_physics_gives(vehicle):
    mixer = Mixer(vehicle)
    rng = np.random.default_rng(0)
    for _ in range(200):
        acc = rng.uniform([-8, -8, -0.5, -2], [8, 8, 0.5, 2])  # well inside what the rotors can do
        mv, saturated = mixer.mix(acc)
        assert not saturated
        assert np.allclose(mixer.allocate(mv), acc, rtol=1e-9, atol=1e-9)
        assert np.allclose(physical_accelerations(vehicle, mv), acc, rtol=1e-6, atol=1e-6)


def lift_share_acceleration(vehicle, margin: float = PidGains().thrust_margin) -> float:
    """The collective acceleration [m/s^2] of (1 - margin) x the full thrust at 14 V (the mixer's
    map), from the vehicle's own full-thrust figure."""
    return (1 - margin) * vehicle.full_thrust_n(14.0) / vehicle.mass_kg - vehicle.gravity_mps2


def within_limits(mixer, mv) -> bool:
    return bool(np.all(mv >= mixer.mv_min - 1e-9) and np.all(mv <= mixer.mv_max + 1e-9))


def test_saturation_keeps_the_lift_then_roll_and_pitch_then_yaw(vehicle):
    mixer = Mixer(vehicle, PidGains().thrust_margin)
    lift = lift_share_acceleration(vehicle)
    # a strong roll with a big climb, all of it lift the vehicle needs: the collective keeps the
    # lift share, roll gets what is left
    mv, saturated = mixer.mix(np.array([30.0, 0.0, 0.0, 8.0]))
    got = physical_accelerations(vehicle, mv)
    assert saturated and within_limits(mixer, mv)
    assert got[3] == pytest.approx(lift, abs=1e-6)
    assert 0 < got[0] < 30.0 and abs(got[1]) < 1e-6 and abs(got[2]) < 1e-6
    # the same where the vehicle needs only hover (hold 0): the climb beyond it is what gives way
    mv, _ = mixer.mix(np.array([30.0, 0.0, 0.0, 8.0]), hold=0.0)
    got = physical_accelerations(vehicle, mv)
    assert got[0] == pytest.approx(30.0, rel=1e-6) and 0 <= got[3] < 8.0
    # roll and pitch in full at the lift share, yaw given up only as far as they need (not reversed)
    mv, _ = mixer.mix(np.array([12.0, -12.0, 1.5, lift]))
    got = physical_accelerations(vehicle, mv)
    assert np.allclose(got[[0, 1, 3]], [12.0, -12.0, lift], atol=1e-6)
    assert 0 <= got[2] < 1.5
    # beyond what no yaw leaves: yaw none, roll and pitch scaled down together, the lift kept
    mv, _ = mixer.mix(np.array([500.0, 500.0, 100.0, lift]))
    got = physical_accelerations(vehicle, mv)
    assert abs(got[2]) < 1e-6 and got[3] == pytest.approx(lift, abs=1e-6)
    assert 0 < got[0] < 500 and got[1] == pytest.approx(got[0], rel=1e-6)


def test_the_collective_alone_out_of_range_is_clipped_and_the_mixer_stays_within_the_limits(vehicle):
    mixer = Mixer(vehicle, PidGains().thrust_margin)
    top = mixer.allocate(mixer.mv_max)[3]
    mv, saturated = mixer.mix(np.array([0.0, 0.0, 0.0, 3 * top]), hold=3 * top)
    assert saturated and within_limits(mixer, mv)
    assert physical_accelerations(vehicle, mv)[3] <= top + 1e-6
    rng = np.random.default_rng(1)
    for _ in range(300):
        acc = rng.uniform([-150, -150, -5, -15], [150, 150, 5, 15])
        mv, _ = mixer.mix(acc, hold=rng.uniform(-2, 6))
        assert within_limits(mixer, mv)


def test_the_lift_share_leaves_the_attitude_loops_room(vehicle):
    """thrust_margin's reason: at the top of the lift share the rotors still turn the vehicle
    both ways in roll and pitch, and the lift share stays below the collective alone's top."""
    mixer = Mixer(vehicle, PidGains().thrust_margin)
    lift = lift_share_acceleration(vehicle)
    assert mixer.lift_range[1] == pytest.approx(lift, abs=1e-9)
    assert mixer.lift_range[1] < mixer.collective_range[1]
    for axis in (0, 1):
        for sign in (1.0, -1.0):
            acc = np.array([0.0, 0.0, 0.0, lift])
            acc[axis] = sign * 15.0                   # rad/s^2, a quarter of the rate loop's limit
            mv, _ = mixer.mix(acc)
            assert np.allclose(physical_accelerations(vehicle, mv), acc, atol=1e-6), (axis, sign)


def test_the_tilt_cap_follows_the_battery_voltage(vehicle):
    from sixton_core.vehicle import rotor_forces

    ctl = CascadedPid(vehicle, PidGains())
    hover = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0])
    sim = SixtonSimulator(vehicle)
    for voltage in (14.0, 12.5, 11.9, 11.0):
        # the lift share, from the simulator's rotors at their upper MV limit at this voltage
        thrust, _ = rotor_forces(vehicle, sim.speed_command_rps(vehicle.mv_limits()[1], voltage))
        cos_min = vehicle.mass_kg * vehicle.gravity_mps2 / ((1 - PidGains().thrust_margin) * thrust)
        assert ctl.lift_cos_min(voltage) == pytest.approx(cos_min, rel=1e-9)
        r = ctl.lift_limited_reference(hover, [0.6, 0.3, -0.6, -0.3, 0.0, 0.0, 5.0, 0.0], voltage)
        if math.cos(0.6) ** 2 >= cos_min:
            assert r[0] == 0.6
        else:  # shrunk together to the cap, the direction kept; there the tilt holds still
            assert math.cos(r[0]) * math.cos(r[2]) == pytest.approx(cos_min, abs=1e-9)
            assert r[0] == pytest.approx(-r[2]) and r[1] == r[3] == 0.0
    assert ctl.lift_cos_min(11.9) > ctl.lift_cos_min(14.0)
    # 14 V and the paper's 0.26 rad: not binding, the reference as it is
    eq7 = np.array(EQ7_REFERENCE)
    assert ctl.lift_limited_reference(hover, eq7, 14.0) is not None
    assert np.array_equal(ctl.lift_limited_reference(hover, eq7, 14.0), eq7)
    # sinking towards the ground: more of the lift is needed, less tilt
    sinking = hover.copy()
    sinking[6], sinking[7] = 2.0, -2.0
    stop = ctl.braking_acceleration(2.0, -2.0)
    assert stop == pytest.approx(2.0**2 / (2 * (2.0 - vehicle.altitude_offset_m)))
    assert ctl.lift_cos_min(14.0, stop) > ctl.lift_cos_min(14.0)
    tilt = [0.55, 0.0, -0.55, 0.0, 0.0, 0.0, 5.0, 0.0]
    assert np.array_equal(ctl.lift_limited_reference(hover, tilt, 14.0), tilt)
    r = ctl.lift_limited_reference(sinking, tilt, 14.0)
    assert math.cos(r[0]) * math.cos(r[2]) == pytest.approx(ctl.lift_cos_min(14.0, stop), abs=1e-9)
    assert 0 < r[0] < 0.55


@pytest.mark.parametrize("unknown", [None, math.nan, 0.0, -3.0])
def test_an_unknown_voltage_is_the_design_voltage(vehicle, unknown):
    ctl = CascadedPid(vehicle, PidGains())
    assert ctl.voltage(unknown) == PidGains().design_voltage_v
    assert ctl.lift_cos_min(unknown) == ctl.lift_cos_min(PidGains().design_voltage_v)
    assert CascadedPid(vehicle, PidGains(design_voltage_v=14.0)).lift_cos_min(unknown) == ctl.lift_cos_min(14.0)


def test_the_integrators_stop_while_the_mixer_cuts_their_command(vehicle):
    """Hovering level at 11.9 V, asked 0.3 rad of roll and pitch and 0.3 m more altitude: the
    rate loops ask 45 rad/s^2 and the climb loop 1.8 m/s^2, within their own limits, and the
    mixer cuts both (the roll and pitch torques before the lift the vehicle needs, the climb
    beyond it after them): their integrators must not wind."""
    ctl = CascadedPid(vehicle, PidGains())
    x = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0])
    r = np.array([0.3, 0.0, -0.3, 0.0, 0.0, 0.0, 5.3, 0.0])
    for _ in range(50):
        result = ctl.step(x, r, battery_voltage_v=11.9)
        got = ctl.mixer.allocate(result.mv)
        assert result.saturated and got[0] < 44.0 and got[3] < 1.7   # both cut
    for pid in (ctl.rate[0], ctl.rate[1], ctl.climb):
        assert abs(pid.integral) < 1e-12


def test_hold_takes_back_only_an_integration_in_the_cut_direction():
    pid = Pid(kp=1.0, ki=1.0)
    pid.step(1.0, 0.0, 0.1)
    pid.hold(-1.0)                  # cut the other way: the integration stays
    assert pid.integral == pytest.approx(0.1)
    pid.step(1.0, 0.0, 0.1)
    pid.hold(+1.0)
    assert pid.integral == pytest.approx(0.1)


@pytest.mark.parametrize(("field", "value"), [("thrust_margin", 0.5), ("thrust_margin", -0.1),
                                              ("design_voltage_v", 0.0), ("design_voltage_v", math.nan)])
def test_bad_priority_settings_are_named(field, value):
    with pytest.raises(PidConfigError, match=field):
        pid_settings_of({field: value})


def test_cascade_tracks_eq_7_on_the_nonlinear_simulator(vehicle):
    ctl = CascadedPid(vehicle, PidGains())
    sim = SixtonSimulator(vehicle)
    r = np.array(EQ7_REFERENCE)
    for _ in range(2500):
        result = ctl.step(sim.measurement().mpc_state(), r)
        assert np.all(result.mv >= ctl.mixer.mv_min - 1e-9) and np.all(result.mv <= ctl.mixer.mv_max + 1e-9)
        sim.step(result.mv)
    x = sim.measurement().mpc_state()
    assert np.allclose(x[[0, 2, 4, 6]], r[[0, 2, 4, 6]], atol=0.01)


def test_nan_gives_the_failsafe(vehicle):
    ctl = CascadedPid(vehicle, PidGains())
    result = ctl.step([math.nan] * 8, np.zeros(8))
    assert result.failsafe_reason == "state has NaN/inf"
    assert np.allclose(result.mv, 0.97 * vehicle.hover_mv(14.0))


def test_every_range_the_schema_advertises_the_gains_accept():
    """The node's parameter descriptors (PID_PARAMETERS' ranges) and PidGains.validate agree: both
    ends of each range build (a range wider than validate's advertised values the node refused)."""
    from sixton_baseline.pid import PID_PARAMETERS

    for p in PID_PARAMETERS:
        if p.span is None:
            continue
        for end in p.span:
            value = [end] * p.length if p.length else (int(end) if type(p.default) is int else end)
            pid_settings_of({p.name: value})
