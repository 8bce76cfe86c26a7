"""What the flight profile adds to the condensed QP, each against an independent computation."""
import math

import numpy as np
import pytest
from python_law import PythonMpcLaw as MpcController
from scipy.linalg import solve_discrete_are
from sixton_core.vehicle import quat_from_euler, quat_to_rotation
from sixton_mpc.design import PROFILES, SolverSettings, lift_cos_min
from sixton_mpc.formulation import (
    MpcSettings,
    body_rates,
    condense,
    euler_rate_matrix,
    input_weight_matrix,
    lift_limited_tilt,
    rigid_body_terms,
    terminal_weight,
)
from sixton_mpc.linear_law import mpc_linear_law

FLIGHT = PROFILES["flight"][0]


def test_terminal_weight_is_the_lqr_cost_to_go(model):
    """P of the DARE: the cost of the LQR from x equals x'Px, summed step by step."""
    P = terminal_weight(model, FLIGHT)
    Q = np.diag(np.square(FLIGHT.state_weights))
    R = input_weight_matrix(model, FLIGHT)
    assert np.allclose(P, solve_discrete_are(model.A, model.B, Q, R))
    K = np.linalg.solve(R + model.B.T @ P @ model.B, model.B.T @ P @ model.A)
    x = np.array([0.1, 0.0, -0.05, 0.2, 0.3, 0.0, -1.0, 0.5])
    cost, xk = 0.0, x.copy()
    for _ in range(5000):
        u = -K @ xk
        cost += xk @ Q @ xk + u @ R @ u
        xk = model.A @ xk + model.B @ u
    assert cost == pytest.approx(x @ P @ x, rel=1e-6)


def test_condensed_cost_with_terminal_weight_equals_the_stage_sum(model):
    """1/2 w'Hw + c'w differs from the stage-by-stage cost (stages, x(N)'s terminal weight, the
    input weight) only by terms that do not depend on w: compared as differences of two inputs."""
    s = MpcSettings(terminal_cost="lqr", input_rate_weight=0.0, null_space_weight=0.0, input_weight=1e-3,
                    reference_extrapolation=False)
    qp = condense(model, s)
    P = terminal_weight(model, s)
    W2 = np.diag(np.square(s.state_weights))
    rng = np.random.default_rng(3)
    x0, r = rng.normal(size=8) * 0.1, rng.normal(size=8) * 0.1
    c = qp.linear_term(x0, r, np.zeros(4), np.zeros(6))

    def condensed(u):
        w = np.concatenate([u, [0.0, 0.0]])
        return 0.5 * w @ qp.H @ w + c @ w

    def direct(u):
        x, total = x0, 0.0
        for _ in range(s.horizon):
            x = model.A @ x + model.B @ u
            total += (x - r) @ W2 @ (x - r)
        return total + (x - r) @ P @ (x - r) + s.input_weight**2 * (u @ u)

    u1, u2 = rng.normal(size=6) * 0.1, rng.normal(size=6) * 0.1
    assert condensed(u1) - condensed(u2) == pytest.approx(direct(u1) - direct(u2), rel=1e-8)


def test_rigid_body_terms_against_the_rotation_kinematics():
    """v = eta_dot - w with w the body rates of the ZYX angles, checked by differentiating the
    rotation matrix numerically: R_dot = R [w]x."""
    rng = np.random.default_rng(5)
    for _ in range(20):
        eta = rng.uniform(-0.7, 0.7, 3)
        eta_dot = rng.uniform(-1.0, 1.0, 3)
        h = 1e-6
        R0 = quat_to_rotation(quat_from_euler(*eta))
        R1 = quat_to_rotation(quat_from_euler(*(eta + h * eta_dot)))
        skew = R0.T @ (R1 - R0) / h
        w = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
        assert np.allclose(body_rates(eta[0], eta[1], eta_dot), w, atol=1e-5)
        assert np.allclose(euler_rate_matrix(eta[0], eta[1]) @ w, eta_dot, atol=1e-5)
        x = np.array([eta[0], eta_dot[0], eta[1], eta_dot[1], eta[2], eta_dot[2], 5.0, 0.0])
        terms = rigid_body_terms(x, np.array([0.07, 0.07, 0.12]), 9.80665)
        assert np.allclose(terms.state[[1, 3, 5]], w, atol=1e-5)
        assert np.allclose(terms.angle_drift, eta_dot - w, atol=1e-5)
        assert terms.accel_drift[3] == pytest.approx(9.80665 * (math.cos(eta[0]) * math.cos(eta[1]) - 1))
    hover = rigid_body_terms(np.zeros(8), np.array([0.07, 0.07, 0.12]), 9.80665)
    assert np.all(hover.angle_drift == 0) and np.all(hover.accel_drift == 0)


