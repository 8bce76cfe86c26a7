"""The QPs GPAD is tested and measured on (the paper's fig. 2 random QPs, QPs of a chosen
condition), their reference solutions and accuracy (no ROS; scripts/bench_solvers.py imports
them from here too)."""
from __future__ import annotations

import numpy as np
import quadprog


def paper_random_qp(n: int, rng: np.random.Generator):
    """The paper's fig. 2 generator (MATLAB snippet, transposes restored).

    H = R R' symmetrised + 0.1 I, c = 10 rand, G = [I + R1; -I - R2], b = rand + 0.1.
    """
    R = rng.random((n, n))
    H = R @ R.T
    H = (H + H.T) / 2 + 0.1 * np.eye(n)
    c = 10 * rng.random(n)
    G = np.vstack([np.eye(n) + rng.random((n, n)), -np.eye(n) - rng.random((n, n))])
    b = np.concatenate([rng.random(n), rng.random(n)]) + 0.1
    return H, c, G, b


def conditioned_qp(rng: np.random.Generator, cond: float, kind: str):
    """A random feasible QP (H, c, G, b) whose H has condition number ``cond``: ``kind`` "rotated"
    (eigenvalues log-spaced over [1, cond] in a random basis: truly ill-conditioned) or "scaled"
    (a well-conditioned H seen through badly scaled variables, D A D with D log-spaced over
    [1, sqrt(cond)]: what raw physical units do; G and the optimum scaled alike). 3..14 variables,
    n..4n rows; the unconstrained optimum lies outside the feasible set."""
    n = int(rng.integers(3, 15))
    m = int(rng.integers(n, 4 * n))
    if kind == "rotated":
        q = np.linalg.qr(rng.standard_normal((n, n)))[0]
        H = q @ np.diag(np.logspace(0, np.log10(cond), n)) @ q.T
        scale = np.ones(n)
    elif kind == "scaled":
        a = rng.standard_normal((n, n))
        a = a @ a.T + n * np.eye(n)
        scale = np.logspace(0, np.log10(cond) / 2, n)
        rng.shuffle(scale)
        H = scale[:, None] * a * scale[None, :]
    else:
        raise ValueError(f"kind must be 'rotated' or 'scaled', not {kind!r}")
    H = 0.5 * (H + H.T)
    x_feasible = rng.standard_normal(n) / scale
    G = rng.standard_normal((m, n)) / scale[None, :]
    b = G @ x_feasible + 0.5 * rng.random(m)
    c = -H @ (x_feasible + 3 * rng.standard_normal(n) / scale)
    return H, c, G, b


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
