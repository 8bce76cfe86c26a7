"""GPAD (C core through the extension) against an exact reference, and its error handling (its
tests on the MPC's own QPs: sixton_mpc/test/test_gpad_mpc_qps.py)."""
import threading

import numpy as np
import pytest
import sixton_gpad as gpad
from qp_generators import accuracy, paper_random_qp, reference_solution

N_RANDOM_QPS = 1000


def random_qps(seed, count=N_RANDOM_QPS):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        H, c, G, b = paper_random_qp(int(rng.integers(2, 21)), rng)
        yield H, c, G, b, reference_solution(H, c, G, b)[1]


@pytest.mark.parametrize(("precision", "eps"), [("double", 1e-3), ("double", 1e-6), ("float", 1e-3)])
def test_paper_random_qps_meet_tolerance(precision, eps):
    failures = []
    for k, (H, c, G, b, f_star) in enumerate(random_qps(seed=42)):
        solver = gpad.Solver(H, G, precision=precision, eps_g=eps, eps_v=eps, max_iter=200_000)
        dtype = solver.dtype
        w, info = solver.solve(c.astype(dtype), b.astype(dtype))
        violation, suboptimality = accuracy(H, c, G, b, w, f_star)
        if info.status != gpad.SOLVED or violation > eps or suboptimality > eps:
            failures.append((k, info.status, info.iterations, violation, suboptimality))
    assert failures == []


def test_certified_gap_bounds_the_true_suboptimality():
    for H, c, G, b, f_star in random_qps(seed=7, count=200):
        w, info = gpad.Solver(H, G).solve(c, b)
        f = 0.5 * w @ H @ w + c @ w
        assert info.gap != -1  # certified; may be < 0 since w may violate rows by up to eps_g
        assert f - f_star <= info.gap + 1e-9 * max(1, abs(f_star))


@pytest.mark.parametrize("switch", ["scale_variables", "scale_rows", "remove_duplicates", "jacobi",
                                    "adaptive_restart", "warm_start"])
def test_each_speed_up_can_be_switched_off(switch):
    """Off, every QP is still solved; and the switch does something: on the same QPs the
    iterations (or, for merging, the reduced rows; for warm start, a second, nearby solve) differ."""
    changed = 0
    for H, c, G, b, f_star in random_qps(seed=3, count=50):
        # the iteration's switches, so with the exact finish off: on these QPs it solves every one
        # before the first iteration (test_the_exact_finish_solves_from_no_rows_at_all)
        base = {"exact_finish": False}
        if switch in ("scale_variables", "scale_rows"):
            # with Jacobi on, the dual is invariant to both (G D (D H D)^-1 D G' = G H^-1 G', and
            # Jacobi renormalises the rows): measured, not one iteration changed on these QPs; so
            # they are compared where they act, with Jacobi off
            base["jacobi"] = False
        if switch == "remove_duplicates":
            G, b = np.vstack([G, 3.0 * G[:2]]), np.concatenate([b, 3.0 * b[:2] + 0.1])
            _, f_star = reference_solution(H, c, G, b)
        off = gpad.Solver(H, G, max_iter=200_000, **{**base, switch: False})
        on = gpad.Solver(H, G, max_iter=200_000, **base)
        w, info = off.solve(c, b)
        _, info_on = on.solve(c, b)
        if switch == "warm_start":   # only a second solve can tell
            w, info = off.solve(c, b + 1e-3)
            _, info_on = on.solve(c, b + 1e-3)
            violation, suboptimality = accuracy(H, c, G, b + 1e-3, w, reference_solution(H, c, G, b + 1e-3)[1])
        else:
            violation, suboptimality = accuracy(H, c, G, b, w, f_star)
        assert info.status == gpad.SOLVED
        assert violation <= 1e-3 and suboptimality <= 1e-3
        changed += (off.reduced_rows != on.reduced_rows if switch == "remove_duplicates"
                    else info.iterations != info_on.iterations)
    assert changed > 0, f"switching {switch} off changed nothing on 50 QPs"


