#!/usr/bin/env python3
"""Benchmark: which Fast DDS transport the stack's profile should use, measured (issue #16).

The stack's profile (scripts/fastdds_localhost.xml) in two variants that differ only in the
participant's transports: shared memory + loopback UDP, and loopback UDP alone. For each, run
one after the other (nothing else should run meanwhile):
  hold-ups   scripts/bench_writer_holdup.py: a writer's publish() blocked by a stopped or
             killed reader (>= 0.5 s counts), over --holdup-runs runs;
  real time  scripts/bench_realtime.py, MPC, --duration s: state -> command latency, deadline
             misses against the machine's floor measured in the same run;
  lockstep   the same script: a 30 s nominal flight's wall time and its round trip;
  recorder   tests/test_faults.py's "recorder stalled for half the writers' history loses nothing", --stall-runs
             times (scripts/repeat_test.py);
  failsafe   tests/test_mpc_node.py's failsafe test (MPC), --failsafe-runs times.

  scripts/bench_transport.py [--holdup-runs 10] [--stall-runs 5] [--failsafe-runs 10] [--duration 20]

Output: bench_out/transport.json and a table; scripts/results.py renders it. The profile the
stack ships is the one this measures best; docs/guide.md "Topics" says which and why.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from sixton_bench import harness

REPO = harness.REPO
PROFILE = REPO / "scripts" / "fastdds_localhost.xml"
SHM = "<transport_id>sixton_shm</transport_id>"
UDP = "<transport_id>sixton_loopback_udp</transport_id>"
STALL_TEST = "tests/test_faults.py::test_a_recorder_stalled_for_half_the_writers_history_loses_nothing"
FAILSAFE_TEST = "tests/test_mpc_node.py::test_flies_with_the_simulator_and_fails_safe_within_three_periods[mpc]"


def variant(transports: list[str], directory: Path, name: str) -> Path:
    """The stack's profile with the participant's <userTransports> replaced by ``transports``."""
    text = PROFILE.read_text()
    new, count = re.subn(r"<userTransports>.*?</userTransports>",
                         "<userTransports>" + "".join(transports) + "</userTransports>", text, flags=re.S)
    if count != 1 or (SHM in transports and "<type>SHM</type>" not in text):
        raise SystemExit(f"bench_transport: {PROFILE} has no single <userTransports> or no SHM descriptor")
    path = directory / f"{name}.xml"
    path.write_text(new)
    return path


def run(cmd: list[str], env: dict, timeout_s: float) -> subprocess.CompletedProcess:
    print(f"[transport] {' '.join(cmd[1:3])} ...", flush=True)
    return subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=timeout_s)


def measure(name: str, profile: Path, args, scratch: Path) -> dict:
    env = {**os.environ, "FASTDDS_DEFAULT_PROFILES_FILE": str(profile), "FASTRTPS_DEFAULT_PROFILES_FILE": str(profile)}
    out: dict = {"profile": name}
    py = sys.executable
    hold = scratch / f"{name}_holdup.json"
    run([py, "scripts/bench_writer_holdup.py", "--runs", str(args.holdup_runs), "--json", str(hold)], env, 1800)
    h = json.loads(hold.read_text())
    worst = [max(r.values()) for r in h["runs"] if "failed" not in r]
    out["holdup"] = {"runs": len(h["runs"]), "held": h["held"], "worst_publish_ms": 1e3 * max(worst, default=0.0),
                     "failed_runs": sum("failed" in r for r in h["runs"])}
    rt_dir = scratch / f"{name}_realtime"
    r = run([py, "scripts/bench_realtime.py", "--controllers", "mpc", "--duration", str(args.duration),
             "--floor-duration", "10", "--out", str(rt_dir)], env, 1800)
    if r.returncode != 0:
        out["realtime_error"] = (r.stdout + r.stderr)[-500:]
    else:
        rt = json.loads((rt_dir / "realtime.json").read_text())
        ls = json.loads((rt_dir / "lockstep.json").read_text())
        mpc = rt["runs"][0]
        out["realtime"] = {k: mpc[k] for k in ("latency_p50_ms", "latency_p99_ms", "latency_max_ms", "miss_rate_pct")}
        out["realtime"]["floor_miss_rate_pct"] = rt["floor"]["miss_rate_pct"]
        out["lockstep"] = {k: ls["runs"][0][k] for k in ("total_s", "speed_loop", "round_trip_ms", "transport_ms")}
    for key, test, count in (("recorder_stall", STALL_TEST, args.stall_runs), ("failsafe", FAILSAFE_TEST,
                                                                               args.failsafe_runs)):
        if count <= 0:
            continue
        path = scratch / f"{name}_{key}.json"
        run([py, "scripts/repeat_test.py", test, "--count", str(count), "--json", str(path)], env, 7200)
        rep = json.loads(path.read_text())
        out[key] = {"test": test, "runs": rep["count"], "passed": rep["passed"],
                    "failures": [x["reason"] for x in rep["runs"] if not x["passed"]]}
    return out


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--holdup-runs", type=int, default=10)
    parser.add_argument("--stall-runs", type=int, default=5)
    parser.add_argument("--failsafe-runs", type=int, default=10)
    parser.add_argument("--duration", type=float, default=20.0, help="real-time flight [s]")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory(prefix="sixton_transport_") as tmp:
        scratch = Path(tmp)
        for name, transports in (("shared memory + loopback UDP", [SHM, UDP]), ("loopback UDP", [UDP])):
            results.append(measure(name, variant(transports, scratch, name.replace(" ", "_").replace("+", "and")),
                                   args, scratch))
            print(json.dumps(results[-1], indent=1), flush=True)
    current = "shared memory + loopback UDP" if SHM in re.search(
        r"<userTransports>.*?</userTransports>", PROFILE.read_text(), flags=re.S).group(0) else "loopback UDP"
    report = {"stack_profile": current, "variants": results}
    harness.write_json(args.out / "transport.json", report)
    print(f"\n{'variant':30s} | hold-ups | worst publish [ms] | latency p50/p99 [ms] | misses % (floor) | "
          f"lockstep wall [s] | recorder stall | failsafe")
    for r in results:
        rt, ls = r.get("realtime", {}), r.get("lockstep", {})

        def num(d: dict, key: str, fmt: str = "{:.2f}") -> str:   # "-": not measured, or null in its JSON
            return "-" if d.get(key) is None else fmt.format(d[key])

        print(f"{r['profile']:30s} | {r['holdup']['held']}/{r['holdup']['runs']} | "
              f"{r['holdup']['worst_publish_ms']:.0f} | {num(rt, 'latency_p50_ms')}/"
              f"{num(rt, 'latency_p99_ms')} | {num(rt, 'miss_rate_pct')} "
              f"({num(rt, 'floor_miss_rate_pct')}) | {num(ls, 'total_s', '{:.1f}')} | "
              + " | ".join(f"{r[k]['passed']}/{r[k]['runs']}" if k in r else "-"
                           for k in ("recorder_stall", "failsafe")))
    print(f"the stack's profile now: {current}; wrote {args.out / 'transport.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
