"""Benchmark: the 10-minute real-time soak (MPC): RSS growth per node against --rss-bound-mb, misses
against the real-time benchmark's rate; scripts/bench_realtime.py --soak. Output:
bench_out/realtime/soak.json."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from sixton_orchestration.runner import Scheduling

from sixton_bench import harness
from sixton_bench.realtime_common import (
    LEVER_COLUMNS,
    beside_columns,
    fly,
    judge,
    latency_split,
    main_of,
    plot_realtime,
    print_table,
    probe_floor,
    realtime_rows,
    worse_floor,
)


def soak_scheduling(args) -> tuple[Scheduling, dict]:
    """The soak's scheduling and MPC parameters from the command line (the levers to hold)."""
    scheduling = Scheduling(fifo_priority=args.fifo_priority, pin=args.pin_cpus,
                            logging_wake_period_s=args.logging_wake_period)
    return scheduling, {}


def bench_soak(args, out_dir: Path) -> int:
    """One long real-time flight (recorder and Rerun on) with the levers given, the floor probed
    before and after: the levers' columns and the targets' verdict, and each node's RSS growth."""
    duration = args.soak_duration
    scheduling, mpc = soak_scheduling(args)
    before = probe_floor(args.floor_duration)
    print(f"[bench] soak: real time, nominal, mpc, {duration:.0f} s (recorder + Rerun on; {vars(scheduling)}, "
          f"MPC {mpc or 'as the node defaults'})", flush=True)
    _, _, timing, procs, data, beside = fly("nominal_mpc", "mpc", "realtime", duration, out_dir, rerun=True,
                                            scheduling=scheduling, mpc=mpc)
    after = probe_floor(args.floor_duration)
    row = {**realtime_rows("mpc", timing, procs), **latency_split(timing, data), **beside_columns(beside)}
    floor = worse_floor(before, after)
    verdict = judge(row, row["floor_beside_rate_pct"])
    print_table(f"Soak, {duration:.0f} s, MPC, 100 Hz, recorder and Rerun on", [row], LEVER_COLUMNS)
    print(f"  targets (misses as the floor's, latency p99 < 2 ms, max < 5 ms): {verdict}")
    print(f"  floor (bare loop) before: {before['deadline_misses']} of {before['steps']} ticks late by a period; "
          f"after: {after['deadline_misses']} of {after['steps']}")
    failed = False
    growths = {}
    print(f"\nSoak, {duration:.0f} s: RSS growth per node = median RSS of the last minute - median of the "
          f"second minute (bound {args.rss_bound_mb:.0f} MB)")
    for label, samples in sorted(procs.items()):
        t, rss = samples[:, 0], samples[:, 2]
        early, late = rss[(t > 60) & (t < 120)], rss[t > t[-1] - 60]
        growth = float(np.median(late) - np.median(early)) if early.size and late.size else float("nan")
        ok = growth <= args.rss_bound_mb
        growths[label] = growth
        failed |= not ok
        print(f"  {label:13s} RSS {np.median(early):7.1f} -> {np.median(late):7.1f} MB  growth {growth:+6.1f} MB  "
              f"{'ok' if ok else 'OVER BOUND'}")
    floor_rate = floor["miss_rate_pct"]
    benchmark = out_dir / "realtime.json"
    if benchmark.exists():
        recorded = json.loads(benchmark.read_text())
        runs = {r["controller"]: r for r in recorded["runs"]}
        if "mpc" in runs and None in (runs["mpc"].get("miss_rate_pct"), recorded["floor"].get("miss_rate_pct")):
            print(f"  ({benchmark} holds no miss rate (null) to compare misses with)")
        elif "mpc" in runs:
            # the benchmark's figure, plus how much the machine's own floor moved between the two
            then = recorded["floor"]["miss_rate_pct"]
            allowed = runs["mpc"]["miss_rate_pct"] + abs(floor_rate - then)
            ok = row["miss_rate_pct"] <= allowed
            failed |= not ok
            print(f"  against the real-time benchmark ({benchmark}): "
                  f"its MPC missed {runs['mpc']['miss_rate_pct']:.2f} % "
                  f"(floor then {then:.2f} %), allowed here {allowed:.2f} %: "
                  f"{'ok' if ok else 'MORE MISSES THAN THE BENCHMARK'}")
    else:
        print(f"  (no {benchmark}: run the real-time benchmark first to compare misses with its figure)")
    harness.write_json(out_dir / "soak.json", {
        "floor": floor, "floor_before": before, "floor_after": after, "scheduling": vars(scheduling), "mpc": mpc,
        "run": row, "targets": verdict, "rss_growth_mb": growths, "rss_bound_mb": args.rss_bound_mb,
        "failed": failed})
    print(f"plot: {plot_realtime({'mpc': (timing, procs)}, out_dir)}")
    return 1 if failed else 0


def main() -> int:
    return main_of(bench_soak, __doc__)


if __name__ == "__main__":
    sys.exit(main())
