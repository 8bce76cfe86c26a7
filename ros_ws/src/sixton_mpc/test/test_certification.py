"""The MPC's certified iteration bound: the Slater certificate against exact solutions of QPs drawn
from the operating envelope, and the closed loop staying inside it."""
import math

import numpy as np
import pytest
from python_law import PythonMpcLaw as MpcController
from sixton_core.control_result import SOLVER_SOLVED
from sixton_core.vehicle import VehicleParams, default_params_path
from sixton_mpc.certification import OperatingEnvelope, slater_certificate
from sixton_mpc.design import SolverSettings
from sixton_mpc.formulation import MpcConfigError, MpcSettings

VEHICLE = VehicleParams.from_yaml(default_params_path())


def exact_duals(H, c, G, b):
    """w*, V*, and the optimal duals of min 1/2 w'Hw + c'w s.t. Gw <= b (quadprog)."""
    import quadprog

    w, _, _, _, lagrangian, _ = quadprog.solve_qp(H, -c, -G.T, -b)
    return w, 0.5 * w @ H @ w + c @ w, lagrangian


def envelope_samples(ctl: MpcController, count: int, rng: np.random.Generator):
    """(x, r, d, u_prev) in the envelope: uniform, and half of them pushed onto its faces."""
    env = ctl.envelope
    x_lo, x_hi = env.state_box()
    u_lo = ctl.model.normalised_from_mv(ctl.model.mv_min)
    u_hi = ctl.model.normalised_from_mv(ctl.model.mv_max)
    err = np.asarray(env.error_max)
    for k in range(count):
        pick = (lambda lo, hi: np.where(rng.random(lo.shape) < 0.5, lo, hi)) if k % 2 else rng.uniform
        r = pick(np.asarray(env.reference_min), np.asarray(env.reference_max))
        x = np.clip(pick(r - err, r + err), x_lo, x_hi)
        x = np.clip(x, r - err, r + err)
        d = pick(-np.asarray(env.disturbance_max), np.asarray(env.disturbance_max))
        u_prev = pick(u_lo, u_hi)
        if env.contains(x, r, d):
            yield x, r, d, u_prev


@pytest.mark.parametrize(("ncy", "lag_steps"), [(5, 0), (20, 0), (5, 2)])
def test_slater_certificate_holds_on_qps_drawn_from_the_envelope(ncy, lag_steps):
    """QPs built the controller's way; with lag_compensation_steps the QP starts from the state
    predicted with u_prev and d (so b depends on u_prev, c and b on d through the prediction),
    and the certificate made without the lag would not hold on some of them."""
    import dataclasses

    from sixton_mpc.certification import certify_solver

    settings = dataclasses.replace(MpcSettings(constraint_horizon=ncy), lag_compensation_steps=lag_steps)
    ctl = MpcController(VEHICLE, settings, SolverSettings())
    cert, qp = ctl.certificate, ctl.qp
    blind = certify_solver(ctl.gpad_solver, qp, ctl.model, ctl.envelope)[0] if lag_steps else None
    checked = blind_broken = 0
    for x, r, d, u_prev in envelope_samples(ctl, 400, np.random.default_rng(ncy + lag_steps)):
        x_qp = ctl.lag.predict(x, u_prev, d, np.zeros(3))   # x itself without the lag
        c, b = qp.linear_term(x_qp, r, d, u_prev), qp.bounds(x_qp, d)
        assert np.all(b - qp.G @ cert.slater_point >= cert.row_margin - 1e-9)
        w, v_star, lam = exact_duals(qp.H, c, qp.G, b)
        v_hat = 0.5 * cert.slater_point @ qp.H @ cert.slater_point + c @ cert.slater_point
        assert v_hat - v_star <= cert.gap_bound
        assert lam @ cert.row_margin <= cert.gap_bound * (1 + 1e-9)   # what the dual bound rests on
        assert w[qp.n_inputs] <= cert.slack_max[0] + 1e-6 and w[qp.n_inputs + 1] <= cert.slack_max[1] + 1e-6
        if blind is not None:
            v_blind = 0.5 * blind.slater_point @ qp.H @ blind.slater_point + c @ blind.slater_point
            blind_broken += bool(np.any(b - qp.G @ blind.slater_point < blind.row_margin - 1e-9)
                                 or v_blind - v_star > blind.gap_bound)
        checked += 1
    assert checked >= 350
    assert blind is None or blind_broken > 0


def test_a_smaller_slack_is_refused_when_it_is_not_strictly_feasible():
    ctl = MpcController(VEHICLE, MpcSettings(), SolverSettings(solver="osqp"))
    assert slater_certificate(ctl.qp, ctl.model, ctl.envelope, slack=1e-6) is None  # tilt rows need ~0.6 rad


def test_controller_reports_the_certified_bound_for_gpad_only():
    gpad_ctl = MpcController(VEHICLE, MpcSettings(), SolverSettings())
    assert gpad_ctl.iteration_bound > gpad_ctl.iteration_limit  # the theory's worst case is far above the cap
    assert gpad_ctl.dual_bound > 0 and gpad_ctl.gpad_solver.settings["dual_bound"] == pytest.approx(gpad_ctl.dual_bound)
    float_ctl = MpcController(VEHICLE, MpcSettings(), SolverSettings(precision="float"))
    assert float_ctl.iteration_bound > 0
    osqp_ctl = MpcController(VEHICLE, MpcSettings(), SolverSettings(solver="osqp"))
    assert osqp_ctl.iteration_bound == 0
    hover = np.array([0, 0, 0, 0, 0, 0, 2.0, 0])
    assert osqp_ctl.step(hover, hover).suboptimality_bound == -1  # OSQP certifies no gap
    restarting = MpcController(VEHICLE, MpcSettings(), SolverSettings(adaptive_restart=True))
    assert restarting.iteration_bound == 0 and restarting.dual_bound > 0  # restarts void the theorem


