"""The reference shaper node and the PID node through their processes: a multi-entry schedule
applied on the states' time, the one-step-ahead stamping, the /sixton/setpoint path with its
NaN rejection, schedule and gain errors that stop the node with a message naming the field."""
import subprocess
import time

import numpy as np
import pytest
import rclpy
from ament_index_python.packages import get_package_prefix, get_package_share_directory
from sixton_core import topics
from sixton_msgs.msg import FlightReference, VehicleState
from testenv import child_env

SHAPER = f"{get_package_prefix('sixton_core')}/lib/sixton_core/reference_shaper"
PID = f"{get_package_prefix('sixton_baseline')}/lib/sixton_baseline/pid_node"
PID_YAML = f"{get_package_share_directory('sixton_baseline')}/config/pid.yaml"
PERIOD_NS = 10_000_000


class Harness:
    """A fake simulator (states at 10 ms stamps) and a reader of everything the shaper publishes."""

    def __init__(self):
        rclpy.init()
        self.node = rclpy.create_node("shaper_harness")
        self.state_pub = self.node.create_publisher(VehicleState, topics.STATE, topics.STREAM_QOS)
        self.setpoint_pub = self.node.create_publisher(FlightReference, topics.SETPOINT, topics.LATCHED_QOS)
        self.references, self.setpoints = [], []
        self.node.create_subscription(FlightReference, topics.REFERENCE, self.references.append, topics.STREAM_QOS)
        self.node.create_subscription(FlightReference, topics.SETPOINT, self.setpoints.append, topics.LATCHED_QOS)
        self.sequence = 0

    def wait_for_reader(self, timeout_s: float = 30.0) -> None:
        deadline = time.monotonic() + timeout_s
        while self.state_pub.get_subscription_count() < 1 and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.05)
        assert self.state_pub.get_subscription_count() >= 1, "the shaper never subscribed to the state"
        self.spin_for(0.5)

    def send_state(self) -> None:
        msg = VehicleState()
        topics.set_stamp_nanoseconds(msg.header.stamp, self.sequence * PERIOD_NS)
        msg.sequence = self.sequence
        msg.altitude = 0.1
        self.state_pub.publish(msg)
        self.sequence += 1

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            rclpy.spin_once(self.node, timeout_sec=0.002)

    def fly(self, steps: int) -> None:
        for _ in range(steps):
            self.send_state()
            self.spin_for(0.004)
        self.spin_for(0.5)

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.try_shutdown()


