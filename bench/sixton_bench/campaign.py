#!/usr/bin/env python3
"""Benchmark: campaign throughput and the shipped campaigns' success tables (issue #15).

1. Step cost in process (sixton_orchestration/inprocess.py, one core): a 30 s nominal flight per
   controller, each step's wall time split into simulator (step + measurement), shaper,
   controller (of which the solve) and the loop's own bookkeeping; the speed as x real time per
   core, with and without building the control law (a campaign builds one per run).
2. The shipped campaigns (sixton_orchestration/campaigns/: robustness, delay_sweep, envelope, maneuvers) at
   --count runs per controller on --workers processes: wall time, flights per second, success per
   controller with its 95 % Wilson interval and why the failed runs failed. A campaign with a
   holdout_seed (maneuvers) is flown on its seed and on its holdout_seed (--seeds): the figures a
   setting may be chosen on, and those it is judged on.

  scripts/bench_campaign.py                          # all of it (~40 min on 2 cores without maneuvers)
  scripts/bench_campaign.py --only steps             # the step cost (~10 s)
  scripts/bench_campaign.py --campaigns robustness --count 200
  scripts/bench_campaign.py --only campaigns --campaigns maneuvers      # both seeds

Output: bench_out/campaigns.json (scripts/results.py makes its section of docs/results.md), and
each campaign's table, summary and plots in bench_out/campaigns/<name>/ (the held-out seed's in
bench_out/campaigns/<name>_holdout/). Run in the environment of scripts/env.sh.
"""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from sixton_orchestration import campaign as campaigns
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

from sixton_bench import harness

REPO = harness.REPO
PHASES = ("simulator", "shaper", "controller", "solve", "loop")


def step_cost(controller: str, repeats: int = 3, overrides: dict | None = None, label: str | None = None) -> dict:
    """Per-step wall time by phase [us] of a 30 s nominal flight (the fastest of ``repeats``);
    ``overrides``: law parameters (e.g. the MPC's precision: float)."""
    sc = scenarios.load(f"nominal_{controller}").with_overrides(duration_s=30.0)
    best = None
    for _ in range(repeats):
        started = time.perf_counter()
        from sixton_core.vehicle import VehicleParams, default_params_path

        vehicle = VehicleParams.from_yaml(default_params_path())
        law = inprocess.build_law(sc, vehicle, overrides)
        built = time.perf_counter()
        timings: dict[str, float] = {}
        inprocess.fly(sc, vehicle=vehicle, law=law, timings=timings)
        done = time.perf_counter()
        row = {"controller": label or controller, "flight_s": sc.duration_s, "steps": timings["steps"],
               "build_s": built - started, "fly_s": done - built}
        if best is None or row["fly_s"] < best["fly_s"]:
            best = {**row, **{f"{k}_us": 1e6 * timings[k] / timings["steps"] for k in PHASES}}
    best["x_real_time_flying"] = best["flight_s"] / best["fly_s"]
    best["x_real_time_with_build"] = best["flight_s"] / (best["fly_s"] + best["build_s"])
    best["step_us"] = 1e6 * best["fly_s"] / best["steps"]
    return best


def failure_reasons(results: Path) -> dict:
    """Per controller: how many runs failed on each criterion of the verdict (a run can fail on
    several) and how many raised."""
    import pyarrow.parquet as pq

    t = pq.read_table(results).to_pydict()
    out = {}
    for controller in sorted(set(t["controller"])):
        rows = [i for i, c in enumerate(t["controller"]) if c == controller]
        out[controller] = {
            "ground_contact": sum(1 for i in rows if t["no_ground_contact"][i] is False),
            "tilt_limit_exceeded": sum(1 for i in rows if t["tilt_limit_held"][i] is False),
            "not_settled": sum(1 for i in rows if t["settled"][i] is False),
            "errors": sum(1 for i in rows if t["error"][i]),
        }
    return out


SEEDS = ("both", "seed", "holdout")


def law_commit() -> str:
    """The commit whose laws a campaign flies (git HEAD, "-dirty" with changes under ros_ws/src):
    results.py says which campaigns an earlier law flew."""
    def git(*args):
        return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True).stdout.strip()

    head = git("rev-parse", "--short", "HEAD") or "unknown"
    return head + ("-dirty" if git("status", "--porcelain", "--", "ros_ws/src") else "")


