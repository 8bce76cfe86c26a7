"""Benchmark: lockstep flights, where a step's wall time goes (simulator, controller, solve, the
rest: DDS and scheduling); scripts/bench_realtime.py --only lockstep. Output:
bench_out/realtime/lockstep.json."""
from __future__ import annotations

import sys
from pathlib import Path

from sixton_bench import harness
from sixton_bench.realtime_common import fly, main_of, pct, print_table


def bench_lockstep(args, out_dir: Path) -> None:
    rows = []
    for controller in args.controllers:
        print(f"[bench] lockstep, nominal, {controller}, 30 s", flush=True)
        _, total_s, timing, _, run, _ = fly(f"nominal_{controller}", controller, "lockstep", 30.0, out_dir,
                                         rerun=False)
        # the first state waits for the whole bring-up (controller activation): not a step's time
        wall, latency, compute = timing[1:, 1], timing[1:, 2], timing[1:, 3]
        loop_s = wall[-1] - wall[0]
        steps = len(wall)
        ctl_compute = run.status["compute_time"][~run.status["failsafe_active"]]
        solve = run.status["solve_time"][~run.status["failsafe_active"]]
        rows.append({"controller": controller, "total_s": total_s, "speed_total": 30.0 / total_s,
                     "loop_s": loop_s, "speed_loop": 30.0 / loop_s, "step_ms": loop_s / steps * 1e3,
                     "sim_ms": pct(compute, 50) * 1e3, "round_trip_ms": pct(latency, 50) * 1e3,
                     "ctl_ms": pct(ctl_compute, 50) * 1e3, "solve_ms": pct(solve, 50) * 1e3,
                     "transport_ms": (pct(latency, 50) - pct(ctl_compute, 50)) * 1e3,
                     "startup_stop_s": total_s - loop_s})
    print_table("Lockstep, 30 s nominal (target: >= 10x real time). Per step, medians [ms]: sim = step + publish; "
                "round trip = state published -> its command at the sim; ctl = controller callback (incl. solve); "
                "DDS+sched = round trip - ctl", rows, [
                    ("controller", "ctl", "s"), ("total_s", "wall s", ".1f"), ("speed_total", "x (all)", ".1f"),
                    ("loop_s", "loop s", ".1f"), ("speed_loop", "x (loop)", ".1f"),
                    ("startup_stop_s", "start+stop s", ".1f"), ("step_ms", "step ms", ".2f"),
                    ("sim_ms", "sim ms", ".2f"), ("round_trip_ms", "trip ms", ".2f"), ("ctl_ms", "ctl ms", ".2f"),
                    ("solve_ms", "solve ms", ".3f"), ("transport_ms", "DDS+sched", ".2f")])
    harness.write_json(out_dir / "lockstep.json", {"duration_s": 30.0, "runs": rows})


def main() -> int:
    return main_of(bench_lockstep, __doc__)


if __name__ == "__main__":
    sys.exit(main())