def test_angle_drift_enters_the_prediction_as_a_constant_angle_rate(model):
    s = MpcSettings(kinematics="body", soft_stages="spread")
    qp = condense(model, s)
    rng = np.random.default_rng(1)
    x0, r, v = rng.normal(size=8) * 0.1, np.zeros(8), rng.normal(size=3) * 0.2
    u = rng.normal(size=6) * 0.1
    # the soft rows' bounds move as the drifted prediction does: b(v) - b(0) = -sel x_v(k)
    b_v = qp.bounds(x0, np.zeros(4), 0.0, v) - qp.bounds(x0, np.zeros(4), 0.0, None)
    stages = s.soft_row_stages()
    shift = [k * s.sample_time_s * v for k in stages]
    expected = np.concatenate([[-a[0], a[0], -a[1], a[1], 0.0] for a in shift])
    assert np.allclose(b_v[np.array(qp.row_kinds) == "soft"], expected)
    c_v = qp.linear_term(x0, r, np.zeros(4), u, v) - qp.linear_term(x0, r, np.zeros(4), u, None)
    assert np.allclose(c_v, qp.c_v @ v) and np.any(np.abs(c_v) > 0)


def test_acceleration_rows_bound_the_channels_acceleration(model):
    s = MpcSettings(acceleration_limits=(0.0, 0.0, 1.5, 3.0), kinematics="body")
    qp = condense(model, s)
    hard = np.array(qp.row_kinds) == "hard"
    assert hard.sum() == 5 * (12 + 4)   # Ncy = 5 blocks of 12 rotor rows and +-yaw, +-vertical
    u = np.linalg.pinv(model.B_accel) @ np.array([0.0, 0.0, 1.6, 0.0])   # yaw 1.6 > 1.5
    w = np.concatenate([u, [0.0, 0.0]])
    b = qp.bounds(np.zeros(8), np.zeros(4), 0.0)
    assert np.max(qp.G[hard] @ w - b[hard]) == pytest.approx(0.1, abs=1e-9)
    # climbing: a tilt's lift loss (drift -2 m/s^2) is added to what the rotors may give
    up = np.linalg.pinv(model.B_accel) @ np.array([0.0, 0.0, 0.0, 4.0])
    w = np.concatenate([up, [0.0, 0.0]])
    assert np.max(qp.G[hard] @ w - qp.bounds(np.zeros(8), np.zeros(4), 0.0)[hard]) > 0.99
    assert np.max(qp.G[hard] @ w - qp.bounds(np.zeros(8), np.zeros(4), -2.0)[hard]) < 1e-9


def test_the_sink_limit_moves_the_downward_row_alone(model):
    symmetric = condense(model, MpcSettings(acceleration_limits=(0.0, 0.0, 0.0, 3.0)))
    sink = condense(model, MpcSettings(acceleration_limits=(0.0, 0.0, 0.0, 3.0), sink_acceleration_limit_mps2=5.0))
    hard = np.array(symmetric.row_kinds) == "hard"
    down = np.linalg.pinv(model.B_accel) @ np.array([0.0, 0.0, 0.0, -4.0])   # 4 m/s^2 down
    w = np.concatenate([down, [0.0, 0.0]])
    zero = (np.zeros(8), np.zeros(4), 0.0)
    assert np.max(symmetric.G[hard] @ w - symmetric.bounds(*zero)[hard]) == pytest.approx(1.0, abs=1e-9)
    assert np.max(sink.G[hard] @ w - sink.bounds(*zero)[hard]) < 0
    up = np.concatenate([-down, [0.0, 0.0]])   # the climb row stays at 3
    assert np.max(sink.G[hard] @ up - sink.bounds(*zero)[hard]) == pytest.approx(1.0, abs=1e-9)


