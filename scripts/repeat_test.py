#!/usr/bin/env python3
"""Run one test many times, each in a fresh pytest process, and count: a flaky test is a bug to
find, and a claim like "passes 100 of 100" needs its count measured, not assumed.

  scripts/repeat_test.py "tests/test_mpc_node.py::test_flies_with_the_simulator_and_fails_safe_within_three_\
periods[mpc]" --count 100
  scripts/repeat_test.py NODEID --count 20 --json bench_out/repeat.json

Prints one line per run (pass/fail, wall time, the failure's first assertion line) and the
totals; exit code 0 only if every run passed. Run in the environment of scripts/env.sh (the
Fast DDS profile in FASTDDS_DEFAULT_PROFILES_FILE is the one the runs use).
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

from sixton_core import jsonio

REPO = Path(__file__).resolve().parents[1]


def one_run(node_id: str, timeout_s: float) -> dict:
    started = time.monotonic()
    try:
        out = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", node_id],
                             cwd=REPO, capture_output=True, text=True, timeout=timeout_s, env=os.environ.copy())
        passed, text = out.returncode == 0, out.stdout + out.stderr
    except subprocess.TimeoutExpired as exc:
        passed, text = False, f"timed out after {timeout_s:.0f} s\n{exc.stdout or ''}"
    reason = ""
    if not passed:
        lines = [ln for ln in text.splitlines() if ln.startswith("E ")] or text.strip().splitlines()[-1:]
        reason = lines[0][:300] if lines else "no output"
    return {"passed": passed, "wall_s": time.monotonic() - started, "reason": reason}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("node_id", help="pytest node id, e.g. tests/test_x.py::test_y[param]")
    parser.add_argument("--count", type=int, default=100)
    parser.add_argument("--timeout", type=float, default=300.0, help="per run [s]")
    parser.add_argument("--json", type=Path, help="write the runs and the totals here")
    args = parser.parse_args()
    if args.count < 1:
        parser.error("--count must be >= 1")
    runs = []
    for k in range(1, args.count + 1):
        r = one_run(args.node_id, args.timeout)
        runs.append(r)
        passed = sum(x["passed"] for x in runs)
        print(f"[repeat] {k}/{args.count} {'pass' if r['passed'] else 'FAIL'} {r['wall_s']:5.1f} s "
              f"({passed} passed so far) {r['reason']}", flush=True)
    passed = sum(x["passed"] for x in runs)
    profile = os.environ.get("FASTDDS_DEFAULT_PROFILES_FILE", "")
    print(f"[repeat] {args.node_id}: {passed} of {args.count} passed (Fast DDS profile: {profile or 'default'})")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(jsonio.dumps({"node_id": args.node_id, "count": args.count, "passed": passed,
                                           "profile": profile, "runs": runs}, indent=1))
    return 0 if passed == args.count else 1


if __name__ == "__main__":
    raise SystemExit(main())
