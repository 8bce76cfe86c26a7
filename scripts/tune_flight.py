#!/usr/bin/env python3
"""Tuning aid for the MPC's flight profile: a random search around a start point, each candidate
flown in process (sixton_orchestration/inprocess.py) on the five paper scenarios and the stress
scenarios, and scored on issue #13's targets (scripts/bench_flight.py's target_misses), GPAD's
worst-step iterations and the longest command delay the nominal flight survives.

How the flight profile's weights and limits were found (see docs/guide.md "MPC profiles"): the
last round from the shipped profile with `--seed 41` (60 candidates), then `--seed 43` (40) around
its best. Not a benchmark: it prints candidates, best first, and writes them as JSON lines;
a chosen candidate goes into sixton_mpc/controller.py by hand, with its reasons, and then every
MPC benchmark is re-run.

  scripts/tune_flight.py --candidates 100 [--start '{"control_horizon": 2}'] [--seed 1]
                         [--delay-weight 1.0] [--out runs/tune.jsonl]
"""
from __future__ import annotations

import argparse
import functools
import json
import random
import sys
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sixton_bench import flight as bench_flight
from sixton_core import jsonio

STRESS = ("envelope_tilt", "envelope_climb", "envelope_battery", "envelope_descent", "envelope_yaw")
ITERATION_ALLOWANCE = 80        # GPAD's worst step: no penalty up to this many iterations
_PID: dict = {}                 # per worker: the PID's and the paper profile's metrics per case


@functools.cache
def _vehicle(motor_lag_scale: float = 1.0):
    from sixton_core.vehicle import VehicleParams, default_params_path

    return VehicleParams.from_yaml(default_params_path()).perturbed(motor_lag_scale=motor_lag_scale)


def _init() -> None:
    vehicle = _vehicle()
    for case in bench_flight.PAPER_CASES:
        _PID[case] = (bench_flight.fly(case, "pid", vehicle=vehicle),
                      bench_flight.fly(case, "mpc", {"profile": "paper"}, vehicle=vehicle))


def holds_envelope(metrics: dict) -> bool:
    """A stress flight as bench_flight reports it: no ground contact, no time beyond the tilt
    limit's tolerance, no hard-limit violation."""
    e = metrics["envelope"]
    return (e["ground_contacts"] == 0 and e["time_beyond_limit_tolerance_s"] == 0
            and metrics["hard_limit_violation"] == 0)


def evaluate(args: tuple[dict, float]) -> dict:
    overrides, delay_weight = args
    vehicle, score, misses, worst_iterations = _vehicle(), 0.0, [], 0.0
    try:
        for case in bench_flight.PAPER_CASES:
            flight = bench_flight.fly(case, "mpc", overrides, vehicle=vehicle)
            pid, paper = _PID[case]
            worst_iterations = max(worst_iterations, flight["iterations_max"])
            for ch in bench_flight.CHANNELS:
                f, p = flight["channels"][ch], pid["channels"][ch]
                score += max(0.0, f["overshoot_pct"] - 4.0) / 5
                score += sum(max(0.0, f[k] / p[k] - 0.99) for k in ("settling_time_s", "iae"))
            misses += [f"{case} {m['channel']} {m['metric']} {m['value']:.3f} > {m['bound']:.3f}"
                       for m in bench_flight.target_misses(case, flight, pid, paper)]
        for case in STRESS:
            m = bench_flight.fly(case, "mpc", overrides, vehicle=vehicle)
            worst_iterations = max(worst_iterations, m["iterations_max"])
            if not holds_envelope(m):
                misses.append(f"{case}: ground, tilt limit or hard limit")
        delay = bench_flight.longest_delay(overrides) if delay_weight > 0 else 0
    except Exception as exc:  # a candidate the schema refuses or that fails: reported, not fatal
        return {"overrides": overrides, "error": str(exc)}
    score += 0.02 * max(0.0, worst_iterations - ITERATION_ALLOWANCE) + delay_weight * (max(bench_flight.DELAYS) - delay)
    return {"overrides": overrides, "misses": misses, "score": score + len(misses),
            "worst_iterations": worst_iterations, "longest_delay_periods": delay}


