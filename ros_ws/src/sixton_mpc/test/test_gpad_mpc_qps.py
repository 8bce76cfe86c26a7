"""GPAD (sixton_gpad) on the MPC's own QPs, met in a closed loop on the nonlinear simulator: every
one within tolerance of the exact reference, the exact finish on steady steps, and float never
claiming SOLVED falsely (GPAD's tests on its own QPs: sixton_gpad/test/test_gpad.py)."""
import numpy as np
import pytest
import sixton_gpad as gpad
from qp_data import mpc_closed_loop_qps
from qp_generators import accuracy, conditioned_qp, reference_solution


@pytest.mark.parametrize("ncy", [5, 20])
@pytest.mark.parametrize(("precision", "eps"), [("double", 1e-3), ("double", 1e-6), ("float", 1e-3)])
def test_mpc_qps_of_a_closed_loop_meet_tolerance(ncy, precision, eps):
    H, G, steps = mpc_closed_loop_qps(constraint_horizon=ncy, seconds=4.0, case="wind", every=4)
    solver = gpad.Solver(H, G, precision=precision, eps_g=eps, eps_v=eps, max_iter=200_000)
    failures = []
    for k, (c, b) in enumerate(steps):
        _, f_star = reference_solution(H, c, G, b)
        w, info = solver.solve(c.astype(solver.dtype), b.astype(solver.dtype))
        violation, suboptimality = accuracy(H, c, G, b, w, f_star)
        if info.status != gpad.SOLVED or violation > eps or suboptimality > eps:
            failures.append((k, info.status, info.iterations, violation, suboptimality))
    assert len(steps) >= 100 and failures == []


@pytest.mark.parametrize("precision", ["double", "float"])
def test_the_exact_finish_ends_steady_steps_without_iterating_and_never_changes_the_answer(precision):
    """Warm-started on a closed loop's QPs, the exact finish solves most steps from the
    previous step's active rows with no GPAD iteration at all; off, GPAD iterates on them. Both
    ways every step is SOLVED within both tolerances of the reference, and the certified
    iteration bound is the same (the finish never changes the iteration)."""
    H, G, steps = mpc_closed_loop_qps(constraint_horizon=5, seconds=4.0, case="wind", every=2)
    iterations, bounds = {}, {}
    for finish in (True, False):
        solver = gpad.Solver(H, G, precision=precision, exact_finish=finish, adaptive_restart=False)
        solver.certify(np.full(len(G), 0.05), 10.0)  # a bound for the comparison (margins assumed)
        bounds[finish] = solver.iteration_bound
        its, wrong = [], []
        for k, (c, b) in enumerate(steps):
            _, f_star = reference_solution(H, c, G, b)
            w, info = solver.solve(c.astype(solver.dtype), b.astype(solver.dtype))
            violation, suboptimality = accuracy(H, c, G, b, w, f_star)
            if info.status != gpad.SOLVED or violation > 1e-3 or suboptimality > 1e-3:
                wrong.append((k, info.status, violation, suboptimality))
            assert finish or info.exact_finish_steps == 0
            its.append(info.iterations)
        assert wrong == [], (finish, wrong)
        iterations[finish] = np.array(its)
    assert np.median(iterations[True]) == 0 and np.mean(iterations[True] == 0) > 0.8, iterations[True]
    assert np.median(iterations[False]) >= 1
    assert bounds[True] == bounds[False] > 0


def _float_rounded(*arrays):
    """The data exactly as the float build receives it, in double (the QP it is asked to solve)."""
    return [np.asarray(a, np.float32).astype(np.float64) for a in arrays]


def test_float_never_claims_solved_falsely():
    """SOLVED means both tolerances hold for the QP the solver was given (its float data), in exact
    arithmetic: checked against a double active-set solution on 2100 float solves over cond(H)
    1e2..1e10, random (rotated and badly scaled) and the MPC's own QPs in raw (RPS)^2 units, with
    and without variable scaling. Before the exact certificate, 13 of the rotated cond >= 1e8 QPs
    came back SOLVED 0.9 % to 280 % above the optimum; and without variable scaling 69 of the 200
    raw-unit MPC QPs were reported infeasible."""
    rng = np.random.default_rng(11)
    cases = [(conditioned_qp(rng, cond, kind), {}) for cond in (1e2, 1e4, 1e6, 1e8, 1e10)
             for kind in ("rotated", "scaled") for _ in range(150)]
    H, G, steps = mpc_closed_loop_qps(constraint_horizon=5, seconds=6.0, case="wind", every=3, raw_units=True)
    assert np.linalg.cond(H) > 1e9
    cases += [((H, c, G, b), opts) for opts in ({}, {"scale_variables": False}, {"warm_start": False})
              for c, b in steps[:200]]
    assert len(cases) >= 2000
    outcomes, false_solved, false_infeasible = {}, [], []
    for k, ((H, c, G, b), opts) in enumerate(cases):
        H, c, G, b = _float_rounded(H, c, G, b)
        H = 0.5 * (H + H.T)
        try:
            _, f_star = reference_solution(H, c, G, b)
        except ValueError:   # not convex once rounded to float (rotated, cond 1e10): no reference
            outcomes["no reference"] = outcomes.get("no reference", 0) + 1
            continue
        try:
            solver = gpad.Solver(H, G, precision="float", max_iter=5000, **opts)
        except gpad.InvalidInputError:
            outcomes["refused"] = outcomes.get("refused", 0) + 1
            continue
        w, info = solver.solve(c.astype(np.float32), b.astype(np.float32))
        outcomes[info.status] = outcomes.get(info.status, 0) + 1
        violation, suboptimality = accuracy(H, c, G, b, w, f_star)
        if info.status == gpad.SOLVED and (violation > 1e-3 or suboptimality > 1e-3):
            false_solved.append((k, violation, suboptimality))
        if info.status == gpad.PRIMAL_INFEASIBLE:
            false_infeasible.append(k)   # every QP here is feasible
    print("float outcomes:", outcomes)
    assert false_solved == [] and false_infeasible == []
    assert outcomes.get(gpad.SOLVED, 0) >= 1500            # most are solved, and checked
    assert outcomes.get(gpad.SOLVED_INACCURATE, 0) >= 1     # the ill-conditioned ones say so
