"""QP generators shared by the GPAD tests, C reference data and benchmarks."""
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


def mpc_closed_loop_qps(constraint_horizon: int = 5, seconds: float = 6.0, case: str = "nominal",
                        shaping: str = "slew", every: int = 1):
    """(H, G, [(c, b), ...]) of the MPC QPs met in a closed loop on the nonlinear simulator
    (the nodes' own modules, in one process), logged at every ``every``-th step."""
    import math

    from sixton_core.reference_shaper import ReferenceShaper, ShaperSettings, as_state_reference
    from sixton_mpc.controller import MpcController, SolverSettings
    from sixton_mpc.formulation import MpcSettings
    from sixton_sim.simulator import Disturbances, Profile, SixtonSimulator
    from sixton_sim.vehicle import VehicleParams, default_params_path

    vehicle = VehicleParams.from_yaml(default_params_path())
    disturbances = {"nominal": Disturbances(),
                    "wind": Disturbances(wind_up_mps=Profile.from_points([0, 0, 2, 0, 4, 5], "wind")),
                    "battery": Disturbances(battery_voltage_v=Profile.from_points([0, 14, 2, 14, 4, 11.9], "b"))}[case]
    ctl = MpcController(vehicle, MpcSettings(constraint_horizon=constraint_horizon), SolverSettings())
    logged = []
    solve = ctl._gpad.solve

    def logging_solve(c, b):
        logged.append((c.copy(), b.copy()))
        return solve(c, b)

    ctl._gpad.solve = logging_solve
    sim = SixtonSimulator(vehicle, disturbances)
    shaper = ReferenceShaper(ShaperSettings(mode=shaping))
    shaper.reset([0.0, 0.0, 0.0, 0.1])
    target = np.array([math.pi / 12, -math.pi / 12, math.pi / 4, 5.0])
    for _ in range(round(seconds / 0.01)):
        value, rate = shaper.step(target, 0.01)
        sim.step(ctl.step(sim.measurement().mpc_state(), as_state_reference(value, rate)).mv)
    return ctl.qp.H, ctl.qp.G, logged[::every]
