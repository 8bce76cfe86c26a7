#!/usr/bin/env python3
"""Benchmark: the closed loop across processes, measured (issue #8). Prints tables, writes plots.

Real time (default 60 s per controller, MPC and PID, the recorder and the live Rerun bridge
saving an .rrd on): the simulator's period and its jitter, the latency from a state's
publication to the arrival of its command at the simulator, deadline misses (a step taken before
the command answering the previous state arrived), per-node CPU [% of one core] and RSS [MB].
Lockstep (30 s nominal, MPC and PID): wall time, the loop's speed, and where a step's time goes
(simulator step + publish, controller callback, solve, the rest: DDS and scheduling).
Soak (--soak: 10 min real time, MPC): RSS growth per node against --rss-bound-mb, and misses
against the real-time benchmark's rate (its realtime.json, if it ran before).
Failsafe (--failsafe: MPC): how soon a controller fails safe once its states stop. The simulator
(real time) is stopped (SIGSTOP) --failsafe-stops times per pair of processes, --failsafe-rounds
pairs: the wall time from the stop to the first failsafe status heard, and the state gap the
failsafe reports (the node's stale_timeout_s is 30 ms: 3 periods; tests/test_mpc_node.py asserts
it never comes before that, this says how soon after it does).
Machine floor (before the real-time runs and the soak, --floor-duration s): a bare 100 Hz loop
sleeping to absolute deadlines, nothing of ours running: how late this machine wakes a process.
On a VM the host's preemption shows here; the stack's misses cannot go below it. A sleeping
loop is rarely runnable when the host preempts its vCPU, so it under-counts what a busy stack
meets: the probe beside each run also reads the kernel's steal time per CPU (/proc/stat) at
every tick, and each run reports the host's steal on the control path's CPU(s) as a share of
their runnable time, the share of ticks with steal, and how many misses had steal within 20 ms
before or 10 ms after ("at steal").

The simulator writes its per-step wall timings (parameter timing_log_file); the controller's
compute and solve times come from the recorded ControllerStatus; CPU/RSS from psutil.

  scripts/bench_realtime.py                      # real time 60 s x 2 + lockstep 30 s x 2 (~4 min)
  scripts/bench_realtime.py --only lockstep
  scripts/bench_realtime.py --soak               # 10 min, MPC
  scripts/bench_realtime.py --failsafe           # ~2 min, MPC
  scripts/bench_realtime.py --levers --duration 40   # the levers of scheduling, one after the other
Run in the environment of scripts/env.sh. Output: bench_out/realtime/.
"""
from __future__ import annotations

import sys
from pathlib import Path

from sixton_bench import harness
from sixton_bench.failsafe import bench_failsafe
from sixton_bench.levers import bench_levers
from sixton_bench.lockstep import bench_lockstep
from sixton_bench.realtime_common import (
    beside_columns,
    fly,
    guarded,
    parsed,
    plot_realtime,
    print_table,
    probe_floor,
    realtime_parser,
    realtime_rows,
)
from sixton_bench.soak import bench_soak


def bench_realtime(args, out_dir: Path) -> None:
    floor = probe_floor(args.floor_duration)
    rows, plots = [], {}
    for controller in args.controllers:
        print(f"[bench] real time, nominal, {controller}, {args.duration:.0f} s (recorder + Rerun on)", flush=True)
        _, _, timing, procs, _, beside = fly(f"nominal_{controller}", controller, "realtime", args.duration,
                                             out_dir, rerun=True)
        rows.append({**realtime_rows(controller, timing, procs), **beside_columns(beside)})
        plots[controller] = (timing, procs)
    print_table("Real time, 100 Hz (targets: 0 deadline misses, latency p99 < 2 ms, controller CPU < 25 %)", rows, [
        ("controller", "ctl", "s"), ("steps", "steps", "d"), ("period_p50_ms", "T p50 ms", ".2f"),
        ("period_p99_ms", "T p99 ms", ".2f"), ("period_max_ms", "T max ms", ".1f"),
        ("jitter_p99_ms", "jit p99 ms", ".2f"), ("latency_p50_ms", "lat p50 ms", ".2f"),
        ("latency_p99_ms", "lat p99 ms", ".2f"), ("latency_max_ms", "lat max ms", ".1f"),
        ("deadline_misses", "misses", "d"), ("miss_rate_pct", "miss %", ".2f"),
        ("floor_beside_misses", "floor miss", "d"), ("misses_at_floor_stalls", "at stalls", "d"),
        ("control_steal_pct", "steal %", ".1f"), ("misses_at_steal", "at steal", "d")])
    print(f"  (the bare loop, for comparison: a period or more late {floor['deadline_misses']} of {floor['steps']} "
          f"ticks, {floor['miss_rate_pct']:.2f} %; "
          f"period p99 {floor['period_p99_ms']:.2f} ms)")
    harness.write_json(out_dir / "realtime.json", {"floor": floor, "runs": rows})
    print_table("CPU [% of one core, mean] and RSS [MB, max] per node", rows, [
        ("controller", "ctl", "s"), ("cpu_sim", "sim %", ".1f"), ("cpu_controller", "ctl %", ".1f"),
        ("cpu_shaper", "shaper %", ".1f"), ("cpu_recorder", "rec %", ".1f"), ("cpu_rerun_bridge", "rerun %", ".1f"),
        ("rss_sim", "sim MB", ".0f"), ("rss_controller", "ctl MB", ".0f"), ("rss_shaper", "shaper MB", ".0f"),
        ("rss_recorder", "rec MB", ".0f"), ("rss_rerun_bridge", "rerun MB", ".0f")])
    print(f"plot: {plot_realtime(plots, out_dir)}")


def main() -> int:
    """The real-time and lockstep tables (--only one of them); --soak, --failsafe, --levers: those
    benchmarks instead (their own modules), with the same options."""
    parser = realtime_parser(__doc__)
    args = parsed(parser)

    def run(args, out_dir):
        if args.soak:
            return bench_soak(args, out_dir)
        if args.failsafe:
            return bench_failsafe(args, out_dir)
        if args.levers:
            return bench_levers(args, out_dir)
        if args.only in (None, "realtime"):
            bench_realtime(args, out_dir)
        if args.only in (None, "lockstep"):
            bench_lockstep(args, out_dir)
        return 0

    return guarded(run, args)


if __name__ == "__main__":
    sys.exit(main())
