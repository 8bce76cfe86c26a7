"""The QPs GPAD is measured and tested on (no ROS): the paper's fig. 2 random QPs and the MPC's
QPs met in a closed loop on the nonlinear simulator."""
from __future__ import annotations

import numpy as np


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


def mpc_closed_loop_qps(constraint_horizon: int = 5, seconds: float = 6.0, case: str = "nominal",
                        shaping: str = "slew", every: int = 1):
    """(H, G, [(c, b), ...]) of the MPC QPs met in a closed loop on the nonlinear simulator
    (the nodes' own modules, in one process), logged at every ``every``-th step."""
    from sixton_core.paper import EQ7_SETPOINT
    from sixton_core.reference_shaper import ReferenceShaper, ShaperSettings, as_state_reference
    from sixton_sim.simulator import Disturbances, Profile, SixtonSimulator
    from sixton_sim.vehicle import VehicleParams, default_params_path

    from sixton_mpc.controller import MpcController, SolverSettings
    from sixton_mpc.formulation import MpcSettings

    vehicle = VehicleParams.from_yaml(default_params_path())
    disturbances = {"nominal": Disturbances(),
                    "wind": Disturbances(wind_up_mps=Profile.from_points([0, 0, 2, 0, 4, 5], "wind")),
                    "battery": Disturbances(battery_voltage_v=Profile.from_points([0, 14, 2, 14, 4, 11.9], "b"))}[case]
    ctl = MpcController(vehicle, MpcSettings(constraint_horizon=constraint_horizon), SolverSettings())
    logged = []
    ctl.on_solve = lambda c, b, w, info: logged.append((c.copy(), b.copy()))
    sim = SixtonSimulator(vehicle, disturbances)
    shaper = ReferenceShaper(ShaperSettings(mode=shaping))
    shaper.reset([0.0, 0.0, 0.0, 0.1])
    target = np.array(EQ7_SETPOINT)
    for _ in range(round(seconds / 0.01)):
        value, rate = shaper.step(target, 0.01)
        sim.step(ctl.step(sim.measurement().mpc_state(), as_state_reference(value, rate)).mv)
    return ctl.qp.H, ctl.qp.G, logged[::every]
