"""The MPC's QPs GPAD is measured and tested on (no ROS): the QPs met in a closed loop on the
nonlinear simulator (GPAD's own random QPs: sixton_gpad/test/qp_generators.py).

Test data, not product: it lives beside the package's tests (their conftest puts this folder on
the path) and the benchmarks that measure on the same QPs (scripts/bench_solvers.py,
scripts/bench_shaping.py) import it from here."""
from __future__ import annotations

import numpy as np


def closed_loop(controller, vehicle, seconds: float, target=None, disturbances=None, shaping: str = "slew"):
    """The controller flying the nonlinear simulator from the ground for ``seconds``, towards
    ``target`` = (roll, pitch, yaw, altitude) [rad, m] (default: eq. 7) through the reference
    shaper (``shaping``: its mode; "off" passes the target through); every period as the ROS
    graph orders it (state, reference, command). Returns (states (n, 8), [ControlResult, ...])."""
    from sixton_core.paper import EQ7_SETPOINT
    from sixton_core.reference_shaper import ReferenceShaper, ShaperSettings, as_state_reference
    from sixton_sim.simulator import SixtonSimulator

    sim = SixtonSimulator(vehicle, disturbances)
    shaper = ReferenceShaper(ShaperSettings(mode=shaping))
    first = sim.measurement()
    shaper.reset([first.roll, first.pitch, first.yaw, first.altitude])
    goal = np.array(EQ7_SETPOINT if target is None else target, dtype=float)
    states, results = [], []
    for _ in range(round(seconds / sim.period_s)):
        m = sim.measurement()
        value, rate = shaper.step(goal, sim.period_s)
        result = controller.step(m.mpc_state(), as_state_reference(value, rate), battery_voltage_v=m.battery_voltage_v)
        states.append(m.mpc_state())
        results.append(result)
        sim.step(result.mv)
    return np.array(states), results


def paper_disturbances(case: str):
    """The paper's disturbances, compressed for short loops: a 5 m/s gust or the 14 -> 11.9 V drop
    between 2 s and 4 s ("nominal": none)."""
    from sixton_sim.simulator import Disturbances, Profile

    return {"nominal": Disturbances(),
            "wind": Disturbances(wind_up_mps=Profile.from_points([0, 0, 2, 0, 4, 5], "wind")),
            "battery": Disturbances(battery_voltage_v=Profile.from_points([0, 14, 2, 14, 4, 11.9], "b"))}[case]


def in_raw_units(H, G, steps, mv_trim, mv_half_range):
    """MPC QPs (H, G, [(c, b), ...]) with the rotor inputs in the paper's raw (RPS)^2 instead of
    normalised: u = (mv - trim) / half_range for the first len(trim) variables, the slacks kept.
    The same problems; cond(H) about 1e9 instead of about 1e3."""
    n, k = H.shape[0], len(mv_trim)
    s, o = np.ones(n), np.zeros(n)
    s[:k], o[:k] = 1 / np.asarray(mv_half_range), -np.asarray(mv_trim) / np.asarray(mv_half_range)
    return ((s[:, None] * H) * s[None, :], G * s[None, :],
            [(s * (H @ o + c), b - G @ o) for c, b in steps])


def mpc_closed_loop_qps(constraint_horizon: int = 5, seconds: float = 6.0, case: str = "nominal",
                        shaping: str = "slew", every: int = 1, raw_units: bool = False):
    """(H, G, [(c, b), ...]) of the paper profile's QPs met in a closed loop (``closed_loop``),
    logged at every ``every``-th step; ``raw_units``: the rotor inputs in (RPS)^2 (in_raw_units)."""
    from sixton_core.vehicle import VehicleParams, default_params_path
    from sixton_mpc.controller import MpcController
    from sixton_mpc.design import SolverSettings
    from sixton_mpc.formulation import MpcSettings

    vehicle = VehicleParams.from_yaml(default_params_path())
    ctl = MpcController(vehicle, MpcSettings(constraint_horizon=constraint_horizon), SolverSettings())
    logged = []
    ctl.on_solve = lambda c, b, w, info: logged.append((c.copy(), b.copy()))
    closed_loop(ctl, vehicle, seconds, disturbances=paper_disturbances(case), shaping=shaping)
    if raw_units:
        return in_raw_units(ctl.qp.H, ctl.qp.G, logged[::every], ctl.model.mv_trim, ctl.model.mv_half_range)
    return ctl.qp.H, ctl.qp.G, logged[::every]
