"""Benchmark: the real-time levers (scheduling, pinning, logging), one flight each, every row beside
the floor measured with it (issue #8; scripts/bench_realtime.py --levers). Output:
bench_out/realtime/levers.json."""
from __future__ import annotations

import sys
from pathlib import Path

from sixton_orchestration.runner import RunError, Scheduling

from sixton_bench import harness
from sixton_bench.realtime_common import (
    LEVER_COLUMNS,
    beside_columns,
    fly,
    judge,
    latency_split,
    main_of,
    print_table,
    probe_floor,
    realtime_rows,
)

# The levers of issue #20, each flown with the recorder on (the Rerun bridge as named), the MPC
# law as the node's default unless named: (label, scheduling, Rerun bridge, MPC parameters)
LEVERS = [
    ("equal priorities: every node at nice 0", Scheduling(off_path_niceness=0), True, {}),
    ("recorder, shaper and Rerun bridge at nice 10 (the default)", Scheduling(), True, {}),
    ("+ simulator and controller under SCHED_FIFO (priority 51 / 50)", Scheduling(fifo_priority=50), True, {}),
    ("+ simulator and controller pinned to the last CPU, the rest to the others",
     Scheduling(fifo_priority=50, pin=True), True, {}),
    ("SCHED_FIFO, not pinned, without the Rerun bridge", Scheduling(fifo_priority=50), False, {}),
    ("SCHED_FIFO, recorder and Rerun bridge reading every 50 ms",
     Scheduling(fifo_priority=50, logging_wake_period_s=0.05), True, {}),
    ("every lever: SCHED_FIFO, pinned, logging reading every 50 ms",
     Scheduling(fifo_priority=50, pin=True, logging_wake_period_s=0.05), True, {}),
]


def bench_levers(args, out_dir: Path) -> int:
    """Each lever of LEVERS in one run, the machine floor probed before and after; the stack is
    judged against the floor of the same run (targets: 0 misses where the floor has 0, else no
    more than the floor's rate; latency p99 < 2 ms, max < 5 ms)."""
    before = probe_floor(args.floor_duration)
    rows = []
    for k, (name, scheduling, rerun, mpc) in enumerate(LEVERS):
        print(f"[bench] lever {k}: {name} (MPC, real time, {args.duration:.0f} s)", flush=True)
        try:
            _, _, timing, procs, data, beside = fly("nominal_mpc", "mpc", "realtime", args.duration, out_dir,
                                                    rerun=rerun, scheduling=scheduling, tag=f"_lever{k}", mpc=mpc)
        except RunError as exc:
            print(f"  lever {k} could not run: {exc}", flush=True)
            rows.append({"lever": name, "error": str(exc)})
            continue
        row = {"lever": name, "scheduling": vars(scheduling), "rerun_bridge": rerun, "mpc": mpc,
               **realtime_rows("mpc", timing, procs), **latency_split(timing, data), **beside_columns(beside)}
        rows.append(row)
    after = probe_floor(args.floor_duration)
    # each row against the floor probed beside it (the same window), never a quieter one
    verdicts = ["error" if "error" in row else judge(row, row["floor_beside_rate_pct"]) for row in rows]
    print_table("Real-time levers, MPC, 100 Hz, recorder on (targets: misses as the floor's, latency p99 < 2 ms, "
                "max < 5 ms)", [r for r in rows if "error" not in r], LEVER_COLUMNS)
    for k, (row, verdict) in enumerate(zip(rows, verdicts, strict=True)):
        print(f"  lever {k}: {row['lever']}: {verdict}")
    print(f"  floor (bare loop) before: {before['deadline_misses']} of {before['steps']} ticks late by a period; "
          f"after: {after['deadline_misses']} of {after['steps']}")
    harness.write_json(out_dir / "levers.json", {"floor_before": before, "floor_after": after,
                                                       "duration_s": args.duration, "levers": rows})
    return 0


def main() -> int:
    return main_of(bench_levers, __doc__)


if __name__ == "__main__":
    sys.exit(main())
