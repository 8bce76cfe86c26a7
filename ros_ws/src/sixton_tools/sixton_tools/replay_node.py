"""replay: publish a recorded run back onto its topics, in real time (paced by the recorded
log times) or as fast as possible, optionally only some topics. E.g. replay only
/sixton/state and /sixton/reference into a controller and compare its commands with the
recorded ones.

    replay BAG [--rate realtime|max] [--topics /sixton/state /sixton/reference] [--recover]
"""
from __future__ import annotations

import argparse
import sys
import time

from .bag import BagError, read_bag
from .msgdefs import UnknownMessageTypeError, message_class


def replay(bag, topics: set[str] | None = None, rate: str = "realtime", recover: bool = False,
           node=None, start_delay_s: float = 1.0, progress=None, until_s: float | None = None) -> int:
    """Publish the bag's messages (up to ``until_s`` of recorded time); returns how many."""
    import rclpy
    from sixton_core import topics as t

    own = node is None
    if own:
        rclpy.init()
        node = rclpy.create_node("sixton_replay")
    qos = {t.SETPOINT: t.LATCHED_QOS, t.SIM_STATUS: t.LATCHED_QOS, t.CLOCK: t.CLOCK_QOS}
    count = 0
    try:
        # every publisher first, and time to be discovered, so that no first message is lost
        types = {}
        for msg in read_bag(bag, topics=topics, recover=recover):
            types.setdefault(msg.topic, msg.type_name)
        publishers = {topic: node.create_publisher(message_class(type_name), topic, qos.get(topic, t.PUBLISH_QOS))
                      for topic, type_name in types.items()}
        deadline = time.monotonic() + start_delay_s
        while time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        first_log = first_wall = None
        for msg in read_bag(bag, topics=topics, recover=recover):
            if first_log is None:
                first_log, first_wall = msg.log_time_ns, time.monotonic()
            if until_s is not None and (msg.log_time_ns - first_log) * 1e-9 > until_s:
                break
            if rate == "realtime":
                wait = (msg.log_time_ns - first_log) * 1e-9 - (time.monotonic() - first_wall)
                if wait > 0:
                    time.sleep(wait)
            publishers[msg.topic].publish(msg.data)  # serialized CDR, as recorded
            count += 1
            if progress and count % 1000 == 0:
                progress(count)
            rclpy.spin_once(node, timeout_sec=0)
    finally:
        if own:
            node.destroy_node()
            rclpy.try_shutdown()
    return count


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="replay", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bag", help="run directory, bag directory or .mcap")
    parser.add_argument("--rate", choices=["realtime", "max"], default="realtime")
    parser.add_argument("--topics", nargs="*", help="only these topics (default: all)")
    parser.add_argument("--recover", action="store_true", help="read a bag whose recorder was killed")
    parser.add_argument("--until", type=float, help="stop after this much recorded time [s]")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    from pathlib import Path

    bag = Path(args.bag)
    bag = bag / "bag" if (bag / "bag").is_dir() else bag
    try:
        n = replay(bag, set(args.topics) if args.topics else None, args.rate, args.recover,
                   progress=lambda c: print(f"[replay] {c} messages", file=sys.stderr), until_s=args.until)
    except (BagError, UnknownMessageTypeError) as exc:
        print(f"replay: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    print(f"[replay] published {n} messages from {bag}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
