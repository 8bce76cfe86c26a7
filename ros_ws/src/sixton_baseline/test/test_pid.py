"""PID building blocks, the mixer, and the cascade on the nonlinear simulator."""
import math

import numpy as np
import pytest
from sixton_baseline.pid import CascadedPid, Mixer, Pid, PidConfigError, PidGains
from sixton_core.paper import EQ7_REFERENCE
from sixton_sim.simulator import SixtonSimulator
from sixton_sim.vehicle import VehicleParams, default_params_path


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
    from sixton_sim.vehicle import rotor_forces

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


def test_saturation_keeps_attitude_and_gives_up_collective_first(vehicle):
    mixer = Mixer(vehicle)
    acc = np.array([30.0, 0.0, 0.0, 8.0])  # strong roll with a big climb: cannot have both
    mv, saturated = mixer.mix(acc)
    assert saturated
    assert np.all(mv >= mixer.mv_min - 1e-9) and np.all(mv <= mixer.mv_max + 1e-9)
    got = physical_accelerations(vehicle, mv)
    assert got[0] == pytest.approx(30.0, rel=1e-6)   # roll kept
    assert 0 < got[3] < 8.0                           # collective reduced
    huge = np.array([500.0, 500.0, 100.0, 0.0])
    mv, saturated = mixer.mix(huge)
    assert saturated and np.all(mv >= mixer.mv_min - 1e-9) and np.all(mv <= mixer.mv_max + 1e-9)
    got = physical_accelerations(vehicle, mv)
    assert abs(got[2]) < 1e-6                        # yaw given up before roll/pitch
    assert got[0] > 0 and got[1] > 0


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