def test_lift_limited_tilt_keeps_the_lift_and_the_limit(vehicle):
    cos_min = lift_cos_min(vehicle, FLIGHT, 14.0)
    assert cos_min < lift_cos_min(vehicle, FLIGHT, 11.0) < 1   # a lower battery lifts less
    single_axis = min(math.pi / 4, math.acos(cos_min))
    # a set-point beyond what lifts: the limits are a liftable pair in the set-point's proportion
    for ref in ([1.2, -1.2], [1.2, 0.0], [0.785, 0.785], [0.7, -0.5]):
        lim = lift_limited_tilt(np.array(ref), math.pi / 4, cos_min, 0.1)
        assert np.all(lim <= single_axis + 1e-12)
        assert math.cos(lim[0]) * math.cos(lim[1]) == pytest.approx(cos_min, abs=1e-9)
        want = np.maximum(np.minimum(np.abs(ref), math.pi / 4), 0.1)
        assert lim[0] / lim[1] == pytest.approx(want[0] / want[1], rel=1e-6)
    # a set-point the lift allows keeps each axis's full range
    for ref in ([0.2, -0.2], [0.0, 0.0], [0.5, 0.0]):
        assert np.allclose(lift_limited_tilt(np.array(ref), math.pi / 4, cos_min, 0.1), single_axis)


def _first_step_c(vehicle, settings, x, r):
    ctl = MpcController(vehicle, settings, SolverSettings(), PROFILES["flight"][2])
    seen = {}
    ctl.on_solve = lambda c, b, w, info: seen.setdefault("c", np.array(c, dtype=float))
    ctl.step(x, r)
    return ctl, seen["c"]


YAW_TURN_LIMITS = (0.8, 1.2)      # the limiter of the yaw-turn tests [rad/s, rad/s^2]


def _yaw_turn(vehicle, x, drift: bool, change: dict):
    """The first step's c of a yaw turn from 0.1 to 0.9 rad at 0.2 / -0.1 rad of roll / pitch,
    with yaw_preview (and yaw_preview_drift as given), and with ``change`` applied; the
    limiter's plan over the horizon (state after this step, headings, rates); and the cost's
    gradient w.r.t. the stacked predicted states, for a shift of them."""
    import dataclasses

    from sixton_core.reference_shaper import second_order_plan

    settings = dataclasses.replace(FLIGHT, yaw_preview=True, yaw_preview_drift=drift, yaw_reference_lead_rad=0.0,
                                   yaw_reference_limits=YAW_TURN_LIMITS, kinematics="body")
    r = np.array([0.2, 0.0, -0.1, 0.0, 0.9, 0.0, 5.0, 0.0])
    ctl, c = _first_step_c(vehicle, settings, x, r)
    _, c_changed = _first_step_c(vehicle, dataclasses.replace(settings, **change), x, r)
    N, Ts = settings.horizon, settings.sample_time_s
    value, rate = second_order_plan(0.1, 0.0, 0.9, *YAW_TURN_LIMITS, Ts, 1)   # the limiter after this step
    headings, rates = second_order_plan(value[0], rate[0], 0.9, *YAW_TURN_LIMITS, Ts, N)
    Wx = np.diag(np.tile(np.square(settings.state_weights), N))
    Wx[-8:, -8:] += terminal_weight(ctl.model, settings)
    per_state = 2 * np.hstack([ctl.qp.Gam, np.zeros((8 * N, 2))]).T @ Wx
    axis = body_rates(0.2, -0.1, np.array([0.0, 0.0, 1.0]))
    return c, c_changed, (value[0], rate[0], np.array(headings), np.array(rates)), axis, per_state


