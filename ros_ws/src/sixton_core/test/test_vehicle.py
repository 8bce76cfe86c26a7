"""Vehicle constants and their checks, eq. 3 signs and linearisation, the thrust envelope (the
calibration to the paper's figures, through the simulator: sixton_sim/test/test_calibration.py)."""
import copy
import math

import numpy as np
import pytest
import yaml
from sixton_core.vehicle import (
    QUAT,
    RATES,
    ROTORS,
    VehicleConfigError,
    VehicleParams,
    default_params_path,
    derivative,
    euler_rates,
    euler_zyx,
    feasible_tilt_rad,
    linear_model,
    quat_from_euler,
    rotor_forces,
)


@pytest.fixture(scope="module")
def params():
    return VehicleParams.from_yaml(default_params_path())


@pytest.fixture
def raw():
    return yaml.safe_load(default_params_path().read_text())


def test_alpha_balances_pitch_at_equal_trims(params):
    _, torque = rotor_forces(params, params.hover_speed_rps)
    assert params.alpha == 2.0
    assert np.allclose(torque, 0, atol=1e-12)


def hover_state(params):
    x = np.zeros(19)
    x[2] = 5.0
    x[QUAT] = [1, 0, 0, 0]
    x[ROTORS] = params.hover_speed_rps
    return x


@pytest.mark.parametrize("rotor", range(6))
def test_each_rotor_alone_gives_the_signs_of_eq_3(params, rotor):
    _A, B = linear_model(params)
    x = hover_state(params)
    x[ROTORS][rotor] *= 1.05
    dx = derivative(params, x, x[ROTORS], np.zeros(3))
    roll_acc, pitch_acc, yaw_acc = dx[RATES]
    sign = {  # eq. 3a-3d for +u_i
        0: (-1, +1, +1), 1: (-1, +1, -1), 2: (0, -1, +1), 3: (0, -1, -1), 4: (+1, +1, +1), 5: (+1, +1, -1)}[rotor]
    for got, want in zip((roll_acc, pitch_acc, yaw_acc), sign, strict=True):
        assert np.sign(round(got, 9)) == want
    assert dx[5] > 0  # every rotor lifts
    assert np.all(np.sign(np.round(B[[1, 3, 5], rotor], 12)) == sign)


def test_jacobian_at_hover_equals_eq_3(params):
    A, B = linear_model(params)

    def paper_accelerations(x8, u_tilde):
        # nonlinear model at the paper's state x8 with rotor (RPS)^2 = hover^2 + u_tilde
        x = np.zeros(19)
        x[2] = 5.0 + x8[6]
        x[5] = x8[7]
        x[QUAT] = quat_from_euler(x8[0], x8[2], x8[4])
        # body rates from Euler rates (inverse of euler_rates, exact to first order here)
        w = np.linalg.solve(np.column_stack([euler_rates(x8[0], x8[2], e) for e in np.eye(3)]),
                            x8[[1, 3, 5]])
        x[RATES] = w
        x[ROTORS] = np.sqrt(params.hover_speed_rps**2 + u_tilde)
        dx = derivative(params, x, x[ROTORS], np.zeros(3))
        return np.array([dx[10], dx[11], dx[12], dx[5]])  # p_dot, q_dot, r_dot = Euler accels at hover

    base = paper_accelerations(np.zeros(8), np.zeros(6))
    assert np.allclose(base, 0, atol=1e-12)
    eps_x, eps_u = 1e-6, 1e-3
    Jx = np.column_stack([(paper_accelerations(eps_x * e, np.zeros(6)) -
                           paper_accelerations(-eps_x * e, np.zeros(6))) / (2 * eps_x) for e in np.eye(8)])
    Ju = np.column_stack([(paper_accelerations(np.zeros(8), eps_u * e) -
                           paper_accelerations(np.zeros(8), -eps_u * e)) / (2 * eps_u) for e in np.eye(6)])
    rows = [1, 3, 5, 7]
    assert np.allclose(Jx, A[rows], atol=1e-6)
    assert np.allclose(Ju, B[rows], rtol=1e-7, atol=1e-12)


def test_euler_round_trip():
    for angles in [(0.3, -0.2, 2.5), (-1.0, 0.7, -3.0), (0.0, 0.0, np.pi / 4)]:
        assert np.allclose(euler_zyx(quat_from_euler(*angles)), angles)


@pytest.mark.parametrize(("path", "value", "message"), [
    ("mass_kg", -2.5, "'mass_kg' must be > 0"),
    ("mass_kg", "heavy", "finite number"),
    ("rotors.speed_limits_upper_rpm", [2700.0, 1400.0], "min < max"),
    ("rotors.hover_speed_upper_rpm", 3000.0, "inside the rotor speed limits"),
    ("battery.low_voltage_v", 15.0, "below nominal"),
    ("rotors.hover_thrust_share_upper", 1.5, r"in \(0, 1\)"),
    ("inertia_kgm2.zz", float("nan"), "finite number"),
])
def test_bad_constants_are_rejected_by_name(raw, path, value, message):
    data = copy.deepcopy(raw)
    node = data
    *parents, leaf = path.split(".")
    for key in parents:
        node = node[key]
    node[leaf] = value
    with pytest.raises(VehicleConfigError, match=message):
        VehicleParams.from_dict(data)


def test_missing_constant_is_named(raw):
    del raw["air"]["max_climb_speed_mps"]
    with pytest.raises(VehicleConfigError, match=r"air\.max_climb_speed_mps' is missing"):
        VehicleParams.from_dict(raw)


