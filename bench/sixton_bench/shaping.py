#!/usr/bin/env python3
"""Benchmark: GPAD iterations on the paper's nominal scenario with and without reference shaping
(the paper: worst case 340 iterations without, 42 with; N = 20, Ncy = 5).

Closed loop in one process (the same modules the nodes run: nonlinear simulator, MPC with the C
GPAD, reference shaper), so the numbers are the solver's, not the transport's. Prints a table
and writes bench_out/shaping_iterations.png.

  scripts/bench_shaping.py [--duration 15] [--input-rate-weights 0 1 2]
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from sixton_core.paper import EQ7_SETPOINT
from sixton_core.vehicle import VehicleParams, default_params_path

from sixton_bench import harness

EQ7 = np.array(EQ7_SETPOINT)  # roll, pitch, yaw, altitude
# closed_loop: the in-process loop of sixton_mpc's tests (test data, sixton_mpc/test/qp_data.py)
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "ros_ws" / "src" / "sixton_mpc" / "test"))


def fly(vehicle, shaping: str, input_rate_weight: float, duration_s: float, cold: bool, profile: str = "paper"):
    from qp_data import closed_loop
    from sixton_mpc.parameters import build_controller

    # the paper's GPAD: no exact finish, whose steady steps take no iteration at all
    ctl = build_controller(vehicle, {"profile": profile, "input_rate_weight": input_rate_weight,
                                     "warm_start": not cold, "max_iter": 20000, "exact_finish": False})
    _, results = closed_loop(ctl, vehicle, duration_s, EQ7, shaping=shaping)
    return np.array([r.iterations for r in results]), np.array([r.solver_status for r in results])


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--duration", type=float, default=15.0, help="seconds of flight per case")
    parser.add_argument("--input-rate-weights", type=float, nargs="*", default=[0.0, 1.0, 2.0])
    parser.add_argument("--profile", default="paper", choices=("paper", "flight"),
                        help="the MPC profile flown (the paper's claim is about its own formulation)")
    args = parser.parse_args()
    vehicle = VehicleParams.from_yaml(default_params_path())
    rows, traces = [], {}
    print(f"{'shaping':>8} {'w_du':>5} {'start':>5} | {'median':>6} {'p99':>6} {'max':>6} | not solved")
    for w_du in args.input_rate_weights:
        for shaping in ("off", "slew", "second_order"):
            for cold in (True, False):
                its, st = fly(vehicle, shaping, w_du, args.duration, cold, args.profile)
                start = "cold" if cold else "warm"
                rows.append((shaping, w_du, start, np.median(its), np.percentile(its, 99), its.max(),
                             int(np.sum(st != 1))))
                traces[(shaping, w_du, start)] = its
                print(f"{shaping:>8} {w_du:5.1f} {start:>5} | {np.median(its):6.0f} {np.percentile(its, 99):6.0f} "
                      f"{its.max():6d} | {int(np.sum(st != 1))}", flush=True)
    out = Path(args.out)
    out.mkdir(exist_ok=True)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 5))
    w0 = args.input_rate_weights[0]
    for shaping in ("off", "slew", "second_order"):
        its = traces[(shaping, w0, "cold")]
        ax.plot(np.arange(len(its)) * 0.01, its, lw=0.8, label=f"{shaping} (cold, w_du={w0})")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("GPAD iterations")
    ax.set_yscale("log")
    ax.legend()
    ax.grid(alpha=0.3)
    ax.set_title("GPAD iterations, nominal scenario, N = 20, Ncy = 5 (paper: 340 without shaping, 42 with)")
    fig.tight_layout()
    fig.savefig(out / "shaping_iterations.png", dpi=90)
    keys = ("shaping", "input_rate_weight", "start", "median", "p99", "max", "not_solved")
    payload = {"profile": args.profile, "duration_s": args.duration,
               "rows": [dict(zip(keys, (r[0], r[1], r[2], float(r[3]), float(r[4]), int(r[5]), r[6]), strict=True))
                        for r in rows]}
    harness.write_json(out / "shaping.json", payload)
    print(f"plot: {out / 'shaping_iterations.png'}; table: {out / 'shaping.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