def test_yaw_preview_is_the_stage_cost_of_the_limiter_plan(vehicle):
    """With yaw_preview the stage references of c are the yaw limiter's plan: the heading of
    stage k and its rate as body rates at the reference attitude. Against an independent
    computation: the gradient of the stage and terminal cost from the prediction matrices,
    applied to the plan's stage references minus the held ones."""
    x = np.array([0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 5.0, 0.0])
    c_preview, c_held, (value, rate, headings, rates), axis, per_state = _yaw_turn(
        vehicle, x, drift=False, change={"yaw_preview": False})
    deviation = np.zeros((len(rates), 8))
    deviation[:, 4] = headings - value
    deviation[:, [1, 3, 5]] = np.outer(rates - rate, axis)
    gradient = -per_state @ deviation.ravel()
    assert np.abs(gradient).max() > 1e-3   # the plan moves: the test sees the preview
    assert np.allclose(c_preview - c_held, gradient, rtol=1e-9, atol=1e-9 * np.abs(gradient).max())


def test_yaw_preview_drift_moves_the_predicted_angles_as_the_planned_yaw_rate_grows(vehicle):
    """yaw_preview_drift: the QP holds the present angle drift over the horizon; with it, the
    predicted angles of stage k move by Ts sum_{j<k} (psi_dot_j - psi_dot_0) (e_psi - axis), the
    drift the limiter's yaw rate brings at the reference attitude (axis = W^-1 e_psi). Against
    the cost's gradient for that shift of the predicted states, computed here from the
    prediction matrices."""
    x = np.array([0.2, 0.0, -0.1, 0.0, 0.1, 0.0, 5.0, 0.0])
    c_drift, c_plain, (_, rate, _, rates), axis, per_state = _yaw_turn(
        vehicle, x, drift=True, change={"yaw_preview_drift": False})
    N, Ts = len(rates), FLIGHT.sample_time_s
    psi_dot = np.concatenate([[rate], rates[:-1]])          # stages 0 .. N-1
    per_rate = np.array([0.0, 0.0, 1.0]) - axis
    shift = np.zeros((N, 8))
    for k in range(1, N + 1):
        shift[k - 1, [0, 2, 4]] = Ts * np.sum(psi_dot[:k] - psi_dot[0]) * per_rate
    gradient = per_state @ shift.ravel()
    assert np.abs(shift[:, 0]).max() > 1e-4 and np.abs(gradient).max() > 1e-4   # the turn speeds up
    assert np.allclose(c_drift - c_plain, gradient, rtol=1e-9, atol=1e-9 * np.abs(gradient).max())


def test_yaw_reference_waits_for_a_vehicle_that_lags(vehicle):
    """yaw_reference_lead_rad: with the vehicle held at its heading the limiter's heading stays
    within the lead of it instead of running to the set-point."""
    import dataclasses

    settings = dataclasses.replace(FLIGHT, yaw_reference_lead_rad=0.1, yaw_reference_limits=(0.8, 1.2))
    ctl = MpcController(vehicle, settings, SolverSettings(), PROFILES["flight"][2])
    seen = []
    ctl.on_solve = lambda c, b, w, info: seen.append(np.array(c, dtype=float))
    x = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0])
    r = np.array([0.0, 0.0, 0.0, 0.0, 1.5, 0.0, 5.0, 0.0])
    free = MpcController(vehicle, dataclasses.replace(settings, yaw_reference_lead_rad=0.0), SolverSettings(),
                         PROFILES["flight"][2])
    for _ in range(400):
        ctl.step(x, r)
        free.step(x, r)
    assert ctl._yaw_state[0] == pytest.approx(0.1, abs=1e-12)
    assert free._yaw_state[0] == pytest.approx(1.5, abs=1e-9)   # 4 s: at up to 0.8 rad/s it arrives


