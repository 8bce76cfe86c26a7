#!/usr/bin/env python3
"""Benchmark: what losing the controller mid-flight costs, with and without a hot standby.

The nominal MPC scenario through the whole stack; at --at sim seconds (hovering at 5 m) the
primary controller gets SIGKILL (the orchestrator respawns it) or SIGSTOP (resumed 6 s of wall time later).
Without a standby, a killed controller is respawned (Python start-up, configure, activate) and
a hung one leaves the simulated ESCs on their fallback; with `--standby` the simulator applies
the standby's commands once the primary's are late (sim_node, command_arbiter.py). For every
case, from the bag alone (sixton_orchestration/faults.py): the longest gap between fresh
commands [periods], the altitude lost and the attitude excursion over the next 5 s, and the
takeovers. Goals (issue "Trust"): gap <= 3 periods, altitude lost <= 0.05 m, with a standby,
and no takeover before the fault (a standby that takes over from a healthy primary is a fault of
its own). A run with a standby that misses them keeps its run directory (logs, bag) in
bench_out/standby_missed/<run>. Each run also reports the host's steal over it (the kernel's
steal time as a share of the CPUs' runnable time, sixton_orchestration/host_steal.py): a host that
stalls the primary for 30 ms looks to the standby like a lost primary.

  scripts/bench_standby.py [--modes lockstep realtime] [--duration 20] [--at 8]

Timing-sensitive (real time): run it alone on this machine. Writes bench_out/standby.json (read
by scripts/results.py) and prints a table.
"""
from __future__ import annotations

import shutil
import sys
import tempfile
import time
from pathlib import Path

from sixton_orchestration import faults
from sixton_orchestration import scenario as scenarios
from sixton_orchestration.host_steal import read_cpu_times, steal_over

from sixton_bench import harness

GAP_GOAL_PERIODS, ALTITUDE_GOAL_M = 3, 0.05


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--modes", nargs="+", choices=["lockstep", "realtime"], default=["lockstep", "realtime"])
    parser.add_argument("--duration", type=float, default=20.0, help="flight [s of sim time]")
    parser.add_argument("--at", type=float, default=8.0, help="sim time of the fault [s]")
    args = parser.parse_args()
    if args.at + faults.WINDOW_S + 1.0 > args.duration:
        parser.error(f"--duration must leave {faults.WINDOW_S + 1:.0f} s of flight after --at")
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench_standby_") as scratch:
        for mode in args.modes:
            sc = scenarios.load("nominal_mpc").with_overrides(mode=mode, duration_s=args.duration)
            for standby in (False, True):
                for fault in ("kill", "stop"):
                    name = f"{mode}_{fault}_{'standby' if standby else 'alone'}"
                    print(f"[standby] {name} ...", flush=True)
                    cpu_before, started = read_cpu_times(), time.monotonic()
                    result = faults.fly_with_fault(sc, Path(scratch) / name, fault, args.at, standby,
                                                   progress=lambda _: None)
                    steal = steal_over(cpu_before, read_cpu_times(), time.monotonic() - started)
                    fig = faults.loss_figures(result.bag_dir, faults.fault_time(result))
                    early = [t for t, _, _ in fig["takeovers"] if t < args.at]
                    fig.update(mode=mode, fault=fault, standby=standby, respawns=result.respawns, host_steal_pct=steal,
                               takeover_before_fault=bool(early),
                               meets_goals=bool(fig["gap_periods"] <= GAP_GOAL_PERIODS
                                                and fig["altitude_lost_m"] <= ALTITUDE_GOAL_M and not early))
                    rows.append(fig)
                    if standby and not fig["meets_goals"]:
                        kept = args.out / "standby_missed" / name
                        shutil.rmtree(kept, ignore_errors=True)
                        shutil.copytree(Path(scratch) / name, kept)
                        why = f" (a takeover before the fault, at {early} s)" if early else ""
                        print(f"  goals missed{why}: the run is kept in {kept}", flush=True)
                    print(f"  gap {fig['gap_periods']} periods, altitude lost {fig['altitude_lost_m']:.3f} m, "
                          f"attitude excursion {fig['attitude_excursion_rad']:.5f} rad, "
                          f"takeovers {[(round(t, 2), a, b) for t, a, b in fig['takeovers']]}, "
                          f"host steal {steal:.1f} % of the CPUs' runnable time", flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    report = {"goals": {"gap_periods": GAP_GOAL_PERIODS, "altitude_lost_m": ALTITUDE_GOAL_M},
              "fault_at_s": args.at, "duration_s": args.duration, "window_s": faults.WINDOW_S, "runs": rows}
    harness.write_json(args.out / "standby.json", report)
    print("\n| mode | fault | standby | gap [periods] | altitude lost [m] | attitude excursion [rad] | "
          "host steal [%] | goals |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['mode']} | {r['fault']} | {'yes' if r['standby'] else 'no'} | {r['gap_periods']} | "
              f"{r['altitude_lost_m']:.3f} | {r['attitude_excursion_rad']:.5f} | {r['host_steal_pct']:.1f} | "
              f"{'met' if r['meets_goals'] else 'missed'} |")
    print(f"wrote {args.out / 'standby.json'}")
    missed = [r for r in rows if r["standby"] and not r["meets_goals"]]
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