def test_duplicate_rows_are_merged_and_keep_the_tightest_bound():
    rng = np.random.default_rng(5)
    H, c, G, b = paper_random_qp(6, rng)
    G2 = np.vstack([G, 2.5 * G[:3]])  # positive multiples of the first three rows
    b2 = np.concatenate([b, 2.5 * b[:3] - 0.05])  # ... two of them tighter
    solver = gpad.Solver(H, G2, eps_g=1e-7, eps_v=1e-7, max_iter=100_000)
    assert solver.reduced_rows == G.shape[0]
    w, info = solver.solve(c, b2)
    _, f_star = reference_solution(H, c, G2, b2)
    violation, suboptimality = accuracy(H, c, G2, b2, w, f_star)
    assert info.status == gpad.SOLVED and violation <= 1e-7 and suboptimality <= 1e-7
    duals = solver.get_duals()
    assert np.all(duals >= 0)
    # a merged row's multiplier belongs to its tightest member: the looser originals carry none
    assert np.all(duals[:3] == 0) and np.any(duals[G.shape[0]:] > 0)
    assert np.allclose(duals * (G2 @ w - b2), 0, atol=1e-6)   # complementary slackness
    # KKT stationarity with the reported duals, in original units
    assert np.allclose(H @ w + c + G2.T @ duals, 0, atol=1e-4)


def test_warm_start_cuts_iterations_on_a_repeated_solve():
    rng = np.random.default_rng(11)
    H, c, G, b = paper_random_qp(10, rng)
    solver = gpad.Solver(H, G, adaptive_restart=False, exact_finish=False)  # the iteration's warm start
    _, cold = solver.solve(c, b)
    _, warm = solver.solve(c, b + 1e-4)
    assert warm.iterations < cold.iterations / 3
    solver.reset_duals()
    _, again = solver.solve(c, b)
    assert again.iterations == cold.iterations


def test_lipschitz_is_the_spectral_norm_of_the_scaled_dual_hessian():
    rng = np.random.default_rng(2)
    H, _c, G, _b = paper_random_qp(7, rng)
    raw = gpad.Solver(H, G, scale_variables=False, scale_rows=False, jacobi=False, remove_duplicates=False)
    M = G @ np.linalg.solve(H, G.T)
    assert raw.lipschitz == pytest.approx(np.linalg.eigvalsh(M).max(), rel=1e-9)
    assert raw.lipschitz < np.linalg.norm(M, "fro")


def test_infeasible_qp_is_reported():
    H = np.eye(2)
    G = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]])
    b = np.array([-1.0, -1.0, 5.0])  # x <= -1 and x >= 1
    for precision in ("double", "float"):
        solver = gpad.Solver(H, G, precision=precision)
        w, info = solver.solve(np.zeros(2, solver.dtype), b.astype(solver.dtype))
        assert info.status == gpad.PRIMAL_INFEASIBLE
        assert np.all(np.isnan(w))


def test_zero_row_with_negative_bound_is_infeasible():
    solver = gpad.Solver(np.eye(2), np.array([[0.0, 0.0], [1.0, 1.0]]))
    _, info = solver.solve(np.zeros(2), np.array([-1.0, 1.0]))
    assert info.status == gpad.PRIMAL_INFEASIBLE
    w, info = solver.solve(np.zeros(2), np.array([1.0, 1.0]))
    assert info.status == gpad.SOLVED and np.allclose(w, 0)


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("small", [1e-3, 1e-6])
def test_a_row_much_smaller_than_the_others_is_still_a_constraint(precision, small):
    # small * w1 <= -1 (w1 <= -1/small) beside 1e3 * w2 <= 1e3: in float a relative 'zero row'
    # test once took the first row for 0 <= b and called the QP infeasible
    solver = gpad.Solver(np.eye(2), np.array([[small, 0.0], [0.0, 1e3]]), precision=precision)
    dtype = solver.dtype
    w, info = solver.solve(np.zeros(2, dtype), np.array([-1.0, 1e3], dtype))
    assert info.status == gpad.SOLVED, info
    assert w[0] == pytest.approx(-1 / small, rel=2e-3) and abs(w[1]) <= 1e-3, w