def test_tilt_reference_lead_flies_the_reference_ahead_along_its_rates(vehicle):
    """tilt_reference_lead_s: a roll and pitch reference with rates is flown as the reference
    lead * rate ahead (the yaw and altitude as given), and a reference at rest as given."""
    import dataclasses

    led_settings = dataclasses.replace(FLIGHT, tilt_reference_lead_s=0.07)
    plain_settings = dataclasses.replace(FLIGHT, tilt_reference_lead_s=0.0)

    def first_command(settings, r):
        ctl = MpcController(vehicle, settings, SolverSettings(), PROFILES["flight"][2])
        return ctl.step(np.array([0.1, 0.2, -0.05, 0.0, 0.3, 0.1, 5.0, 0.2]), r).mv

    r = np.array([0.3, 1.0, -0.2, -0.5, 0.4, 0.2, 5.5, 0.3])
    ahead = r.copy()
    ahead[0] += 0.07 * 1.0
    ahead[2] += 0.07 * -0.5
    led = first_command(led_settings, r)
    assert np.allclose(led, first_command(plain_settings, ahead), rtol=1e-12, atol=1e-9)
    assert np.abs(led - first_command(plain_settings, r)).max() > 1.0       # [(RPS)^2]: it moved the command
    at_rest = r.copy()
    at_rest[[1, 3]] = 0.0
    assert np.allclose(first_command(led_settings, at_rest), first_command(plain_settings, at_rest),
                       rtol=1e-12, atol=1e-9)
    with pytest.raises(ValueError, match="tilt_reference_lead_s"):
        dataclasses.replace(FLIGHT, tilt_reference_lead_s=-0.01).validate()


def test_linear_law_equals_the_controller_near_hover(vehicle):
    """The unconstrained first move closed through the observer (linear_law.py) against the
    controller itself on a small excursion where no row is active. The yaw reference limiter
    shapes the reference, outside the loop from the state to the command: off here."""
    import dataclasses

    settings, _, observer = PROFILES["flight"]
    settings = dataclasses.replace(settings, yaw_reference_limits=(0.0, 0.0), yaw_preview=False,
                                   yaw_preview_drift=False)
    ctl = MpcController(vehicle, settings, SolverSettings(eps=1e-9, max_iter=100000), observer)
    law = mpc_linear_law(ctl)
    rng = np.random.default_rng(7)
    r = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0])
    q = None
    for _ in range(40):
        y = r + rng.normal(size=8) * 1e-6   # small: the kinematics' and the rotor model's terms are of second order
        u_ctl = ctl.model.normalised_from_mv(ctl.step(y, r).mv)
        if q is None:  # the observer starts at the first state with d = 0, u_prev = 0
            q = np.concatenate([y, np.zeros(4), np.zeros(6)])
            xa = q[:12]
            # first step: the observer is initialised, not updated; u = K_x y + K_d 0 + K_u 0
            from sixton_mpc.linear_law import first_move_gains

            K_x, _, _ = first_move_gains(ctl)
            u_lin = K_x @ (y - r)
            # and the observer's rotor model (the flight profile's motor_lag) where u_prev was: 0
            assert ctl.motor_lag is not None
            q = np.concatenate([xa, u_lin, np.zeros(6)])
        else:
            dev = y - r
            q_dev = q.copy()
            q_dev[:8] -= r
            u_lin = law.C @ q_dev + law.D @ dev
            q_new = law.A @ q_dev + law.B @ dev
            q_new[:8] += r
            q = q_new
        assert np.allclose(u_ctl, u_lin, rtol=1e-4, atol=1e-9), (u_ctl, u_lin)


def test_descent_bound_shift_asks_the_braking_curve_where_it_is_below_the_linear_rows():
    from sixton_mpc.formulation import descent_bound_shift

    gain, accel = 0.7, 0.74
    for height in (0.5, 2.0, 5.0, 9.9, 50.0):
        shift = descent_bound_shift(height, gain, accel)
        # the rows then ask h_dot >= -(gain h + shift) at the present height
        assert math.isclose(gain * height + shift, min(gain * height, math.sqrt(2 * accel * height)), abs_tol=1e-12)
    assert descent_bound_shift(-1.0, gain, accel) == 0.0 and descent_bound_shift(5.0, gain, 0.0) == 0.0


def test_own_descent_slack_takes_the_second_slack_column(model):
    import dataclasses

    from sixton_mpc.formulation import MpcConfigError

    qp = condense(model, FLIGHT)
    nu = qp.n_inputs
    assert FLIGHT.descent_slack == "own" and len(qp.descent_rows) == FLIGHT.constraint_horizon
    assert np.all(qp.G[qp.descent_rows, nu + 1] == -1.0) and np.all(qp.G[qp.descent_rows, nu] == 0.0)
    with pytest.raises(MpcConfigError, match="descent_slack"):
        dataclasses.replace(FLIGHT, constraint_horizon=FLIGHT.horizon).validate()