def start_shaper(*params: str) -> subprocess.Popen:
    args = [SHAPER, "--ros-args", "-p", "mode:=slew"]
    for p in params:
        args += ["-p", p]
    return subprocess.Popen(args, env=child_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def stop(process: subprocess.Popen) -> str:
    process.terminate()
    return process.communicate(timeout=10)[0]


def by_stamp(references) -> dict[int, FlightReference]:
    return {topics.stamp_nanoseconds(r.header.stamp): r for r in references}


def test_a_schedule_is_followed_on_the_states_time_one_step_ahead(ros_domain):
    harness = Harness()
    # two entries: a roll step at 0 s, then roll back and a climb at 0.5 s (slew: 1 rad/s, 10 m/s)
    shaper = start_shaper("schedule:=[0.0, 0.3, 0.0, 0.0, 0.1, 0.5, 0.0, 0.0, 0.0, 2.0]")
    try:
        harness.wait_for_reader()
        harness.fly(100)
    finally:
        out = stop(shaper)
        harness.close()
    refs = by_stamp(harness.references)
    # one step ahead: every state k got the reference stamped k + 1 (the first state its own too)
    assert set(refs) >= {k * PERIOD_NS for k in range(101)}, out
    order = [topics.stamp_nanoseconds(r.header.stamp) for r in harness.references]
    assert order[:3] == [0, PERIOD_NS, 2 * PERIOD_NS], order[:5]
    roll = np.array([refs[k * PERIOD_NS].roll for k in range(101)])
    altitude = np.array([refs[k * PERIOD_NS].altitude for k in range(101)])
    # slewing at 1 rad/s (0.01 rad a step, the first on state 0) towards 0.3 rad, then back to 0
    # from the state stamped 0.5 s on; the climb at 10 m/s from there
    assert roll[10] == pytest.approx(0.11, abs=1e-9) and roll[30] == pytest.approx(0.3, abs=1e-9)
    assert roll[49] == pytest.approx(0.3, abs=1e-9) and roll[60] == pytest.approx(0.19, abs=1e-9)
    assert altitude[49] == pytest.approx(0.1, abs=1e-9) and altitude[60] == pytest.approx(1.2, abs=1e-9)
    assert refs[10 * PERIOD_NS].roll_rate == pytest.approx(1.0, abs=1e-9)
    # each entry published once on /sixton/setpoint, stamped when it began
    assert [(topics.stamp_nanoseconds(s.header.stamp), s.roll, s.altitude) for s in harness.setpoints] == \
        [(0, 0.3, 0.1), (50 * PERIOD_NS, 0.0, 2.0)]


def test_setpoints_from_the_topic_are_followed_and_nan_ones_ignored(ros_domain):
    harness = Harness()
    shaper = start_shaper()   # no schedule: /sixton/setpoint is the source
    try:
        harness.wait_for_reader()
        target = FlightReference()
        target.roll, target.altitude = 0.2, 0.1
        harness.setpoint_pub.publish(target)
        harness.spin_for(0.3)
        harness.fly(20)
        bad = FlightReference()
        bad.roll, bad.altitude = float("nan"), 5.0
        harness.setpoint_pub.publish(bad)
        harness.spin_for(0.3)
        harness.fly(20)
    finally:
        out = stop(shaper)
        harness.close()
    refs = by_stamp(harness.references)
    assert refs[20 * PERIOD_NS].roll == pytest.approx(0.2, abs=1e-9)
    last = refs[max(refs)]
    # the NaN setpoint changed nothing: still at the last valid one, not climbing
    assert last.roll == pytest.approx(0.2, abs=1e-9) and last.altitude == pytest.approx(0.1, abs=1e-9)
    assert all(np.isfinite([r.roll, r.pitch, r.yaw, r.altitude]).all() for r in harness.references)
    assert "ignored setpoint with NaN" in out, out


@pytest.mark.parametrize("schedule, message", [
    ("[0.0, 0.1, 0.0, 0.0]", "groups of 5"),
    ("[1.0, 0.1, 0.0, 0.0, 1.0, 0.5, 0.1, 0.0, 0.0, 1.0]", "times must increase"),
])
def test_a_bad_schedule_stops_the_shaper_naming_it(ros_domain, schedule, message):
    result = subprocess.run([SHAPER, "--ros-args", "-p", f"schedule:={schedule}"], env=child_env(),
                            capture_output=True, text=True, timeout=60)
    out = result.stdout + result.stderr
    assert result.returncode == 2 and "schedule" in out and message in out and "Traceback" not in out, out


@pytest.mark.parametrize("param, message", [("angle_kp:=[1.0, -2.0, 1.0]", "angle_kp"),
                                            ("climb_limit:=0.0", "climb_limit"),
                                            ("rate_kp:=[1.0, 2.0]", "rate_kp"),
                                            ("thrust_margin:=0.6", "thrust_margin"),
                                            ("design_voltage_v:=-1.0", "design_voltage_v")])
def test_bad_pid_gains_stop_the_node_naming_them(ros_domain, param, message):
    result = subprocess.run([PID, "--ros-args", "--params-file", PID_YAML, "-p", "autostart:=true", "-p", param],
                            env=child_env(), capture_output=True, text=True, timeout=60)
    out = result.stdout + result.stderr
    assert result.returncode == 2 and message in out and "Traceback" not in out, out
