"""Condensing of the paper's MPC: sizes (eq. 8), prediction, cost, constraints, settings."""
import dataclasses
import math

import numpy as np
import pytest
from sixton_core.vehicle import linear_model
from sixton_mpc.formulation import MpcConfigError, MpcSettings, condense, null_space


@pytest.mark.parametrize(("ncy", "rows"), [(5, 87), (20, 343)])
def test_qp_sizes_are_the_papers(model, ncy, rows):
    qp = condense(model, MpcSettings(constraint_horizon=ncy))
    assert qp.H.shape == (8, 8) and qp.G.shape == (rows, 8)
    assert rows == ncy * 17 + (1 if ncy == 20 else 0) + 2
    assert qp.c_x.shape == (8, 8) and qp.b_x.shape == (rows, 8)


def test_redundant_row_option_drops_only_repeated_rows(model):
    full = condense(model, MpcSettings())
    lean = condense(model, MpcSettings(remove_redundant_rows=True))
    assert lean.G.shape[0] == full.G.shape[0] - 12 * 4  # Nu = 1: one set of 12 hard rows instead of 5
    x0, d = np.zeros(8), np.zeros(4)
    full_rows = {tuple(np.round(np.append(g, b), 12)) for g, b in zip(full.G, full.bounds(x0, d), strict=True)}
    lean_rows = {tuple(np.round(np.append(g, b), 12)) for g, b in zip(lean.G, lean.bounds(x0, d), strict=True)}
    assert full_rows == lean_rows


def test_exact_zoh_discretisation(vehicle, model):
    A_c, _ = linear_model(vehicle)
    assert np.allclose(model.A, np.eye(8) + A_c * 0.01)  # double integrators: exact
    # a constant normalised input for one step: B = integral of e^(A t) B_c dt
    _, B_c = linear_model(vehicle)
    gain = vehicle.battery_gain(14.0) * model.mv_half_range
    expected = (np.eye(8) * 0.01 + A_c * 0.01**2 / 2) @ (B_c * gain)
    assert np.allclose(model.B, expected, rtol=1e-12, atol=1e-15)


