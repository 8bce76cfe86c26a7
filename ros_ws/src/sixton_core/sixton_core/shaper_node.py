"""reference_shaper node: raw setpoint (/sixton/setpoint) -> shaped reference with rates
(/sixton/reference), one step per VehicleState so that it runs on the simulator's time and
stays deterministic in lockstep. Starts from the vehicle's current attitude and altitude.

One step ahead: the reference depends on time only (schedule, limits), not on the state, so on
state k the node publishes the reference stamped for state k + 1 (and, on the first state, the
one for state k too). The controller then finds each state's reference already waiting: the
shaper is off the critical path of the loop (sim -> controller -> sim), which in lockstep is
one DDS hop less per step."""
from __future__ import annotations

import itertools
import sys

import numpy as np
from rclpy.node import Node
from sixton_msgs.msg import FlightReference, VehicleState

from . import topics
from .messages import fill_flight_reference, fill_reference_plan, fill_setpoint
from .node_runner import run_node
from .reference_shaper import (
    SHAPER_LAW_PARAMETERS,
    SHAPER_PARAMETERS,
    ReferenceShaper,
    ShaperConfigError,
    shaper_settings_of,
)
from .schema import declare, refuse_unknown_overrides


class ShaperNode(Node):
    def __init__(self):
        super().__init__("sixton_reference_shaper")
        declare(self, SHAPER_PARAMETERS)
        refuse_unknown_overrides(self)
        gp = self.get_parameter
        self.shaper = ReferenceShaper(shaper_settings_of({p.name: gp(p.name).value for p in SHAPER_LAW_PARAMETERS},
                                                         self.get_name()))
        self.dt = gp("sample_time_s").value
        self.schedule = parse_schedule(list(gp("schedule").value))
        self.target = None
        self.started = False
        self.last_sequence = None
        self.dt_ns = round(self.dt * 1e9)
        self.next_stamp_ns = None
        # the last two references published (previous, newest), reused: no per-step allocation
        self.outs = [FlightReference(), FlightReference()]
        for out in self.outs:
            out.header.frame_id = "world"
        self.pub = self.create_publisher(FlightReference, topics.REFERENCE, topics.PUBLISH_QOS)
        if self.schedule:
            # the schedule is the setpoint source; it is published for the record and for viewers
            self.setpoint_pub = self.create_publisher(FlightReference, topics.SETPOINT, topics.LATCHED_QOS)
            self.schedule_index = -1
        else:
            self.create_subscription(FlightReference, topics.SETPOINT, self.on_setpoint, topics.LATCHED_QOS)
        self.create_subscription(VehicleState, topics.STATE, self.on_state, topics.STREAM_QOS)
        self.get_logger().info(f"shaping references: {self.shaper.settings.mode}")

    def on_setpoint(self, msg: FlightReference) -> None:
        target = np.array([msg.roll, msg.pitch, msg.yaw, msg.altitude])
        if not np.all(np.isfinite(target)):
            self.get_logger().warning(f"ignored setpoint with NaN/inf: {target.tolist()}")
            return
        self.target = target

    def on_state(self, msg: VehicleState) -> None:
        if msg.sequence == self.last_sequence:
            # the simulator re-sent a state nobody answered yet (lockstep): same references again
            for out in self.outs:
                self.pub.publish(out)
            return
        self.last_sequence = msg.sequence
        stamp_ns = topics.stamp_nanoseconds(msg.header.stamp)
        if not self.started:
            here = np.array([msg.roll, msg.pitch, msg.yaw, msg.altitude])
            if not np.all(np.isfinite(here)):
                return
            self.shaper.reset(here)
            self.started = True
        if stamp_ns != self.next_stamp_ns:
            # the first state, or one we did not foresee (a restarted simulator, a replay): its
            # own reference first
            self.outs[1] = self.shape(stamp_ns, self.outs[1])
            self.pub.publish(self.outs[1])
        # the reference for the next state, stamped as the simulator will stamp it
        self.next_stamp_ns = stamp_ns + self.dt_ns
        self.outs.reverse()
        self.outs[1] = self.shape(self.next_stamp_ns, self.outs[1])
        self.pub.publish(self.outs[1])

    def shape(self, stamp_ns: int, out: FlightReference) -> FlightReference:
        """One shaper step on the time stamp_ns [ns]; fills and returns out."""
        if self.schedule:
            self.follow_schedule(stamp_ns)
        target = self.target if self.target is not None else self.shaper.value
        value, rate = self.shaper.step(target, self.dt)
        fill_flight_reference(out, stamp_ns, value, rate)
        if self.shaper.settings.plan_steps:
            fill_reference_plan(out, *self.shaper.plan(target, self.shaper.settings.plan_steps, self.dt), self.dt)
        return out

    def follow_schedule(self, stamp_ns: int) -> None:
        t = stamp_ns * 1e-9
        index = max((i for i, (start, _) in enumerate(self.schedule) if start <= t + 1e-9), default=-1)
        if index != self.schedule_index and index >= 0:
            self.schedule_index = index
            self.target = self.schedule[index][1]
            self.setpoint_pub.publish(fill_setpoint(FlightReference(), stamp_ns, self.target))


def parse_schedule(flat: list[float]) -> list[tuple[float, np.ndarray]]:
    """[(t, [roll, pitch, yaw, altitude]), ...] from the flat parameter; [] for "no schedule"."""
    if len(flat) <= 1:
        return []
    if len(flat) % 5:
        raise ShaperConfigError(f"parameter 'schedule' needs groups of 5 numbers (t, roll, pitch, yaw, altitude), "
                                f"got {len(flat)}")
    entries = [(flat[i], np.array(flat[i + 1:i + 5], dtype=float)) for i in range(0, len(flat), 5)]
    times = [t for t, _ in entries]
    increasing = all(b > a for a, b in itertools.pairwise(times))
    if not increasing or not all(np.all(np.isfinite(v)) for _, v in entries):
        raise ShaperConfigError(f"parameter 'schedule': times must increase and values be finite, got {flat}")
    return entries


def main(args=None) -> int:
    return run_node(ShaperNode, "reference_shaper", (ShaperConfigError,), init_kwargs={"args": args})


if __name__ == "__main__":
    sys.exit(main())
