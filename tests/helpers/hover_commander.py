"""Test helper: answers every VehicleState with a fixed motor command (lockstep partner).

Usage: hover_commander.py MV1 ... MV6 [--bad-every K]   (every K-th answer has a NaN)
"""
import sys

import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sixton_core.node_runner import run_node
from sixton_msgs.msg import MotorCommand, VehicleState


def make_node():
    args = sys.argv[1:]
    bad_every = int(args[args.index("--bad-every") + 1]) if "--bad-every" in args else 0
    mv = [float(v) for v in args[:6]]
    node = rclpy.create_node("hover_commander")
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(MotorCommand, "/sixton/motor_command", qos)
    count = [0]

    def answer(state: VehicleState) -> None:
        count[0] += 1
        cmd = MotorCommand()
        cmd.header.stamp = state.header.stamp
        cmd.state_sequence = state.sequence
        cmd.mv = mv
        if bad_every and count[0] % bad_every == 0:
            bad = MotorCommand()
            bad.state_sequence = state.sequence
            bad.mv = [float("nan"), *mv[1:]]
            pub.publish(bad)
        pub.publish(cmd)

    node.create_subscription(VehicleState, "/sixton/state", answer, qos)
    return node


if __name__ == "__main__":
    sys.exit(run_node(make_node, "test helper"))