def mutate(start: dict, rng: random.Random) -> dict:
    """start with one to three of its tuning knobs moved."""
    from sixton_mpc.parameters import defaults

    o = {**defaults("flight"), **json.loads(json.dumps(start))}
    out = dict(start)
    for _ in range(rng.choice([1, 2, 3])):
        knob = rng.choice(["state_weights", "state_weights", "input_rate_weight", "yaw_reference_limits",
                           "yaw_reference_lead_rad", "tilt_reference_lead_s", "acceleration_limits",
                           "move_block_steps", "lag_compensation_steps"])
        if knob == "state_weights":
            w = list(out.get(knob, o[knob]))
            i = rng.randrange(8)
            w[i] = round(w[i] * rng.choice([0.7, 0.85, 1.2, 1.4]), 3)
            out[knob] = w
        elif knob == "input_rate_weight":
            out[knob] = round(out.get(knob, o[knob]) * rng.choice([0.7, 1.4]), 3)
        elif knob == "yaw_reference_limits":
            out[knob] = [round(v * rng.choice([0.85, 1.0, 1.2]), 3) for v in out.get(knob, o[knob])]
        elif knob == "yaw_reference_lead_rad":
            out[knob] = rng.choice([0.05, 0.08, 0.1, 0.15, 0.2])
        elif knob == "tilt_reference_lead_s":
            out[knob] = rng.choice([0.0, 0.03, 0.05, 0.07, 0.09])
        elif knob == "acceleration_limits":
            # yaw: the rotors give at most 1.65 / 2.23 rad/s^2 (condense refuses a limit that cannot bind)
            out[knob] = [0.0, 0.0, rng.choice([0.0, 1.0, 1.2, 1.4]), rng.choice([2.5, 3.0, 3.5, 4.0])]
        elif knob == "lag_compensation_steps":
            out[knob] = rng.choice([0, 1, 2, 3])
        else:
            out[knob] = rng.choice([4, 6, 8, 10, 12])
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--candidates", type=int, default=100)
    parser.add_argument("--start", default="{}", help="MPC parameters to start from, JSON (default: the profile)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--delay-weight", type=float, default=1.0, help="score per period of delay margin lost")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("runs") / "tune.jsonl")
    args = parser.parse_args()
    try:
        start = json.loads(args.start)
    except json.JSONDecodeError as exc:
        parser.error(f"--start is not JSON: {exc}")
    if not isinstance(start, dict):
        parser.error("--start must be a JSON object of MPC parameters")
    rng = random.Random(args.seed)
    candidates = [start] + [mutate(start, rng) for _ in range(args.candidates - 1)]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    results, started = [], time.monotonic()
    with Pool(args.workers, initializer=_init) as pool, args.out.open("w") as out:
        jobs = pool.imap_unordered(evaluate, [(c, args.delay_weight) for c in candidates])
        for k, result in enumerate(jobs, 1):
            results.append(result)
            out.write(jsonio.dumps(result) + "\n")
            out.flush()
            elapsed = time.monotonic() - started
            print(f"[tune] {k}/{len(candidates)} candidates, {elapsed:.0f} s, ETA "
                  f"{elapsed / k * (len(candidates) - k):.0f} s", flush=True)
    ranked = sorted((r for r in results if "error" not in r), key=lambda r: r["score"])
    for r in ranked[:10]:
        print(f"score {r['score']:.3f}  misses {len(r['misses'])}  worst step {r['worst_iterations']:.0f} its  "
              f"delay {r['longest_delay_periods']}  {json.dumps(r['overrides'])}")
        for m in r["misses"][:4]:
            print(f"    {m}")
    errors = [r for r in results if "error" in r]
    if errors:
        print(f"{len(errors)} candidates refused or failed, e.g. {errors[0]['error']}")
    print(f"wrote {args.out}")
    return 0 if ranked else 1


if __name__ == "__main__":
    np.seterr(all="ignore")
    sys.exit(main())
