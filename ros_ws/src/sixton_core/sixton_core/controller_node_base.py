"""What the MPC node and the PID node share: a managed (lifecycle) node that answers every
VehicleState with a MotorCommand and a ControllerStatus, and the failsafe rules.

Lifecycle: configure validates the parameters and builds the control law (a bad parameter fails
the transition with a message naming it), activate starts commanding, deactivate stops,
cleanup forgets the law. With ``autostart:=true`` the node configures and activates itself.

Failsafe: a state with NaN/inf, a state whose stamp is older than ``stale_timeout_s`` against
the node's clock, or no state for ``stale_timeout_s`` of wall time (default 3 periods) makes the
node command the law's failsafe (97 % of the hover trim: a slow level descent) and say why in
ControllerStatus.failsafe_reason.
"""
from __future__ import annotations

import sys
import time

from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, State, TransitionCallbackReturn
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sixton_msgs.msg import ControllerStatus, FlightReference, MotorCommand, VehicleState

from . import messages, topics
from .control_result import iteration_bound_text
from .controller_parameters import CONTROLLER_NODE_PARAMETERS
from .messages import fill_command, fill_status
from .node_runner import run_node
from .pairing import StateReferencePairing
from .schema import declare, refuse_unknown_overrides


class ControllerNodeBase(LifecycleNode):
    """Subclasses set ``controller_name`` and ``load_vehicle`` (path, "" for the installed default ->
    the vehicle constants) and implement declare_law_parameters() and build_law()."""

    controller_name = ""
    load_vehicle = None

    def __init__(self, node_name: str):
        super().__init__(node_name)
        declare(self, CONTROLLER_NODE_PARAMETERS)
        self.declare_law_parameters()
        refuse_unknown_overrides(self)
        self.law = None
        self._plan_problem = ""   # the last plan problem said (tilt_preview)
        self.active = False
        self.pairing = StateReferencePairing(sync=False)
        self.last_state = None
        self.last_state_wall = None
        self._pubs, self._subs, self._timer = [], [], None
        self._command = MotorCommand()
        self._arrival_wall = time.perf_counter()
        self._status = ControllerStatus()
        self._status.controller = self.controller_name
        # the source the simulator's arbiter tells a hot standby's commands from the primary's by
        self._source = self.get_name()

    # --- subclass interface -----------------------------------------------------------------
    def declare_law_parameters(self) -> None:
        raise NotImplementedError

    def build_law(self, vehicle, failsafe_mv_scale: float):
        """Return an object with step(x, r) -> ControlResult, failsafe(reason) -> ControlResult,
        and attributes solver_name, iteration_limit, iteration_bound."""
        raise NotImplementedError

    # --- lifecycle --------------------------------------------------------------------------
    def on_configure(self, state: State) -> TransitionCallbackReturn:
        try:
            vehicle = type(self).load_vehicle(self.get_parameter("vehicle_params_file").value)
            self.law = self.build_law(vehicle, self.get_parameter("failsafe_mv_scale").value)
        # every configuration error of the laws and the constants is a ValueError; building a law
        # can also fail outside the parameters (the MPC's generated step: no C compiler, its
        # CodegenError a RuntimeError; a file it cannot write): each a line, not a silent failure
        except (ValueError, RuntimeError, OSError) as exc:
            self.get_logger().error(f"configure failed: {exc}")
            return TransitionCallbackReturn.FAILURE
        self.stale_timeout_s = self.get_parameter("stale_timeout_s").value
        self.sync_reference = self.get_parameter("sync_reference").value
        self.wait_for_readers = (self.get_parameter("wait_for_command_readers").value,
                                 self.get_parameter("wait_for_status_readers").value)
        # a replay may deliver one stream up to a queue's depth ahead of the other
        self.pairing = StateReferencePairing.for_queue_depth(self.sync_reference,
                                                             self.get_parameter("queue_depth").value)
        # The recorder needs these writers' deep history to catch up after a stall. A stopped
        # simulator (a reliable reader that no longer acknowledges) can hold such a writer up:
        # the heartbeat period in scripts/fastdds_localhost.xml is chosen so that it does not
        # (tests/test_mpc_node.py's failsafe test; scripts/repeat_test.py repeats it).
        self._cmd_pub = self.create_lifecycle_publisher(MotorCommand, topics.MOTOR_COMMAND, topics.PUBLISH_QOS)
        self._status_pub = self.create_lifecycle_publisher(ControllerStatus, topics.CONTROLLER_STATUS,
                                                           topics.PUBLISH_QOS)
        qos = QoSProfile(depth=self.get_parameter("queue_depth").value, reliability=ReliabilityPolicy.RELIABLE)
        self._subs = [self.create_subscription(VehicleState, topics.STATE, self.on_state, qos),
                      self.create_subscription(FlightReference, topics.REFERENCE, self.on_reference, qos)]
        self._status.solver = self.law.solver_name
        self._status.iteration_limit = int(self.law.iteration_limit)
        self._status.iteration_bound = int(self.law.iteration_bound)
        self.get_logger().info(f"configured: {self.controller_name} ({self.law.solver_name or 'no solver'})")
        if self.law.iteration_bound:
            # GPAD's complexity estimate over the operating envelope, beside the cap actually used
            self.get_logger().info(
                f"certified iteration bound {iteration_bound_text(self.law.iteration_bound)} over the "
                f"operating envelope "
                f"(dual bound {self.law.dual_bound:.4g}); iteration cap {self.law.iteration_limit}"
                + (": the cap is below the certified bound, so a solve may stop before the theory "
                   "guarantees eps" if self.law.iteration_limit < self.law.iteration_bound else ""))
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: State) -> TransitionCallbackReturn:
        self.active = True
        self.last_state_wall = time.monotonic()
        if self.stale_timeout_s > 0:
            # steady clock: with use_sim_time a paused simulator also stops ROS time
            self._timer = self.create_timer(self.stale_timeout_s / 3, self.watchdog,
                                            clock=Clock(clock_type=ClockType.STEADY_TIME))
        return super().on_activate(state)

    def on_deactivate(self, state: State) -> TransitionCallbackReturn:
        self.active = False
        if self._timer is not None:
            self.destroy_timer(self._timer)
            self._timer = None
        return super().on_deactivate(state)

    def on_cleanup(self, state: State) -> TransitionCallbackReturn:
        for sub in self._subs:
            self.destroy_subscription(sub)
        self._subs = []
        self.destroy_lifecycle_publisher(self._cmd_pub)
        self.destroy_lifecycle_publisher(self._status_pub)
        self.law = None
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: State) -> TransitionCallbackReturn:
        self.active = False
        return TransitionCallbackReturn.SUCCESS

    # --- data -------------------------------------------------------------------------------
    def on_reference(self, msg: FlightReference) -> None:
        reference = (topics.reference_vector(msg), self._plan_of(msg))
        for state, ref in self.pairing.add_reference(topics.stamp_nanoseconds(msg.header.stamp), reference):
            self.answer(state, ref)

    def _plan_of(self, msg: FlightReference):
        """The reference's plan (values, rates) as the law reads it (law.plan_steps periods of its
        sample time), or None: the law reads none, or this one does not fit (said once, then the
        law flies on the reference alone)."""
        need = getattr(self.law, "plan_steps", 0) if self.law is not None else 0
        if not need:
            return None
        try:
            plan = messages.reference_plan(msg)
        except ValueError as exc:
            plan, problem = None, str(exc)
        else:
            problem = "" if plan is not None else "the reference carries no plan (shaper parameter plan_steps 0?)"
            period = self.law.settings.sample_time_s
            if plan is not None and len(plan[0]) < need:
                problem = (f"the reference's plan has {len(plan[0])} periods, the law reads {need}: raise the "
                           f"shaper's parameter plan_steps")
            elif plan is not None and abs(plan[2] - period) > 1e-9:
                problem = f"the reference's plan_period_s is {plan[2]} s, the law's sample time {period} s"
        if problem:
            if problem != self._plan_problem:
                self.get_logger().warning(f"tilt_preview: {problem}; flying on the reference alone")
                self._plan_problem = problem
            return None
        self._plan_problem = ""
        return plan[0], plan[1]

    def on_state(self, msg: VehicleState) -> None:
        if not self.active:
            return
        self.last_state = msg
        self.last_state_wall = time.monotonic()
        self._arrival_wall = time.perf_counter()
        released = self.pairing.released_on_overflow
        for state, ref in self.pairing.add_state(topics.stamp_nanoseconds(msg.header.stamp), msg):
            self.answer(state, ref)
        if self.pairing.released_on_overflow > released:
            self.get_logger().warning(
                f"{self.pairing.released_on_overflow} states answered with the latest reference: more than "
                f"{self.pairing.max_waiting} waited for their own (queue_depth)", throttle_duration_sec=1.0)

    def _readers_matched(self) -> bool:
        if self.wait_for_readers is not None:
            commands, statuses = self._cmd_pub.get_subscription_count(), self._status_pub.get_subscription_count()
            if commands < self.wait_for_readers[0] or statuses < self.wait_for_readers[1]:
                self.get_logger().info(f"waiting to answer: {commands}/{self.wait_for_readers[0]} command readers, "
                                       f"{statuses}/{self.wait_for_readers[1]} status readers matched",
                                       throttle_duration_sec=2.0)
                return False
            self.wait_for_readers = None   # matched once: from now on, answer
        return True

    def answer(self, msg: VehicleState, reference) -> None:
        if not self._readers_matched():
            return
        if self.pairing.is_resend(msg.sequence) and not self._status.failsafe_active:
            # a re-sent state (lockstep): the same answer again, the law does not step twice
            self._cmd_pub.publish(self._command)
            self._status_pub.publish(self._status)
            return
        age = self.get_clock().now().nanoseconds * 1e-9 - topics.stamp_seconds(msg.header.stamp)
        if self.stale_timeout_s > 0 and age > self.stale_timeout_s:
            result = self.law.failsafe(f"state stale: {age:.3f} s old")
        elif reference is None:
            result = self.law.failsafe("no reference received yet")
        else:
            if msg.command_source and msg.command_source != self._source:
                # the step applied another controller's command (this one is a hot standby): the
                # law tracks it, so that nothing of it winds up against commands that never acted
                self.law.track(msg.command_mv)
            r, plan = reference
            if plan is None:
                result = self.law.step(topics.state_vector(msg), r, battery_voltage_v=msg.battery_voltage)
            else:
                result = self.law.step(topics.state_vector(msg), r, battery_voltage_v=msg.battery_voltage, plan=plan)
        self.publish(msg, result)

    def watchdog(self) -> None:
        if not self.active or self.last_state_wall is None:
            return
        gap = time.monotonic() - self.last_state_wall
        if self.pairing.waiting and gap > self.stale_timeout_s / 2:
            # the references for these states did not come: answer them with the latest one
            self.get_logger().warning("reference for the state did not arrive: using the latest",
                                      throttle_duration_sec=1.0)
            for state, ref in self.pairing.take_waiting():
                self.answer(state, ref)
            return
        if gap > self.stale_timeout_s:
            result = self.law.failsafe(f"no state for {gap:.3f} s")
            if self.last_state is not None:
                self.publish(self.last_state, result)
            else:
                self.publish(VehicleState(), result)

    def publish(self, state: VehicleState, result) -> None:
        cmd = fill_command(self._command, state, self._source, result)
        st = fill_status(self._status, state, self._source, result, time.perf_counter() - self._arrival_wall)
        if result.failsafe_reason:
            self.get_logger().warning(f"failsafe: {result.failsafe_reason}", throttle_duration_sec=1.0)
        elif self.law.iteration_bound and not result.within_envelope:
            self.get_logger().warning("outside the operating envelope: the certified iteration bound does not "
                                      "cover this step (envelope_* parameters)", throttle_duration_sec=1.0)
        self._cmd_pub.publish(cmd)
        self._status_pub.publish(st)
        self.pairing.mark_answered(state.sequence)


def _autostart_then_spin(node: ControllerNodeBase, loop) -> int:
    if node.get_parameter("autostart").value:
        if node.trigger_configure() != TransitionCallbackReturn.SUCCESS:
            print(f"{node.get_name()}: configuration failed (see the error above)", file=sys.stderr)
            return 2
        node.trigger_activate()
    loop.spin_until()
    return 0


def run(node_class, args=None) -> int:
    """main() of a controller node: init, optional autostart, spin, clean shutdown, exit code."""
    return run_node(node_class, node_class.__name__, spin=_autostart_then_spin, init_kwargs={"args": args})
