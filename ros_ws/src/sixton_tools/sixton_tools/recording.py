"""What a run's bag holds (no node): the recorded topics with their types and QoS, as the
recorder node subscribes to them and as rosbag2 writes them into metadata.yaml; and
``open_run_bag``, the same bag for a writer without DDS (an in-process flight,
sixton_orchestration/inprocess.py)."""
from __future__ import annotations

from pathlib import Path

from sixton_core import topics

from .bag import BagWriter

# topic: (type, QoS profile of the subscription, QoS as rosbag2 writes it into metadata.yaml)
RECORDED = {
    topics.STATE: ("sixton_msgs/msg/VehicleState", topics.RECORD_QOS),
    topics.MOTOR_COMMAND: ("sixton_msgs/msg/MotorCommand", topics.RECORD_QOS),
    topics.SETPOINT: ("sixton_msgs/msg/FlightReference", topics.LATCHED_QOS),
    topics.REFERENCE: ("sixton_msgs/msg/FlightReference", topics.RECORD_QOS),
    topics.CONTROLLER_STATUS: ("sixton_msgs/msg/ControllerStatus", topics.RECORD_QOS),
    topics.SIM_STATUS: ("sixton_msgs/msg/SimulatorStatus", topics.LATCHED_QOS),
    topics.CLOCK: ("rosgraph_msgs/msg/Clock", topics.CLOCK_QOS),
}


def qos_yaml(profile) -> str:
    """offered_qos_profiles text as rosbag2 stores it (history, depth, reliability, durability)."""
    return (f"- history: {int(profile.history)}\n  depth: {profile.depth}\n"
            f"  reliability: {int(profile.reliability)}\n  durability: {int(profile.durability)}\n"
            "  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n"
            "  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n"
            "  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n"
            "  avoid_ros_namespace_conventions: false\n")


def open_run_bag(path: Path) -> BagWriter:
    """A new bag directory with every recorded topic declared (the recorder's layout)."""
    bag = BagWriter(Path(path))
    for topic, (type_name, qos) in RECORDED.items():
        bag.add_topic(topic, type_name, qos_yaml(qos))
    return bag