def fly_campaign(name: str, holdout: bool, count: int | None, workers: int, out_dir: Path) -> dict:
    """One campaign on one of its seeds: its entry of campaigns.json."""
    camp = campaigns.load(name)
    camp = camp.holdout() if holdout else camp
    n = count or camp.count
    out = out_dir / (name + ("_holdout" if holdout else ""))
    if out.exists():
        shutil.rmtree(out)
    print(f"[bench] campaign {name} ({camp.flown} {camp.seed}): {n} runs x {len(camp.controllers)} controllers, "
          f"{workers} workers", flush=True)
    started = time.monotonic()
    table = campaigns.run_campaign(name, out, workers=workers, count=n, holdout=holdout,
                                   progress=lambda line: print(line, flush=True))
    wall = time.monotonic() - started
    document = campaigns.summary_document(camp, table)
    summary = document["controllers"]
    harness.write_json(out / "summary.json", document)
    campaigns.plot_summary(table, out)
    flights = sum(s["runs"] for s in summary.values())
    flight_s = camp.duration_s or camp.scenarios[0].duration_s
    entry = {"description": camp.description, "flown": camp.flown, "seed": camp.seed, "count": n, "workers": workers,
             "law_commit": law_commit(),
             "flight_s": flight_s, "wall_s": wall, "flights": flights, "flights_per_s": flights / wall,
             "x_real_time_per_core": flights * flight_s / wall / workers,
             "summary": summary, "failures": failure_reasons(table),
             "table": str(table.relative_to(REPO)) if table.is_relative_to(REPO) else str(table)}
    print(f"[bench] {name} ({camp.flown}): {flights} flights in {wall:.0f} s ({flights / wall:.1f} flights/s)",
          flush=True)
    for controller, s in summary.items():
        lo, hi = s["wilson95"]
        print(f"    {controller}: {s['successes']}/{s['runs']} = {100 * s['success_rate']:.1f} % "
              f"[{100 * lo:.1f}, {100 * hi:.1f}]  failures {entry['failures'][controller]}", flush=True)
        if "maneuvers" in s:
            print(f"    {controller}: {campaigns.maneuver_words(s['maneuvers'])}", flush=True)
    return entry


def run_campaigns(names: list[str], count: int | None, workers: int, out_dir: Path, seeds: str = "both",
                  previous: dict | None = None) -> dict:
    """Each campaign's entry: flown on its seed, and (a campaign with a holdout_seed, ``seeds``
    both or holdout) on its holdout_seed, under the entry's "holdout" key; ``previous``: the
    entries already in campaigns.json (a holdout-only run keeps the seed's, and the other way)."""
    results = {}
    for name in names:
        camp = campaigns.load(name)
        old = (previous or {}).get(name, {})
        entry = fly_campaign(name, False, count, workers, out_dir) if seeds in ("both", "seed") else dict(old)
        if camp.holdout_seed is not None:
            if seeds in ("both", "holdout"):
                entry["holdout"] = fly_campaign(name, True, count, workers, out_dir)
            elif "holdout" in old:
                entry["holdout"] = old["holdout"]
        elif seeds == "holdout":
            print(f"[bench] {name}: no holdout_seed, skipped", flush=True)
            continue
        results[name] = entry
    return results


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--only", choices=["steps", "campaigns"], help="one part only")
    parser.add_argument("--campaigns", nargs="+", default=["robustness", "delay_sweep", "envelope", "maneuvers"])
    parser.add_argument("--seeds", choices=SEEDS, default="both",
                        help="a campaign with a holdout_seed: fly both seeds, or only one of them")
    parser.add_argument("--count", type=int, help="runs per controller (default: each campaign's count)")
    parser.add_argument("--workers", type=int, default=2, help="processes flying in parallel")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "campaigns.json"
    report = json.loads(path.read_text()) if path.is_file() else {}
    if args.only in (None, "steps"):
        rows = [step_cost("mpc"), step_cost("pid")]
        print("\nIn process, 30 s nominal, one core (the fastest of 3). Per step [us]:")
        print(f"{'ctl':>4} | {'step':>6} | {'sim':>6} {'shaper':>6} {'ctl':>6} {'(solve)':>7} {'loop':>6} | "
              f"{'x real time':>11} | {'with build':>10} | build [s]")
        for r in rows:
            print(f"{r['controller'][:4]:>4} | {r['step_us']:6.1f} | {r['simulator_us']:6.1f} {r['shaper_us']:6.1f} "
                  f"{r['controller_us']:6.1f} {r['solve_us']:7.1f} {r['loop_us']:6.1f} | "
                  f"{r['x_real_time_flying']:11.1f} | {r['x_real_time_with_build']:10.1f} | {r['build_s']:.3f}")
        report["steps"] = rows
    if args.only in (None, "campaigns"):
        try:
            report["campaigns"] = {**report.get("campaigns", {}),
                                   **run_campaigns(args.campaigns, args.count, args.workers, args.out / "campaigns",
                                                   args.seeds, report.get("campaigns", {}))}
        except KeyboardInterrupt:
            print("bench_campaign: interrupted; the finished campaigns are kept", file=sys.stderr)
            harness.write_json(path, report)
            return 130
    harness.write_json(path, report)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    np.seterr(all="ignore")
    raise SystemExit(main())
