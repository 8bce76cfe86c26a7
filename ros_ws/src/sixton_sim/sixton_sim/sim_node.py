"""sim_node: the nonlinear Sixton simulator as a ROS 2 node (thin: parameters and messages in and
out; the physics is sixton_sim.simulator).

Modes
  realtime  a wall-clock timer steps the vehicle every 10 ms with the latest command held.
  lockstep  one 10 ms step per motor command that answers the latest state (its
            state_sequence); deterministic and as fast as the loop allows. The state is
            re-sent if no answer comes within lockstep_resend_s of wall time.
Safe behaviour when commands stop (realtime): after command_timeout_s of sim time without a
valid command the simulated ESCs fall back to timeout_mv_scale x the 14 V hover trim, a slow
descent; SimulatorStatus.command_timeout_active reports it.
Hot standby: with several controllers commanding, one source's commands are applied at a time
(command_arbiter.py); every state says whose command its step applied (command_source).
"""
from __future__ import annotations

import sys
import time

from rclpy.duration import Duration
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sixton_core import topics
from sixton_core.node_runner import run_node
from sixton_core.schema import declare, guard_changes, refuse_unknown_overrides
from sixton_core.vehicle import VehicleConfigError, VehicleParams, default_params_path
from sixton_msgs.msg import MotorCommand, SimulatorStatus, VehicleState

from .command_arbiter import Command, CommandArbiter
from .messages import fill_vehicle_state
from .settings import PERTURBATIONS, SIM_PARAMETERS
from .simulator import CommandError, Disturbances, Profile, ProfileError, SixtonSimulator


class SimParameterError(ValueError):
    """A sim_node parameter is out of range or inconsistent."""


