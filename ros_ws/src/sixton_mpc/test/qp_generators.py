"""Reference solutions and accuracy of QPs for the GPAD tests (the QPs themselves: qp_data.py, beside it)."""
from __future__ import annotations

import numpy as np
import quadprog
from qp_data import conditioned_qp, mpc_closed_loop_qps, paper_random_qp  # noqa: F401  (the tests' QPs)


def reference_solution(H, c, G, b):
    """Exact solution (Goldfarb-Idnani active set, quadprog) and its objective."""
    w = quadprog.solve_qp(H, -c, -G.T, -b)[0]
    return w, 0.5 * w @ H @ w + c @ w


def accuracy(H, c, G, b, w, f_star):
    """(worst row violation relative to max(1,|b_i|), suboptimality relative to max(1,|f*|))."""
    w = np.asarray(w, dtype=float)
    violation = np.max((G @ w - b) / np.maximum(1.0, np.abs(b)))
    f = 0.5 * w @ H @ w + c @ w
    return max(violation, 0.0), (f - f_star) / max(1.0, abs(f_star))
