#!/usr/bin/env python3
"""Benchmark (not a test): does a stopped or killed reader hold up a writer's publish()?

A writer with the stack's publisher QoS (topics.PUBLISH_QOS: reliable, 1000 deep) publishes
MotorCommand at 100 Hz to one reliable reader in another process; the reader is stopped
(SIGSTOP) for 1.5 s and resumed, three times, then killed. Every publish() is timed; the table
gives the worst per phase and run. Run it once with the stack's Fast DDS profile and once with
another (FASTRTPS_DEFAULT_PROFILES_FILE / FASTDDS_DEFAULT_PROFILES_FILE) to compare transports.

Measured here (session 4, 10 runs each): with the stack's profile (shared memory + loopback UDP)
3 of 10 runs had a publish() blocked for 1.0-2.0 s; with loopback UDP only, 0 of 10 (worst
65 ms). The controller's failsafe test failed 2 of ~60 runs with nothing heard from the
controller for 1.5 s after its simulator was killed: this is the candidate cause.

  scripts/bench_writer_holdup.py [--runs 10] [--domain 80]
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from sixton_core import jsonio

PHASES = ("live", "stopped 1", "resumed 1", "stopped 2", "resumed 2", "stopped 3", "resumed 3", "killed")
BLOCKED_S = 0.5  # a publish() this slow is a hold-up, not scheduling noise (the VM's is < 0.1 s)


def reader() -> None:
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sixton_msgs.msg import MotorCommand

    rclpy.init()
    node = rclpy.create_node("holdup_reader")
    node.create_subscription(MotorCommand, "/holdup/cmd", lambda _m: None,
                             QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    rclpy.spin(node)


def _child_env() -> dict:
    """This environment with the bench package importable (a process of its own: a fresh rclpy)."""
    bench = str(Path(__file__).resolve().parents[1])
    return {**os.environ, "PYTHONPATH": os.pathsep.join([bench, os.environ.get("PYTHONPATH", "")])}


def one_run() -> dict[str, float]:
    """Worst publish() time [s] per phase of one run."""
    import rclpy
    from sixton_core import topics
    from sixton_msgs.msg import MotorCommand

    rclpy.init()
    node = rclpy.create_node("holdup_writer")
    pub = node.create_publisher(MotorCommand, "/holdup/cmd", topics.PUBLISH_QOS)
    peer = subprocess.Popen([sys.executable, "-m", "sixton_bench.writer_holdup", "--reader"], env=_child_env())
    worst = {}
    try:
        deadline = time.monotonic() + 20
        while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        if pub.get_subscription_count() < 1:
            raise RuntimeError("the reader never matched")
        msg = MotorCommand()
        msg.mv = [1.0] * 6

        def publish_for(phase: str, seconds: float) -> None:
            end, slowest = time.monotonic() + seconds, 0.0
            while time.monotonic() < end:
                t0 = time.perf_counter()
                pub.publish(msg)
                slowest = max(slowest, time.perf_counter() - t0)
                rclpy.spin_once(node, timeout_sec=0.0)
                time.sleep(0.01)
            worst[phase] = slowest

        publish_for("live", 1.0)
        for k in (1, 2, 3):
            peer.send_signal(signal.SIGSTOP)
            publish_for(f"stopped {k}", 1.5)
            peer.send_signal(signal.SIGCONT)
            publish_for(f"resumed {k}", 1.0)
        peer.kill()
        publish_for("killed", 3.0)
    finally:
        if peer.poll() is None:
            peer.send_signal(signal.SIGCONT)
            peer.kill()
        peer.wait()
        node.destroy_node()
        rclpy.shutdown()
    return worst


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--domain", type=int, default=80, help="ROS domain of the probe (not the stack's)")
    parser.add_argument("--json", help="also write the runs' worst publish() per phase [s] here")
    parser.add_argument("--reader", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.reader:
        reader()
        return 0
    if args.runs < 1:
        parser.error("--runs must be >= 1")
    profile = os.environ.get("FASTDDS_DEFAULT_PROFILES_FILE") or os.environ.get("FASTRTPS_DEFAULT_PROFILES_FILE")
    print(f"Fast DDS profile: {profile or 'none (defaults)'}; worst publish() per phase [ms]")
    print(f"{'run':>4} " + " ".join(f"{p:>10}" for p in PHASES))
    held, runs = 0, []
    for run in range(1, args.runs + 1):
        os.environ["ROS_DOMAIN_ID"] = str(args.domain)
        # each run in a fresh process: rclpy's context and Fast DDS's SHM segments start clean
        out = subprocess.run([sys.executable, "-c", "import json; from sixton_bench import writer_holdup as b; "
                              "print(json.dumps(b.one_run()))"],
                             capture_output=True, text=True, timeout=120, env=_child_env())
        if out.returncode != 0:
            print(f"{run:4d} failed: {out.stderr.strip()[-300:]}")
            runs.append({"failed": out.stderr.strip()[-300:]})
            continue
        worst = json.loads(out.stdout.strip().splitlines()[-1])
        held += any(v >= BLOCKED_S for v in worst.values())
        runs.append(worst)
        print(f"{run:4d} " + " ".join(f"{1e3 * worst.get(p, float('nan')):10.1f}" for p in PHASES), flush=True)
    print(f"runs with a publish() blocked >= {BLOCKED_S} s: {held} of {args.runs}")
    if args.json:
        with open(args.json, "w") as f:
            f.write(jsonio.dumps({"profile": profile, "blocked_s": BLOCKED_S, "held": held, "runs": runs}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