def test_the_certified_bound_is_the_theorems_count():
    """The reported bound against the theorem recomputed here (Patrinos & Bemporad 2014: the
    averaged iterate after nu + 1 iterates is eps_v-optimal once (nu + 2)^2 >= 2 L D^2 / eps_v,
    D = 2 x dual bound warm-started, 1 x cold) from the solver's L and dual bound, and its
    scaling: a 100x tighter eps takes 10x the iterations, a cold start half the warm one's."""
    warm = MpcController(VEHICLE, MpcSettings(), SolverSettings())
    cold = MpcController(VEHICLE, MpcSettings(), SolverSettings(warm_start=False))
    tight = MpcController(VEHICLE, MpcSettings(), SolverSettings(eps=1e-5))
    for ctl, d_factor in ((warm, 2.0), (cold, 1.0), (tight, 2.0)):
        solver = ctl.gpad_solver
        need_v = 2 * solver.lipschitz * (d_factor * ctl.dual_bound) ** 2 / ctl.solver_settings.eps
        # the optimality test dominates here; the feasibility test can only ask for more
        assert ctl.iteration_bound >= math.ceil(math.sqrt(need_v)) - 1
        assert ctl.iteration_bound <= math.ceil(math.sqrt(need_v)) - 1 + 1e-6 * ctl.iteration_bound
    assert (warm.iteration_bound + 1) / (cold.iteration_bound + 1) == pytest.approx(2.0, rel=1e-5)
    assert (tight.iteration_bound + 1) / (warm.iteration_bound + 1) == pytest.approx(10.0, rel=1e-5)


@pytest.mark.parametrize("case", ["wind", "battery"])
def test_aggressive_closed_loop_stays_in_the_envelope_and_inside_the_dual_bound(case):
    from qp_data import closed_loop, paper_disturbances

    # the aggressive scenarios' set-points, take-off from the ground, the disturbance after 2 s
    ctl = MpcController(VEHICLE, MpcSettings(), SolverSettings())
    infos = []
    ctl.on_solve = lambda c, b, w, info: infos.append(info)
    _, results = closed_loop(ctl, VEHICLE, 6.0, (0.5, -0.5, math.pi / 4, 5.0), paper_disturbances(case))
    inside = [r.within_envelope for r in results]
    for result in results:
        # every solved step carries its a-posteriori certificate: cost - optimum <= eps_v max(1, |cost|)
        assert result.solver_status == SOLVER_SOLVED
        assert 0 <= result.suboptimality_bound <= 1.01e-3 * max(1.0, abs(result.cost))
    assert all(inside)
    assert max(info.iterations for info in infos) < ctl.iteration_limit   # no step stopped at the cap
    norms = [info.dual_norm for info in infos]
    assert 0 < max(norms) <= ctl.dual_bound


def test_controller_flags_steps_outside_the_envelope():
    ctl = MpcController(VEHICLE, MpcSettings(), SolverSettings())
    hover = np.array([0, 0, 0, 0, 0, 0, 2.0, 0])
    assert ctl.step(hover, hover).within_envelope
    tilted = hover.copy()
    tilted[0] = 0.9                                   # 0.9 rad from a level reference: error > 0.6
    assert not ctl.step(tilted, hover).within_envelope
    assert not ctl.failsafe("test").within_envelope


@pytest.mark.parametrize(("field", "value", "text"), [
    ("error_max", (1.0,) * 7, "8 finite numbers"),
    ("error_max", (-1.0,) + (1.0,) * 7, ">= 0"),
    ("reference_max", (-10.0,) * 8, "each >= its reference_min"),
    ("disturbance_max", (math.nan,) * 4, "4 finite numbers"),
    ("state_min", (50.0,) * 8, "each >= its state_min"),
])
def test_a_bad_envelope_is_refused_by_name(field, value, text):
    with pytest.raises(MpcConfigError, match=text):
        MpcController(VEHICLE, MpcSettings(), SolverSettings(), envelope=OperatingEnvelope(**{field: value}))



def test_a_bound_beyond_what_the_status_field_holds_is_reported_as_saturated():
    """The flight profile's theorem count is beyond 2e9 iterations (L x dual bound^2 / eps): the
    solver returns the message's saturation value, and the status text says so rather than
    print it as a count (the node's log, the run report's "cap / certified bound")."""
    import sixton_gpad as gpad
    from sixton_core.control_result import ITERATION_BOUND_SATURATED, iteration_bound_text
    from sixton_mpc.design import PROFILES

    assert gpad.ITERATION_BOUND_SATURATED == ITERATION_BOUND_SATURATED  # one contract, C and message
    flight = MpcController(VEHICLE, *PROFILES["flight"])
    solver = flight.gpad_solver
    need_v = 2 * solver.lipschitz * (2 * flight.dual_bound) ** 2 / flight.solver_settings.eps
    assert math.sqrt(need_v) > ITERATION_BOUND_SATURATED  # the theorem's count does not fit
    assert flight.iteration_bound == ITERATION_BOUND_SATURATED
    assert iteration_bound_text(flight.iteration_bound) == f"> {ITERATION_BOUND_SATURATED} (saturated)"
    paper = MpcController(VEHICLE, *PROFILES["paper"])
    assert 0 < paper.iteration_bound < ITERATION_BOUND_SATURATED
    assert iteration_bound_text(paper.iteration_bound) == str(paper.iteration_bound)
    assert iteration_bound_text(0) == "none"