@pytest.mark.parametrize("precision", ["double", "float"])
def test_solved_means_within_tolerance_on_rows_of_mixed_scale_near_equalities_and_duplicates(precision):
    # QPs unlike the paper's: rows scaled by 1e-3..1e3, a near-equality pair (width 0.01) and a
    # tighter duplicate; a SOLVED status must mean both tolerances hold, evaluated in double
    rng = np.random.default_rng(17)
    wrong = []
    for k in range(300):
        n, m = int(rng.integers(2, 12)), int(rng.integers(4, 30))
        A = rng.standard_normal((n, n))
        H, c = A @ A.T + 0.1 * np.eye(n), 10 * rng.standard_normal(n)
        G, x0 = rng.standard_normal((m, n)), rng.standard_normal(n)
        b = G @ x0 + rng.random(m)                      # x0 strictly inside every row
        G[1], b[0], b[1] = -G[0], G[0] @ x0 + 0.005, -G[0] @ x0 + 0.005
        G[2], b[2] = 2.0 * G[3], b[3] + G[3] @ x0       # twice row 3, half its margin
        scale = 10.0 ** rng.uniform(-3, 3, m)
        G, b = G * scale[:, None], b * scale
        _, f_star = reference_solution(H, c, G, b)
        solver = gpad.Solver(H, G, precision=precision, max_iter=200_000)
        w, info = solver.solve(c.astype(solver.dtype), b.astype(solver.dtype))
        violation, suboptimality = accuracy(H, c, G, b, w, f_star)
        if info.status != gpad.SOLVED or violation > 1e-3 or suboptimality > 1e-3:
            wrong.append((k, info.status, violation, suboptimality))
    assert wrong == []