def test_unreadable_file_is_a_clear_error(tmp_path):
    with pytest.raises(VehicleConfigError, match="cannot read"):
        VehicleParams.from_yaml(tmp_path / "nope.yaml")
    (tmp_path / "bad.yaml").write_text("mass_kg: [unclosed\n")
    with pytest.raises(VehicleConfigError, match="not valid YAML"):
        VehicleParams.from_yaml(tmp_path / "bad.yaml")


# --- thrust available and the feasible tilt ---------------------------------------------------
@pytest.mark.parametrize("voltage", [11.9, 12.5, 14.0])
def test_max_thrust_at_zero_yaw_torque_is_below_every_rotor_at_its_limit(params, voltage):
    high = params.rotor_speed_range_rps(voltage)[1]
    weight = params.mass_kg * params.gravity_mps2
    every_rotor_at_limit = float(params.thrust_coeff @ high**2)
    assert params.max_thrust_n(voltage, None) == pytest.approx(every_rotor_at_limit, rel=1e-9)
    # zero yaw torque: the drag torques balance at hover, so upper and lower rotors can only be
    # scaled up from hover alike, until the first reaches its limit
    scale = (high / params.hover_speed_rps) ** 2
    zero_yaw = params.max_thrust_n(voltage, 0.0)
    assert zero_yaw == pytest.approx(weight * scale.min(), rel=1e-9)
    assert zero_yaw < every_rotor_at_limit - 0.05 * weight
    thrust, torque = rotor_forces(params, params.max_thrust_allocation(voltage, 0.0))
    assert thrust == pytest.approx(zero_yaw, rel=1e-12)
    assert np.allclose(torque, 0.0, atol=1e-9)
    # a yaw reserve costs more thrust, and the allocation of the worse sign does give it
    reserve = 0.05
    speeds = params.max_thrust_allocation(voltage, reserve)
    thrust, torque = rotor_forces(params, speeds)
    assert thrust < zero_yaw
    assert abs(torque[2]) == pytest.approx(reserve, rel=1e-9) and np.allclose(torque[:2], 0.0, atol=1e-9)


def combined(roll, pitch):
    return math.acos(math.cos(roll) * math.cos(pitch))


def test_a_full_battery_at_hover_allows_a_large_tilt(params):
    for reserve in (0.0, None):
        assert feasible_tilt_rad(params, 14.0, yaw_torque_reserve_nm=reserve) > combined(math.pi / 4, 0.0)


def test_roll_and_pitch_0_6_at_11_9_v_need_more_than_the_rotors_give_with_the_yaw_held(params):
    need = 1.0 / (math.cos(0.6) * math.cos(0.6))            # x the weight: 1.47
    weight = params.mass_kg * params.gravity_mps2
    assert params.max_thrust_n(11.9, 0.0) / weight < need < params.max_thrust_n(11.9, None) / weight
    held = feasible_tilt_rad(params, 11.9, yaw_torque_reserve_nm=0.0)
    given_up = feasible_tilt_rad(params, 11.9, yaw_torque_reserve_nm=None)
    assert held < combined(0.6, 0.6) < given_up             # possible only by giving up the yaw torque


def test_feasible_tilt_is_monotone_in_voltage_climb_rate_acceleration_and_reserve(params):
    def tilt(*args, **kw):
        t = feasible_tilt_rad(params, *args, **kw)
        return -1.0 if t is None else t                      # None: not even level flight lifts

    for reserve in (0.0, 0.05, None):
        by_voltage = [tilt(v, 2.0, yaw_torque_reserve_nm=reserve) for v in np.linspace(11.0, 15.0, 17)]
        assert np.all(np.diff(by_voltage) >= -1e-12) and by_voltage[-1] > by_voltage[0]
        by_climb = [tilt(12.5, c, yaw_torque_reserve_nm=reserve) for c in np.linspace(-3.0, 10.0, 14)]
        assert np.all(np.diff(by_climb) <= 1e-12) and by_climb[-1] < by_climb[0]
        by_accel = [tilt(12.5, 0.0, a, yaw_torque_reserve_nm=reserve) for a in np.linspace(-2.0, 6.0, 9)]
        assert np.all(np.diff(by_accel) <= 1e-12) and by_accel[-1] < by_accel[0]
    by_reserve = [tilt(12.5, yaw_torque_reserve_nm=r) for r in (None, 0.0, 0.02, 0.05, 0.1)]
    assert np.all(np.diff(by_reserve) < 0)
    assert feasible_tilt_rad(params, 11.9, 10.0, yaw_torque_reserve_nm=None) is None   # the climb needs 14 V
    assert feasible_tilt_rad(params, 14.0, 0.0, -params.gravity_mps2) == pytest.approx(math.pi / 2)


@pytest.mark.parametrize(("call", "message"), [
    (lambda p: p.max_thrust_n(float("nan")), "'voltage_v' must be a finite number > 0"),
    (lambda p: p.max_thrust_n(-1.0), "'voltage_v'"),
    (lambda p: p.max_thrust_n(12.0, -0.1), "'yaw_torque_reserve_nm' must be None or a finite number >= 0"),
    (lambda p: p.max_thrust_n(12.0, 1.0), "more yaw torque than the rotors can give"),
    (lambda p: feasible_tilt_rad(p, 12.0, climb_rate_mps=float("inf")), "'climb_rate_mps'"),
    (lambda p: feasible_tilt_rad(p, 12.0, vertical_accel_mps2="1"), "'vertical_accel_mps2'"),
])
def test_bad_arguments_of_the_thrust_helpers_are_named(params, call, message):
    with pytest.raises(ValueError, match=message):
        call(params)
