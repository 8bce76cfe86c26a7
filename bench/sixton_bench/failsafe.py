"""Benchmark: how soon a controller fails safe once its states stop (the simulator SIGSTOPped in
real time); scripts/bench_realtime.py --failsafe. Output: bench_out/realtime/failsafe.json."""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from sixton_bench import harness
from sixton_bench.realtime_common import main_of, pct, probe_floor


def _failsafe_summary(rows: list[dict]) -> dict:
    """bench_failsafe's figures over its stops: how many were answered, the delay until the
    failsafe was heard [ms] and the gap the controller reported [ms]."""
    delays = [r["delay_ms"] for r in rows]
    gaps = [r["reported_gap_ms"] for r in rows]
    return {"stops": len(rows), "heard": int(np.sum(np.isfinite(delays))),
            "delay_p50_ms": pct(delays, 50), "delay_p90_ms": pct(delays, 90),
            "delay_max_ms": float(np.nanmax(delays)) if np.isfinite(delays).any() else float("nan"),
            "reported_gap_p50_ms": pct(gaps, 50), "reported_gap_max_ms": float(np.nanmax(gaps)),
            "within_40_ms": int(np.sum(np.asarray(delays) <= 40.0)), "stale_timeout_ms": 30.0}


def _failsafe_harness(statuses: list):
    """A fresh node per pair of processes (a reader matched to an earlier pair's writers heard the
    new controller's first failsafe ~0.7 s late, while it reported 30 ms): it sends the reference
    at 10 Hz and appends (monotonic time, ControllerStatus) to ``statuses``."""
    import rclpy
    from sixton_core import topics
    from sixton_core.paper import EQ7_REFERENCE
    from sixton_msgs.msg import ControllerStatus, FlightReference

    node = rclpy.create_node("failsafe_bench")
    ref_pub = node.create_publisher(FlightReference, topics.REFERENCE, topics.STREAM_QOS)
    node.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS,
                             lambda m: statuses.append((time.monotonic(), m)), topics.STREAM_QOS)

    def send_reference():
        msg = FlightReference()
        topics.fill_reference(msg, EQ7_REFERENCE)
        ref_pub.publish(msg)

    node.create_timer(0.1, send_reference)
    return node


def bench_failsafe(args, out_dir: Path) -> int:
    import re
    import signal
    import subprocess

    import rclpy
    from ament_index_python.packages import get_package_prefix, get_package_share_directory

    floor = probe_floor(args.floor_duration)
    sim_exe = f"{get_package_prefix('sixton_sim')}/lib/sixton_sim/sim_node"
    mpc_exe = f"{get_package_prefix('sixton_mpc')}/lib/sixton_mpc/mpc_node"
    mpc_yaml = f"{get_package_share_directory('sixton_mpc')}/config/mpc.yaml"
    statuses: list = []

    def spin(seconds: float, until=lambda: False) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end and not until():
            rclpy.spin_once(node, timeout_sec=0.002)

    rows = []
    rclpy.init()
    try:
        for round_ in range(args.failsafe_rounds):
            node = _failsafe_harness(statuses)
            statuses.clear()
            sim = subprocess.Popen([sim_exe, "--ros-args", "-p", "mode:=realtime"], stdout=subprocess.DEVNULL,
                                   stderr=subprocess.STDOUT)
            mpc = subprocess.Popen([mpc_exe, "--ros-args", "--params-file", mpc_yaml, "-p", "autostart:=true"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
            try:
                for stop in range(args.failsafe_stops):
                    # flying normally for half a second first
                    spin(30.0, until=lambda: len(statuses) > 50 and not any(
                        m.failsafe_active for t, m in statuses if t > time.monotonic() - 0.5))
                    statuses.clear()
                    sim.send_signal(signal.SIGSTOP)
                    stopped = time.monotonic()
                    spin(2.0, until=lambda: any(m.failsafe_active for _, m in statuses))
                    first = next(((t, m) for t, m in statuses if m.failsafe_active), None)
                    sim.send_signal(signal.SIGCONT)
                    row = {"round": round_, "stop": stop, "delay_ms": float("nan"), "reported_gap_ms": float("nan")}
                    if first is not None:
                        found = re.search(r"(\d+\.\d+) s", first[1].failsafe_reason)
                        row.update(delay_ms=(first[0] - stopped) * 1e3, reason=first[1].failsafe_reason,
                                   reported_gap_ms=float(found.group(1)) * 1e3 if found else float("nan"))
                    rows.append(row)
                    print(f"  round {round_} stop {stop}: failsafe heard {row['delay_ms']:.1f} ms after the stop, "
                          f"reporting {row['reported_gap_ms']:.0f} ms", flush=True)
                    spin(1.0)
            finally:
                for proc in (mpc, sim):
                    proc.send_signal(signal.SIGCONT)
                    proc.terminate()
                    proc.wait(timeout=10)
                node.destroy_node()
    finally:
        rclpy.try_shutdown()
    summary = _failsafe_summary(rows)
    harness.write_json(out_dir / "failsafe.json", {"floor": floor, "summary": summary, "rows": rows})
    print(f"failsafe: {summary['heard']} of {summary['stops']} stops answered with a failsafe; heard after "
          f"p50 {summary['delay_p50_ms']:.1f} / p90 {summary['delay_p90_ms']:.1f} / max {summary['delay_max_ms']:.1f} "
          f"ms, {summary['within_40_ms']} within 40 ms; wrote {out_dir / 'failsafe.json'}")
    return 0 if summary["heard"] == summary["stops"] else 1


def main() -> int:
    return main_of(bench_failsafe, __doc__)


if __name__ == "__main__":
    sys.exit(main())