def test_braking_cos_min_leaves_the_deceleration_that_stops_the_sink():
    from sixton_mpc.formulation import BRAKING_HEIGHT_FLOOR_M, braking_cos_min

    g, cos_min = 9.81, 0.7
    assert braking_cos_min(cos_min, 0.5, 3.0, g) == cos_min          # climbing: the voltage's limit
    # a sink of 2 m/s at 2 m needs 1 m/s^2 more: full thrust times the cosine lifts (g + 1) / g more
    assert math.isclose(braking_cos_min(cos_min, -2.0, 2.0, g), cos_min * (1 + 1.0 / g))
    assert braking_cos_min(cos_min, -3.0, 0.0, g) == 1.0             # at the ground: level
    assert braking_cos_min(cos_min, -0.1, -1.0, g) == min(1.0, cos_min * (1 + 0.01 / (2 * BRAKING_HEIGHT_FLOOR_M) / g))


def _slew_plan(start, target, rate_radps, steps, Ts):
    """A slew shaper's plan written out here: from start towards target at rate_radps, (steps, 4)
    values and rates (roll, pitch; yaw and altitude held at 0.4 rad and 5 m)."""
    n = np.arange(1, steps + 1)[:, None]
    start, target = np.asarray(start, dtype=float), np.asarray(target, dtype=float)
    values = start + np.clip(target - start, -rate_radps * Ts * n, rate_radps * Ts * n)
    rates = np.diff(np.vstack([start, values]), axis=0) / Ts
    full_values = np.column_stack([values, np.full(steps, 0.4), np.full(steps, 5.0)])
    return full_values, np.column_stack([rates, np.zeros((steps, 2))])


def test_tilt_preview_is_the_stage_cost_of_the_reference_plan(vehicle):
    """With tilt_preview and a plan the stage references of c's roll and pitch are the plan's:
    stage k's angles and rates (as body rates at the reference attitude). Against the gradient
    of the stage and terminal cost from the prediction matrices, applied to the plan's stage
    references minus the held ones; and a plan that stops short of the horizon (the ramp ends
    on the set-point) is followed to its end, not beyond."""
    import dataclasses

    settings = dataclasses.replace(FLIGHT, tilt_preview=True, tilt_reference_lead_s=0.0, kinematics="body")
    N, Ts = settings.horizon, settings.sample_time_s
    x = np.array([0.15, 0.8, -0.05, -0.6, 0.4, 0.0, 5.0, 0.0])
    r = np.array([0.2, 1.0, -0.1, -1.0, 0.4, 0.0, 5.0, 0.0])
    plan = _slew_plan([0.2, -0.1], [0.3, -0.25], 1.0, N, Ts)   # roll stops after 10 steps, pitch after 15
    ctl = MpcController(vehicle, settings, SolverSettings(), PROFILES["flight"][2])
    seen = []
    ctl.on_solve = lambda c, b, w, info: seen.append(np.array(c, dtype=float))
    ctl.step(x, r, plan=plan)
    held = MpcController(vehicle, settings, SolverSettings(), PROFILES["flight"][2])
    held.on_solve = ctl.on_solve
    held.step(x, r)                # no plan: r held (the lead is 0)
    Wx = np.diag(np.tile(np.square(settings.state_weights), N))
    Wx[-8:, -8:] += terminal_weight(ctl.model, settings)
    per_state = 2 * np.hstack([ctl.qp.Gam, np.zeros((8 * N, 2))]).T @ Wx
    to_body = body_rates(0.2, -0.1, np.eye(3))
    deviation = np.zeros((N, 8))
    deviation[:, [0, 2]] = plan[0][:, :2] - r[[0, 2]]
    deviation[:, [1, 3, 5]] = np.column_stack([plan[1][:, :2] - r[[1, 3]], np.zeros(N)]) @ to_body.T
    gradient = -per_state @ deviation.ravel()
    assert plan[1][-1, 0] == 0.0 and plan[1][9, 0] == pytest.approx(1.0)   # the plan stops within the horizon
    assert np.abs(gradient).max() > 1e-3
    assert np.allclose(seen[0] - seen[1], gradient, rtol=1e-9, atol=1e-9 * np.abs(gradient).max())


