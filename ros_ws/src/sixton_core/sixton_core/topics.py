"""Topic names, QoS profiles and message <-> vector conversions shared by every Sixton node
(docs/guide.md, "Topics", says why each QoS is what it is)."""
from __future__ import annotations

import math

import numpy as np
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

STATE = "/sixton/state"
MOTOR_COMMAND = "/sixton/motor_command"
SETPOINT = "/sixton/setpoint"
REFERENCE = "/sixton/reference"
CONTROLLER_STATUS = "/sixton/controller_status"
SIM_STATUS = "/sixton/sim_status"
CLOCK = "/clock"

# Reliable streams: lockstep pairs every state with its command, so none may be dropped.
STREAM_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Publishers keep a deep history, so that a reader that falls behind (the recorder on a busy
# machine) still gets every sample re-sent: 1000 samples = 10 s of flight, 1-2 s of wall time
# in lockstep (docs/guide.md, "Topics").
PUBLISH_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
# The recorder's readers: ten times the writers' history. A reader's own keep-last queue that
# overflows while it catches up overwrites samples without a lost-sample event: with a depth of
# 1000 (the writers' own) a recorder stalled for 2000 steps lacked 5-27 states more than it
# reported lost (tests/test_faults.py, 2 of 6 full runs). Deeper than anything a writer retains,
# every loss is the writers' and is reported.
RECORD_QOS = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
# Latched: a node that starts late still gets the current value.
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)


def state_vector(msg) -> np.ndarray:
    """x = [phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot] of a sixton_msgs/VehicleState."""
    return np.array([msg.roll, msg.roll_rate, msg.pitch, msg.pitch_rate, msg.yaw, msg.yaw_rate,
                     msg.altitude, msg.climb_rate])


def reference_vector(msg) -> np.ndarray:
    """r in the same order, from a sixton_msgs/FlightReference."""
    return np.array([msg.roll, msg.roll_rate, msg.pitch, msg.pitch_rate, msg.yaw, msg.yaw_rate,
                     msg.altitude, msg.climb_rate])


def fill_reference(msg, r) -> None:
    """Write r (state order) into a sixton_msgs/FlightReference."""
    (msg.roll, msg.roll_rate, msg.pitch, msg.pitch_rate, msg.yaw, msg.yaw_rate, msg.altitude,
     msg.climb_rate) = (float(v) for v in r)


def stamp_seconds(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def stamp_nanoseconds(stamp) -> int:
    """The stamp as integer nanoseconds (exact, unlike float seconds)."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def set_stamp_nanoseconds(stamp, nanoseconds: int) -> None:
    stamp.sec, stamp.nanosec = divmod(nanoseconds, 1_000_000_000)


def _stamp_parts(seconds: float) -> tuple[int, int]:
    sec = math.floor(seconds)
    return sec, min(round((seconds - sec) * 1e9), 999_999_999)


def set_stamp(stamp, seconds: float) -> None:
    stamp.sec, stamp.nanosec = _stamp_parts(seconds)


def stamped_seconds(seconds: float) -> float:
    """What a stamp set from ``seconds`` reads back as (stamp_seconds after set_stamp): the time
    axis of a recorded run, for data that never went through a message."""
    sec, nanosec = _stamp_parts(seconds)
    return sec + 1e-9 * nanosec
