"""recorder: writes every topic of a Sixton run to a rosbag2 MCAP directory (see bag.py).

Messages are taken serialized (raw CDR) and stored as they came, stamped with the recorder's
ROS clock (the simulator's /clock when use_sim_time is true). SIGINT/SIGTERM close the file
properly; a SIGKILL leaves it readable up to its last chunk. A message of a lossless stream
(RECORD_QOS) that DDS reports lost to the recorder (its reader fell further behind than the
writer's history) is never silent: it is logged as it happens, counted per topic at the end, and
the recorder then exits with code 3.
"""
from __future__ import annotations

import signal
import sys
import time
from pathlib import Path

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from sixton_core import topics
from sixton_core.hot_loop import WAKE_PERIOD
from sixton_core.node_runner import run_node
from sixton_core.schema import Param, declare, refuse_unknown_overrides

from .bag import BagError
from .msgdefs import message_class
from .recording import RECORDED, open_run_bag

LOST_MESSAGES_EXIT_CODE = 3
RECORDER_PARAMETERS = (
    Param("output", "", "bag directory to create (must not exist or be empty); required"),
    WAKE_PERIOD,   # read in batches by the node's HotLoop (node_runner)
)


class RecorderNode(Node):
    def __init__(self):
        super().__init__("sixton_recorder")
        declare(self, RECORDER_PARAMETERS)
        refuse_unknown_overrides(self)
        out = self.get_parameter("output").value
        if not out:
            raise ValueError("parameter 'output' (the bag directory) is required")
        self.bag = open_run_bag(Path(out))
        self.lost: dict[str, int] = {}
        for topic, (type_name, qos) in RECORDED.items():
            # Losses count on the lossless streams only: /clock and the latched topics keep one
            # sample by design (the newest value is all they promise).
            events = (SubscriptionEventCallbacks(message_lost=lambda info, topic=topic: self.on_lost(topic, info))
                      if qos is topics.RECORD_QOS else None)
            self.create_subscription(message_class(type_name), topic,
                                     lambda data, topic=topic: self.on_message(topic, data), qos, raw=True,
                                     event_callbacks=events)
        self.get_logger().info(f"recording {len(RECORDED)} topics to {out}")

    def on_message(self, topic: str, data: bytes) -> None:
        self.bag.write(topic, data, self.get_clock().now().nanoseconds)

    def on_lost(self, topic: str, info) -> None:
        self.lost[topic] = self.lost.get(topic, 0) + info.total_count_change
        self.get_logger().error(f"{topic}: {info.total_count_change} message(s) lost "
                                f"({self.lost[topic]} so far): the recorder fell behind")


def _record_until_stopped(node: RecorderNode, loop) -> None:
    # Our own SIGINT/SIGTERM handling: on a stop request the recorder first drains what DDS still
    # holds for it (the last steps of a run), then closes the bag; rclpy's default handler would
    # shut the context down at once and lose them.
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    loop.spin_until(lambda: bool(stop))
    quiet_since, deadline = time.monotonic(), time.monotonic() + 5.0
    while time.monotonic() - quiet_since < 0.5 and time.monotonic() < deadline:
        before = node.bag.message_count
        loop.spin_once(0.05)
        if node.bag.message_count != before:
            quiet_since = time.monotonic()
    return LOST_MESSAGES_EXIT_CODE if node.lost else 0


def _close(node: RecorderNode) -> None:
    node.bag.close()
    print(f"recorder: {node.bag.message_count} messages in {node.bag.directory}", file=sys.stderr)
    if node.lost:
        print(f"recorder: LOST {sum(node.lost.values())} messages: " +
              ", ".join(f"{topic} {n}" for topic, n in sorted(node.lost.items())), file=sys.stderr)


def main(args=None) -> int:
    return run_node(RecorderNode, "recorder", (ValueError, BagError), spin=_record_until_stopped, on_exit=_close,
                    init_kwargs={"args": args, "signal_handler_options": SignalHandlerOptions.NO})


if __name__ == "__main__":
    sys.exit(main())