class SimNode(Node):
    def __init__(self):
        super().__init__("sixton_sim")
        declare(self, SIM_PARAMETERS)

        gp = self.get_parameter
        self.mode = gp("mode").value
        if self.mode not in ("realtime", "lockstep"):
            raise SimParameterError(f"parameter 'mode' must be 'realtime' or 'lockstep', got {self.mode!r}")
        params, path, period, substep = self._build_simulator()
        self.command_timeout_s = gp("command_timeout_s").value
        self.timeout_mv = gp("timeout_mv_scale").value * params.hover_mv(params.nominal_voltage_v)
        self.resend_s = gp("lockstep_resend_s").value
        self.duration_s = gp("duration_s").value
        self.wait_for_subscribers = gp("wait_for_subscribers").value
        self.wait_for_commanders = gp("wait_for_commanders").value
        self._connected = False
        self._connect_log_wall = time.monotonic()

        self.state_pub = self.create_publisher(VehicleState, topics.STATE, topics.PUBLISH_QOS)
        self.clock_pub = self.create_publisher(Clock, topics.CLOCK, topics.CLOCK_QOS)
        self.status_pub = self.create_publisher(SimulatorStatus, topics.SIM_STATUS, topics.LATCHED_QOS)
        self.command_sub = self.create_subscription(MotorCommand, topics.MOTOR_COMMAND, self.on_command,
                                                    topics.STREAM_QOS)

        self.arbiter = CommandArbiter(gp("primary_controller").value, gp("standby_takeover_s").value,
                                      gp("standby_takeover_lockstep_s").value, gp("standby_wait_s").value,
                                      max(1, gp("wait_for_commanders").value))
        self.applied_source, self.applied_sequence = "", 0   # whose command this step applies
        self._takeovers_logged = 0
        self.mv = self.sim.mv_min.copy()  # idle until commanded
        self.last_command_time_s = 0.0
        self.accepted = 0
        self.rejected = 0
        self.last_rejection = ""
        self.timeout_active = False
        self.sequence = 0
        self.last_publish_wall = 0.0
        self.state_msg = VehicleState()  # preallocated, refilled every step
        # timing: the wall time each state was first sent, and the answers' latency
        self.answered_sequence = -1
        self.state_sent_wall = time.perf_counter()
        self.sent_sequence = -1
        self.deadline_misses = 0
        self.last_latency_s = self.max_latency_s = 0.0
        self.fresh_latency_s = float("nan")
        self._open_timing_log()
        self.clock_msg = Clock()
        self.finished = False
        if self.mode == "realtime":
            self.create_timer(period, self.realtime_tick)
        else:
            self.create_timer(self.resend_s / 4, self.lockstep_watchdog)
        self.create_timer(1.0, self.publish_status)
        guard_changes(self, SIM_PARAMETERS, self.apply_parameter)
        refuse_unknown_overrides(self)
        self.publish_state()
        self.publish_status()
        self.get_logger().info(f"simulating the Sixton in {self.mode} mode, period {period * 1e3:.1f} ms, "
                               f"RK4 substep {substep * 1e3:.2f} ms, constants from {path}")

    def _build_simulator(self):
        """self.sim from the parameters (the vehicle file perturbed, the disturbance profiles):
        (vehicle, its file, period [s], substep [s]); SimParameterError naming a bad one."""
        gp = self.get_parameter
        path = gp("vehicle_params_file").value or str(default_params_path())
        params = VehicleParams.from_yaml(path).perturbed(**{k: gp(k).value for k in PERTURBATIONS})
        disturbances = Disturbances(
            wind_up_mps=Profile.from_points(list(gp("wind_up_profile").value), "wind_up_profile"),
            wind_east_mps=Profile.from_points(list(gp("wind_east_profile").value), "wind_east_profile"),
            wind_north_mps=Profile.from_points(list(gp("wind_north_profile").value), "wind_north_profile"),
            turbulence_wind20_mps=gp("turbulence_wind20_mps").value, turbulence_seed=gp("turbulence_seed").value,
            battery_voltage_v=Profile.from_points(list(gp("battery_profile").value), "battery_profile"),
            altitude_noise_m=gp("altitude_noise_m").value, attitude_noise_rad=gp("attitude_noise_rad").value,
            seed=gp("noise_seed").value)
        if min(disturbances.battery_voltage_v.values) <= 0:
            raise SimParameterError("parameter 'battery_profile': voltages must be > 0")
        period, substep = gp("period_s").value, gp("substep_s").value
        if substep > period:
            raise SimParameterError(f"parameter 'substep_s' ({substep}) must not exceed 'period_s' ({period})")
        self.sim = SixtonSimulator(params, disturbances, period_s=period, substep_s=substep,
                                   command_delay_steps=gp("command_delay_steps").value)
        return params, path, period, substep

    def _open_timing_log(self) -> None:
        """The per-step timing CSV (timing_log_file), opened with its header; none if empty."""
        gp = self.get_parameter
        self.timing_log_file = gp("timing_log_file").value
        # rows go to the file as they come (buffered): kept in memory, 10 min grew the process 10 MB
        try:
            self.timing_log = open(self.timing_log_file, "w") if self.timing_log_file else None
        except OSError as exc:
            raise SimParameterError(f"parameter 'timing_log_file': cannot write it ({exc})") from None
        self.wall_origin = self.first_step_wall = time.perf_counter()  # the latter: reset at step 0
        if self.timing_log:
            # the origin lets other processes' monotonic times (a benchmark's floor probe) be set beside it
            self.timing_log.write("# sequence [-], step start [s wall since start], latency of the command applied"
                                  " [s] (nan: none fresh), step + publish compute time [s]; wall origin "
                                  f"{self.wall_origin:.6f} s of time.perf_counter (CLOCK_MONOTONIC)\n"
                                  "sequence,wall_s,command_latency_s,compute_s\n")

    def apply_parameter(self, name: str, value) -> None:
        """A writable parameter changed while running (checked against SIM_PARAMETERS first)."""
        if name == "command_timeout_s":
            self.command_timeout_s = value
        elif name == "timeout_mv_scale":
            self.timeout_mv = value * self.sim.params.hover_mv(self.sim.params.nominal_voltage_v)
        elif name == "lockstep_resend_s":
            self.resend_s = value
        elif name == "duration_s":
            self.duration_s = value
        self.get_logger().info(f"parameter {name} set to {value}")

    # --- commands -------------------------------------------------------------------------
    def connected(self) -> bool:
        """Everyone the run expects reads our state (matched readers of the state publisher) and
        the controller's command writer has matched our reader (discovery is per direction: over a
        lossy link one side can match seconds before the other, and a flight started then is a
        vehicle left on the ground). The first time that holds, the current state is sent again:
        the readers that matched late (the recorder) get it too, and the next command answers
        that copy."""
        if self._connected:
            return True
        readers, writers = self.state_pub.get_subscription_count(), self.command_sub.get_publisher_count()
        if readers < self.wait_for_subscribers or writers < self.wait_for_commanders:
            if time.monotonic() - self._connect_log_wall > 5.0:
                self._connect_log_wall = time.monotonic()
                self.get_logger().info(f"waiting to fly: {readers}/{self.wait_for_subscribers} state readers, "
                                       f"{writers}/{self.wait_for_commanders} motor command writers matched")
            return False
        self._connected = True
        # the flight starts now: a controller's wait for state 0 counts from here (the hot
        # standby's takeover grace), not from the first sending seconds before
        self.state_sent_wall = time.perf_counter()
        if self.wait_for_subscribers:
            self.publish_state()
            return False
        return True

    def on_command(self, msg: MotorCommand) -> None:
        if not self.connected():
            return  # the run has not started: state 0 is re-sent until it has
        try:
            mv = SixtonSimulator.check_command(msg.mv)
        except CommandError as exc:
            self.reject(str(exc))
            return
        self.accepted += 1
        self.arbiter.receive(Command(msg.source, msg.state_sequence, mv, self.sim.time_s))
        if self.mode == "lockstep":
            self.lockstep_choose()
        else:
            chosen = self.arbiter.active_command()
            if chosen is not None and chosen.source == msg.source:
                self.apply(chosen)  # the active controller's newest command acts at once

    def lockstep_choose(self) -> None:
        """Apply and step if a command answers the current state (the arbiter says whose)."""
        chosen = self.arbiter.choose_lockstep(self.sequence, time.perf_counter() - self.state_sent_wall)
        if chosen is not None:
            self.apply(chosen)
            self.advance()

    def apply(self, command: Command) -> None:
        if command.state_sequence == self.sequence and self.answered_sequence != self.sequence:
            self.answered_sequence = self.sequence
            self.fresh_latency_s = self.last_latency_s = time.perf_counter() - self.state_sent_wall
            self.max_latency_s = max(self.max_latency_s, self.last_latency_s)
        for old, new in self.arbiter.takeovers[self._takeovers_logged:]:
            self.get_logger().warning(f"controller '{new}' took over from '{old}' at sim time {self.sim.time_s:.2f} s")
        self._takeovers_logged = len(self.arbiter.takeovers)
        self.applied_source, self.applied_sequence = command.source, command.state_sequence
        self.mv = command.mv
        self.last_command_time_s = self.sim.time_s
        if self.timeout_active:
            self.timeout_active = False
            self.publish_status()

    def reject(self, reason: str) -> None:
        self.rejected += 1
        self.last_rejection = reason
        self.get_logger().warning(f"ignored motor command #{self.rejected}: {reason}",
                                  throttle_duration_sec=1.0)
        self.publish_status()

    # --- stepping ---------------------------------------------------------------------------
    def realtime_tick(self) -> None:
        if not self.connected():
            self.last_command_time_s = self.sim.time_s
            return
        chosen = self.arbiter.choose_realtime(self.sequence, self.sim.period_s)
        applied = (self.applied_source, self.applied_sequence)
        if chosen is not None and (chosen.source, chosen.state_sequence) != applied:
            self.apply(chosen)
        if self.sim.time_s - self.last_command_time_s > self.command_timeout_s:
            if not self.timeout_active:
                self.timeout_active = True
                self.get_logger().warning("no motor command: ESC fallback to a slow descent")
                self.publish_status()
            self.mv = self.timeout_mv
            self.applied_source = ""
        if self.accepted and self.answered_sequence != self.sequence:
            self.deadline_misses += 1  # stepping on with an older command (or the fallback)
        self.advance()

    def lockstep_watchdog(self) -> None:
        self.lockstep_choose()  # a standby's answer, once the active controller is late
        if time.monotonic() - self.last_publish_wall > self.resend_s:
            self.publish_state()  # lost, or nobody listened yet: ask again

    def advance(self) -> None:
        if self.finished:
            return
        started = time.perf_counter()
        if self.sequence == 0:
            self.first_step_wall = started
        self.sim.step(self.mv)
        self.sequence += 1
        self.publish_state()
        if self.timing_log:
            self.timing_log.write(f"{self.sequence - 1},{started - self.wall_origin:.6f},{self.fresh_latency_s:.6e},"
                                  f"{time.perf_counter() - started:.6e}\n")
        self.fresh_latency_s = float("nan")
        if self.duration_s and self.sim.time_s >= self.duration_s - 1e-9:
            self.finished = True
            self.publish_status()
            flight_wall_s = time.perf_counter() - self.first_step_wall
            self.get_logger().info(f"duration {self.duration_s} s reached after {flight_wall_s:.2f} s of wall time "
                                   f"({self.duration_s / flight_wall_s:.1f}x real time), "
                                   f"{self.deadline_misses} deadline misses")

    def publish_state(self) -> None:
        msg = fill_vehicle_state(self.state_msg, self.sim.measurement(), self.sequence, self.applied_source,
                                 self.applied_sequence, self.mv)
        # the state first: it is the loop's critical path, /clock wakes every node
        self.state_pub.publish(msg)
        if self.sent_sequence != self.sequence:  # a re-send keeps the first sending time
            self.sent_sequence, self.state_sent_wall = self.sequence, time.perf_counter()
        self.clock_msg.clock = msg.header.stamp
        self.clock_pub.publish(self.clock_msg)
        self.last_publish_wall = time.monotonic()

    def publish_status(self) -> None:
        s = SimulatorStatus()
        s.header.stamp = self.state_msg.header.stamp
        s.mode = self.mode
        s.steps = self.sim.steps
        s.commands_accepted = self.accepted
        s.commands_rejected = self.rejected
        s.last_rejection_reason = self.last_rejection
        s.command_timeout_active = self.timeout_active
        s.command_age = self.sim.time_s - self.last_command_time_s
        s.deadline_misses = self.deadline_misses
        s.last_command_latency = self.last_latency_s
        s.max_command_latency = self.max_latency_s
        self.max_latency_s = 0.0
        self.status_pub.publish(s)

    def close_timing_log(self) -> None:
        if self.timing_log:
            self.timing_log.close()


FINAL_ACK_TIMEOUT_S = 15.0  # the readers' last chance to catch up at the end of a run [s]


def _fly(node: SimNode, loop) -> None:
    loop.spin_until(lambda: node.finished)
    if node.finished:
        # Every state must reach every reader (the recorder) before the writer goes away: what a
        # reader has not acknowledged when this process exits is lost without a DDS lost-sample
        # event. A recorder that fell 2000 steps behind needed more than the 2 s this waited
        # before: tests/test_faults.py then found 17 states missing beyond the ones reported lost.
        # In a normal run every reader is up to date and this returns at once.
        deadline = time.monotonic() + FINAL_ACK_TIMEOUT_S
        for pub in (node.state_pub, node.status_pub, node.clock_pub):
            pub.wait_for_all_acked(Duration(seconds=max(0.0, deadline - time.monotonic())))


def main(args=None) -> int:
    return run_node(SimNode, "sim_node", (SimParameterError, VehicleConfigError, ProfileError), spin=_fly,
                    on_exit=SimNode.close_timing_log, init_kwargs={"args": args})


if __name__ == "__main__":
    sys.exit(main())