def test_tilt_preview_reads_the_plan_the_lead_ahead_and_within_the_tilt_limits(vehicle):
    """tilt_reference_lead_s with tilt_preview: the reference and the stages are the plan read
    round(lead / Ts) periods further ahead, the same c as a plan that starts there; a plan
    beyond the soft tilt limit is held at the limit, at rest, as the target calculation holds r."""
    import dataclasses

    lead_steps = 4
    # no lift-limited tilt (and so none of what rests on it: the braking curve, the tilt yielding)
    led = dataclasses.replace(FLIGHT, tilt_preview=True, tilt_reference_lead_s=lead_steps * FLIGHT.sample_time_s,
                              thrust_margin=0.0, descent_brake_share=0.0, tilt_yields_to_braking=False)
    plain = dataclasses.replace(led, tilt_reference_lead_s=0.0)
    N, Ts = FLIGHT.horizon, FLIGHT.sample_time_s
    x = np.array([0.15, 0.8, -0.05, -0.6, 0.4, 0.0, 5.0, 0.0])
    r = np.array([0.2, 1.0, -0.1, -1.0, 0.4, 0.0, 5.0, 0.0])
    values, rates = _slew_plan([0.2, -0.1], [0.3, -0.25], 1.0, N + lead_steps, Ts)

    def first_c(settings, r, plan):
        ctl = MpcController(vehicle, settings, SolverSettings(), PROFILES["flight"][2])
        seen = []
        ctl.on_solve = lambda c, b, w, info: seen.append(np.array(c, dtype=float))
        ctl.step(x, r, plan=plan)
        return ctl, seen[0]

    ctl, c_led = first_c(led, r, (values, rates))
    assert ctl.plan_steps == N + lead_steps
    r_ahead = r.copy()
    r_ahead[[0, 2]], r_ahead[[1, 3]] = values[lead_steps - 1, :2], rates[lead_steps - 1, :2]
    _, c_plain = first_c(plain, r_ahead, (values[lead_steps:], rates[lead_steps:]))
    assert np.allclose(c_led, c_plain, rtol=1e-12, atol=1e-9)
    # beyond the limit: the stages past it are the limit at rest
    limit = FLIGHT.max_tilt_rad
    far_values, far_rates = _slew_plan([limit - 0.05, -0.1], [limit + 0.3, -0.1], 1.0, N, Ts)
    r_near = np.array([limit - 0.05, 1.0, -0.1, 0.0, 0.4, 0.0, 5.0, 0.0])
    _, c_far = first_c(plain, r_near, (far_values, far_rates))
    held_values, held_rates = far_values.copy(), far_rates.copy()
    held_rates[held_values[:, 0] > limit, 0] = 0.0
    held_values[:, 0] = np.minimum(held_values[:, 0], limit)
    _, c_held = first_c(plain, r_near, (held_values, held_rates))
    assert np.allclose(c_far, c_held, rtol=1e-12, atol=1e-9)
    assert (far_values[:, 0] > limit).sum() > 10            # the test has stages beyond the limit


def test_a_bad_reference_plan_is_the_failsafe_or_an_error_naming_it(vehicle):
    import dataclasses

    settings = dataclasses.replace(FLIGHT, tilt_preview=True)
    ctl = MpcController(vehicle, settings, SolverSettings(), PROFILES["flight"][2])
    x = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0])
    r = np.array([0.1, 1.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0])
    values, rates = _slew_plan([0.1, 0.0], [0.3, 0.0], 1.0, ctl.plan_steps, FLIGHT.sample_time_s)
    bad = values.copy()
    bad[3, 1] = math.nan
    result = ctl.step(x, r, plan=(bad, rates))
    assert result.failsafe_reason == "reference plan has NaN/inf"
    with pytest.raises(ValueError, match="reference plan"):
        ctl.step(x, r, plan=(values[:-1], rates[:-1]))
    with pytest.raises(ValueError, match="tilt_preview"):
        dataclasses.replace(settings, reference_extrapolation=True, yaw_preview=False,
                            yaw_preview_drift=False).validate()
