"""Test helper: publish VehicleState at 100 Hz (sequence counting up) until interrupted."""
import sys

import rclpy
from sixton_core import topics
from sixton_core.node_runner import run_node
from sixton_msgs.msg import VehicleState


def make_node():
    node = rclpy.create_node("state_streamer")
    pub = node.create_publisher(VehicleState, topics.STATE, topics.PUBLISH_QOS)
    msg = VehicleState()

    def tick():
        topics.set_stamp(msg.header.stamp, msg.sequence * 0.01)
        msg.altitude = 0.1 + 0.001 * msg.sequence
        pub.publish(msg)
        msg.sequence += 1

    node.create_timer(0.01, tick)
    return node


if __name__ == "__main__":
    sys.exit(run_node(make_node, "test helper"))