def test_condensed_prediction_equals_step_by_step_simulation(model):
    settings = MpcSettings(control_horizon=3)
    qp = condense(model, settings)
    rng = np.random.default_rng(0)
    x0, d = rng.normal(size=8), rng.normal(size=4)
    u = rng.normal(size=18)
    predicted = (qp.Phi @ x0 + qp.Gam @ u + qp.Psi @ d).reshape(20, 8)
    x = x0
    for k in range(20):
        block = min(k, 2)
        x = model.A @ x + model.B @ u[6 * block:6 * block + 6] + model.E @ d
        assert np.allclose(predicted[k], x, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("steps", [0, 1, 3])
def test_lag_prediction_is_the_model_stepped_with_the_inputs_held(model, steps):
    """lag_compensation_steps: x(k + n) from n model steps with u, d and the angle drift held."""
    from sixton_mpc.formulation import lag_prediction

    rng = np.random.default_rng(11)
    x, u, d, v = rng.normal(size=8), rng.normal(size=6), rng.normal(size=4), rng.normal(size=3)
    expected = x.copy()
    for _ in range(steps):
        expected = model.A @ expected + model.B @ u + model.E @ d
        expected[[0, 2, 4]] += 0.01 * v
    assert np.allclose(lag_prediction(model, steps, 0.01).predict(x, u, d, v), expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("block_steps", [1, 4])
def test_blocked_moves_hold_for_their_block(model, block_steps):
    """move_blocking: u(0) acts for block_steps steps, u(1) for the next block_steps, u(2) the rest."""
    qp = condense(model, MpcSettings(control_horizon=3, move_block_steps=block_steps))
    rng = np.random.default_rng(5)
    x0, d, u = rng.normal(size=8), rng.normal(size=4), rng.normal(size=18)
    predicted = (qp.Phi @ x0 + qp.Gam @ u + qp.Psi @ d).reshape(20, 8)
    x = x0
    for k in range(20):
        block = min(k // block_steps, 2)
        x = model.A @ x + model.B @ u[6 * block:6 * block + 6] + model.E @ d
        assert np.allclose(predicted[k], x, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize(("control_horizon", "block_steps"), [(2, 6), (3, 4), (2, 1)])
def test_every_planned_move_is_within_the_rotor_limits(model, control_horizon, block_steps):
    """Each move of the control horizon has its hard rotor rows, also a move that no stage of the
    constraint horizon (Ncy = 5) reaches: a plan with one move beyond the limits is infeasible."""
    qp = condense(model, MpcSettings(control_horizon=control_horizon, move_block_steps=block_steps))
    u_lo, u_hi = model.normalised_from_mv(model.mv_min), model.normalised_from_mv(model.mv_max)
    x0, d = np.zeros(8), np.zeros(4)
    for block in range(control_horizon):
        for rotor in range(6):
            for bound in (u_lo[rotor] - 0.05, u_hi[rotor] + 0.05):
                w = np.zeros(qp.G.shape[1])
                w[6 * block + rotor] = bound
                w[qp.n_inputs:] = 10.0   # slacks large: only a hard row can refuse w
                assert np.any(qp.G @ w > qp.bounds(x0, d) + 1e-9), (block, rotor, bound)


def test_cost_of_the_qp_equals_the_cost_of_eq_5(model):
    settings = MpcSettings(input_rate_weight=0.3)
    qp = condense(model, settings)
    rng = np.random.default_rng(1)
    x0, r, d, u_prev = rng.normal(size=8), rng.normal(size=8), rng.normal(size=4), rng.normal(size=6)
    w = rng.normal(size=8)
    u, eps1, eps2 = w[:6], w[6], w[7]
    cost, x = 0.0, x0
    W = np.array(settings.state_weights)
    for k in range(1, 21):
        x = model.A @ x + model.B @ u + model.E @ d
        rk = r.copy()
        rk[[0, 2, 4, 6]] += k * 0.01 * r[[1, 3, 5, 7]]
        cost += np.sum((W * (x - rk)) ** 2)
    N = null_space(model.B)
    cost += settings.input_weight**2 * u @ u + settings.input_rate_weight**2 * np.sum((u - u_prev) ** 2)
    cost += settings.null_space_weight**2 * np.sum((N.T @ u) ** 2)
    cost += settings.rho_stage * eps1**2 + settings.rho_terminal * eps2**2
    c = qp.linear_term(x0, r, d, u_prev)
    qp_cost = 0.5 * w @ qp.H @ w + c @ w
    # the QP drops the constant term d of eq. 6: compare differences between two points
    w2 = rng.normal(size=8)
    u2 = w2[:6]
    cost2, x = 0.0, x0
    for k in range(1, 21):
        x = model.A @ x + model.B @ u2 + model.E @ d
        rk = r.copy()
        rk[[0, 2, 4, 6]] += k * 0.01 * r[[1, 3, 5, 7]]
        cost2 += np.sum((W * (x - rk)) ** 2)
    cost2 += settings.input_weight**2 * u2 @ u2 + settings.input_rate_weight**2 * np.sum((u2 - u_prev) ** 2)
    cost2 += settings.null_space_weight**2 * np.sum((N.T @ u2) ** 2)
    cost2 += settings.rho_stage * w2[6] ** 2 + settings.rho_terminal * w2[7] ** 2
    assert (0.5 * w2 @ qp.H @ w2 + c @ w2) - qp_cost == pytest.approx(cost2 - cost, rel=1e-9)


def test_h_is_positive_definite_and_the_null_space_weight_is_why(model):
    qp = condense(model, MpcSettings())
    assert np.linalg.eigvalsh(qp.H).min() > 0
    # without input weights two input directions (six rotors, four DOF) carry no curvature
    bare = condense(model, MpcSettings(null_space_weight=0.0, input_weight=1e-9, input_rate_weight=0.0))
    eig = np.linalg.eigvalsh(bare.H[:6, :6])
    assert np.sum(eig < 1e-12 * eig.max()) == 2
    # the null-space weight conditions H (diagonally scaled) by two orders of magnitude
    def scaled_cond(H):
        d = 1 / np.sqrt(np.diag(H))
        return np.linalg.cond(d[:, None] * H * d[None, :])

    assert scaled_cond(qp.H) < 1e3 < 1e4 < scaled_cond(condense(model, MpcSettings(
        null_space_weight=0.0, input_weight=0.1, input_rate_weight=0.0)).H)


def test_null_space_weight_moves_no_predicted_state(model):
    rng = np.random.default_rng(3)
    x0, r = rng.normal(size=8) * 0.1, rng.normal(size=8) * 0.1
    plans = []
    for weight in (0.5, 1.0, 10.0):
        qp = condense(model, MpcSettings(null_space_weight=weight))
        c = qp.linear_term(x0, r, np.zeros(4), np.zeros(6))
        w = -np.linalg.solve(qp.H, c)  # unconstrained optimum
        plans.append(qp.Gam @ w[:6])
    assert np.allclose(plans[0], plans[1], atol=1e-9) and np.allclose(plans[1], plans[2], atol=1e-9)


def test_constraints_are_the_hard_and_soft_limits(model):
    qp = condense(model, MpcSettings())
    assert qp.row_kinds.count("hard") == 12 * 5 and qp.row_kinds.count("soft") == 5 * 5
    assert qp.row_kinds.count("terminal") == 0 and qp.row_kinds.count("slack") == 2
    # at trim, level, on the ground, with zero slack every row holds
    x0 = np.zeros(8)
    x0[6] = 0.1
    assert np.all(qp.G @ np.zeros(8) <= qp.bounds(x0, np.zeros(4)) + 1e-12)
    # a tilt beyond pi/4 can only be met with a slack
    x0[0] = math.pi / 4 + 0.1
    assert np.any(qp.G @ np.zeros(8) > qp.bounds(x0, np.zeros(4)))


@pytest.mark.parametrize(("field", "value", "message"), [
    ("horizon", 0, "horizon"), ("control_horizon", 30, "control_horizon"), ("constraint_horizon", 0,
                                                                             "constraint_horizon"),
    ("input_weight", -1.0, "input_weight"), ("null_space_weight", -1.0, "null_space_weight"),
    ("state_weights", (1.0,) * 7, "state_weights"),
    ("rho_stage", -1.0, "rho_stage"), ("max_tilt_rad", 2.0, "max_tilt_rad"), ("terminal_rows", "x", "terminal"),
    ("move_block_steps", 0, "move_block_steps"), ("yaw_preview", True, "yaw_preview"),
    ("yaw_reference_lead_rad", -0.1, "yaw_reference_lead_rad"),
    ("lag_compensation_steps", -1, "lag_compensation_steps"), ("lag_compensation_steps", 1.5, "lag_compensation_steps"),
    ("lag_compensation_steps", 21, "lag_compensation_steps")])
def test_bad_settings_name_the_field(model, field, value, message):
    with pytest.raises(MpcConfigError, match=message):
        condense(model, dataclasses.replace(MpcSettings(), **{field: value}))