def test_iteration_cap_returns_the_averaged_point_with_its_violation():
    rng = np.random.default_rng(9)
    H, c, G, b = paper_random_qp(15, rng)
    w, info = gpad.Solver(H, G, max_iter=3, warm_start=False, exact_finish=False).solve(c, b)
    assert info.status == gpad.MAX_ITERATIONS and info.iterations == 3
    assert np.all(np.isfinite(w))
    assert info.max_violation == pytest.approx(max(0.0, np.max(G @ w - b)), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_data_raises(bad):
    H, G = np.eye(2), np.eye(2)
    with pytest.raises(ValueError, match="NaN or inf"):
        gpad.Solver(np.array([[1.0, bad], [bad, 1.0]]), G)
    solver = gpad.Solver(H, G)
    with pytest.raises(gpad.InvalidInputError, match="NaN or inf"):
        solver.solve(np.array([0.0, bad]), np.ones(2))
    with pytest.raises(gpad.InvalidInputError, match="NaN or inf"):
        solver.solve(np.zeros(2), np.array([bad, 1.0]))


@pytest.mark.parametrize("H", [np.array([[1.0, 2.0], [2.0, 1.0]]), np.array([[1.0, 0.0], [0.0, 0.0]]),
                               np.array([[1.0, 0.5], [0.0, 1.0]])])
def test_h_not_positive_definite_raises(H):
    with pytest.raises(gpad.InvalidInputError, match="positive definite"):
        gpad.Solver(H, np.eye(2))


def test_wrong_sizes_dtypes_and_layouts_raise():
    solver = gpad.Solver(np.eye(3), np.ones((4, 3)))
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        solver.solve(np.zeros(2), np.ones(4))
    with pytest.raises(ValueError, match=r"shape \(4,\)"):
        solver.solve(np.zeros(3), np.ones(5))
    with pytest.raises(ValueError, match="dtype"):
        solver.solve(np.zeros(3, np.float32), np.ones(4))
    with pytest.raises(ValueError, match="contiguous"):
        solver.solve(np.zeros(6)[::2], np.ones(4))
    with pytest.raises(ValueError, match="numpy array"):
        solver.solve([0.0, 0.0, 0.0], np.ones(4))
    with pytest.raises(ValueError, match=r"expected \(m, 3\): one column per variable"):
        gpad.Solver(np.eye(3), np.ones((4, 2)))
    with pytest.raises(ValueError, match="square"):
        gpad.Solver(np.ones((2, 3)), np.ones((4, 3)))
    with pytest.raises(ValueError, match="precision"):
        gpad.Solver(np.eye(2), np.eye(2), precision="half")


@pytest.mark.parametrize(("name", "value", "error"), [
    ("max_iter", 0, ValueError), ("eps_g", -1.0, ValueError), ("eps_v", float("nan"), ValueError),
    ("jacobi", 2, ValueError), ("infeasibility_check_every", 0, ValueError), ("max_iter", 1.5, TypeError),
    ("no_such_setting", 1, TypeError)])
def test_bad_settings_raise_naming_the_field(name, value, error):
    with pytest.raises(error, match=name):
        gpad.Solver(np.eye(2), np.eye(2), **{name: value})


def test_every_setting_gets_its_c_default():
    defaults = gpad.default_settings()
    assert gpad.Solver(np.eye(2), np.eye(2)).settings == defaults
    assert set(defaults) == {"max_iter", "eps_g", "eps_v", "warm_start", "scale_variables", "scale_rows",
                             "remove_duplicates", "jacobi", "adaptive_restart", "infeasibility_check_every",
                             "eps_infeasible", "dual_bound", "exact_finish"}
    assert defaults["eps_g"] == 1e-3 and defaults["max_iter"] == 2000


def test_update_settings_keeps_setup_fixed_switches():
    solver = gpad.Solver(np.eye(2), np.eye(2))
    solver.update_settings(max_iter=7, eps_g=1e-5)
    assert solver.settings["max_iter"] == 7 and solver.settings["eps_g"] == 1e-5
    with pytest.raises(ValueError, match="fixed at setup"):
        solver.update_settings(jacobi=False)


def slater_data(H, c, b):
    """The paper generator's b > 0 makes w^ = 0 a Slater point: margins b, and
    V(0) - V* <= V(0) - min_w V(w) = c'H^-1 c / 2."""
    return b, 0.5 * c @ np.linalg.solve(H, c)


def test_no_iteration_bound_without_a_certificate_or_with_restarts():
    H, c, G, b = paper_random_qp(5, np.random.default_rng(4))
    solver = gpad.Solver(H, G)  # the C defaults: adaptive restart on
    assert solver.iteration_bound == 0 and solver.settings["dual_bound"] == 0
    solver.certify(*slater_data(H, c, b))
    assert solver.iteration_bound == 0 and solver.settings["dual_bound"] > 0  # restarts void the theorem
    solver.update_settings(adaptive_restart=False)
    warm = solver.iteration_bound
    solver.update_settings(warm_start=False)  # D = B instead of 2B: about half the iterations
    assert 0 < solver.iteration_bound < warm
    assert solver.settings["dual_bound"] > 0


@pytest.mark.parametrize("scale", [1.0, 2.0, 1e-3, 1e3])
@pytest.mark.parametrize("copies", [1, 3])
def test_dual_bound_is_tight_on_one_row_whatever_its_scale(scale, copies):
    # min w^2/2 - 5w s.t. scale * w <= scale (repeated): w* = 1, y* = 4 in unit rows, and the Slater
    # point w^ = 0 (margin scale, gap 4.5) bounds it by 4.5
    H, c = np.eye(1), np.array([-5.0])
    G, b = np.full((copies, 1), scale), np.full(copies, scale)
    solver = gpad.Solver(H, G, eps_g=1e-9, eps_v=1e-9, max_iter=100_000, warm_start=False)
    assert solver.certify(b, 4.5) == pytest.approx(4.5)
    w, info = solver.solve(c, b)
    assert info.status == gpad.SOLVED and w[0] == pytest.approx(1.0)
    assert info.dual_norm == pytest.approx(4.0) and info.dual_norm <= solver.settings["dual_bound"]


@pytest.mark.parametrize("switches", [{}, {"jacobi": False, "adaptive_restart": False},
                                      {"scale_variables": False, "scale_rows": False},
                                      {"remove_duplicates": False}])
def test_optimal_duals_lie_inside_the_certified_dual_bound(switches):
    worst = 0.0
    for H, c, G, b, _ in random_qps(seed=21, count=200):
        G2 = np.vstack([G, 3.0 * G[:2]])          # duplicates, merged or not
        b2 = np.concatenate([b, 3.0 * b[:2]])
        solver = gpad.Solver(H, G2, eps_g=1e-8, eps_v=1e-8, max_iter=1_000_000, **switches)
        bound = solver.certify(*slater_data(H, c, b2))
        _, info = solver.solve(c, b2)
        assert info.status == gpad.SOLVED
        assert info.dual_norm <= bound * (1 + 1e-6)
        worst = max(worst, info.dual_norm / bound)
    assert worst > 1e-3  # the bound is not vacuous either


@pytest.mark.parametrize("precision", ["double", "float"])
def test_certified_cap_holds_even_from_a_wild_warm_start(precision):
    # max_iter = the certified bound: the averaged iterate returned at the cap meets both tolerances
    # by the theorem; the warm start (1e12 in every row) is pulled into the dual ball first. Without
    # that projection the same cap ends 0.02-0.4 outside the rows (measured).
    rng = np.random.default_rng(11)
    for n in (2, 3, 4, 6, 8):
        H, c, G, b = paper_random_qp(n, rng)
        _, f_star = reference_solution(H, c, G, b)
        solver = gpad.Solver(H, G, precision=precision, adaptive_restart=False)
        solver.certify(*slater_data(H, c, b))
        solver.update_settings(max_iter=solver.iteration_bound)
        solver.set_duals(np.full(G.shape[0], 1e12, dtype=solver.dtype))
        w, info = solver.solve(c.astype(solver.dtype), b.astype(solver.dtype))
        violation, suboptimality = accuracy(H, c, G, b, w, f_star)
        assert info.iterations <= solver.iteration_bound
        assert violation <= 1e-3 and suboptimality <= 1e-3, (n, info)


@pytest.mark.parametrize(("margin", "gap"), [(0.0, 1.0), (-1.0, 1.0), (np.nan, 1.0), (1.0, -1.0), (1.0, np.inf)])
def test_certify_rejects_a_false_slater_point(margin, gap):
    solver = gpad.Solver(np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="row_margin must be finite and > 0"):
        solver.certify(np.array([1.0, margin]), gap)
    assert solver.iteration_bound == 0


def test_certify_checks_the_margin_shape():
    solver = gpad.Solver(np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        solver.certify(np.ones(3), 1.0)


def test_solve_releases_the_gil_and_solvers_are_independent():
    rng = np.random.default_rng(8)
    problems = [paper_random_qp(12, rng) for _ in range(2)]
    results = {}

    def work(k):
        H, c, G, b = problems[k]
        solver = gpad.Solver(H, G, warm_start=False)
        results[k] = [solver.solve(c, b)[0] for _ in range(200)]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k, (H, c, G, b) in enumerate(problems):
        expected = gpad.Solver(H, G, warm_start=False).solve(c, b)[0]
        assert all(np.array_equal(w, expected) for w in results[k])


def test_the_exact_finish_solves_from_no_rows_at_all():
    """Cold (no warm start), the exact finish builds the working set row by row (up to 2 n
    changes) and returns the certified solution before GPAD's first iteration on most QPs with
    more than four rows active at the optimum (a fixed 4 changes left every one of them to the
    iteration). Where it cannot (as many active rows as variables: it leaves those to the
    iteration), GPAD iterates; every QP ends SOLVED either way."""
    rng = np.random.default_rng(21)
    finished = []
    for _ in range(200):
        H, c, G, b = paper_random_qp(int(rng.integers(6, 13)), rng)
        w_star, f_star = reference_solution(H, c, G, b)
        w, info = gpad.Solver(H, G, warm_start=False).solve(c, b)
        violation, suboptimality = accuracy(H, c, G, b, w, f_star)
        assert info.status == gpad.SOLVED and violation <= 1e-3 and suboptimality <= 1e-3
        if np.sum(G @ w_star - b > -1e-7) > 4:
            finished.append(info.iterations == 0 and 4 < info.exact_finish_steps <= 2 * len(H) * (1 + 3))
    assert len(finished) >= 100 and np.mean(finished) >= 0.9, (len(finished), np.mean(finished))


@pytest.mark.parametrize("seed", [[1, 1, 1, 0, 0], [1, 1, 1, 1, 1]], ids=["dependent rows", "more rows than n"])
def test_a_degenerate_warm_start_makes_the_finish_start_from_no_rows(seed):
    """Warm-start duals that hold rows active which cannot all be a working set (three rows
    through one point of which the third is the mean of the first two; or more rows than
    variables): the finish builds its working set from none instead of leaving the step to the
    iteration (a lift-limited vehicle's saturated rotor rows on both moves did this:
    docs/guide.md)."""
    n = 4
    e = np.eye(n)
    G = np.array([e[0], e[1], (e[0] + e[1]) / 2, e[2], -e[3]])
    H, b, c = np.eye(n), np.zeros(5), -np.array([1.0, 1.0, 1.0, 0.0])   # optimum at w = 0
    solver = gpad.Solver(H, G)
    solver.set_duals(np.array(seed, dtype=float))
    w, info = solver.solve(c, b)
    assert info.status == gpad.SOLVED and info.iterations == 0 and info.exact_finish_steps > 0, info
    assert np.allclose(w, 0.0, atol=1e-9)


def test_a_wrong_warm_start_is_refused_by_the_certificate_not_returned():
    """Duals that hold the wrong rows active (every row, none, four at random) seed the exact finish with a
    wrong working set: the result is still the QP's solution (the finish repairs the set or the
    iteration takes over; nothing uncertified comes back)."""
    rng = np.random.default_rng(5)
    for _ in range(40):
        H, c, G, b = paper_random_qp(8, rng)
        _, f_star = reference_solution(H, c, G, b)
        subset = np.zeros(len(G))
        subset[rng.choice(len(G), 4, replace=False)] = 1.0  # 4 rows, most of them wrong
        for seed in (np.full(len(G), 1.0), np.zeros(len(G)), subset):
            solver = gpad.Solver(H, G, max_iter=200_000)
            solver.set_duals(seed)
            w, info = solver.solve(c, b)
            violation, suboptimality = accuracy(H, c, G, b, w, f_star)
            assert info.status == gpad.SOLVED and violation <= 1e-3 and suboptimality <= 1e-3, (info, violation)


def test_a_long_solve_lets_other_python_threads_run():
    """The GIL is released during solve(): a Python thread keeps counting while one long solve
    runs (a solver that held the GIL would freeze it for the whole solve)."""
    rng = np.random.default_rng(21)
    H, c, G, b = paper_random_qp(60, rng)
    # tolerances it cannot meet: it runs its 40000 iterations (about 0.2 s here)
    solver = gpad.Solver(H, G, eps_g=1e-15, eps_v=1e-15, max_iter=40_000, warm_start=False)
    done, counted, during = threading.Event(), [0], []

    def solve():
        import time

        t0, before = time.perf_counter(), counted[0]
        solver.solve(c, b)
        during.append((counted[0] - before, time.perf_counter() - t0))   # counted while inside C
        done.set()

    worker = threading.Thread(target=solve)
    worker.start()
    while not done.is_set():
        counted[0] += 1
    worker.join()
    increments, seconds = during[0]
    assert seconds > 0.05, f"the solve took {seconds * 1e3:.1f} ms: too short to tell"
    assert increments > 10_000, (increments, seconds)
