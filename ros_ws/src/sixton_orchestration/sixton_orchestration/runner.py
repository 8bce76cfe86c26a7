"""One run of a scenario: its ROS domain, the nodes as processes, the lifecycle transitions,
progress, the end, a clean stop, and what each process said on exit."""
from __future__ import annotations

import fcntl
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .processes import LaunchError, NodeSpec, ProcessGroup, fifo_refusal
from .scenario import Scenario, ScenarioError, typed_controller_block, typed_shaper_block

CONTROLLER_NODES = {"mpc": ("sixton_mpc", "mpc_node", "sixton_mpc", "mpc.yaml"),
                    "pid": ("sixton_baseline", "pid_node", "sixton_pid", "pid.yaml")}
DOMAIN_LOCK_DIR = Path(os.environ.get("SIXTON_DOMAIN_LOCK_DIR", "/tmp/sixton-ros-domains"))


class RunError(RuntimeError):
    """The run failed: a node died, a transition failed, or it did not finish in time."""


@dataclass
class RunResult:
    scenario: Scenario
    run_dir: Path
    bag_dir: Path
    domain: int
    wall_time_s: float
    exit_codes: dict[str, int]
    respawns: dict[str, int] = field(default_factory=dict)
    events: list[str] = field(default_factory=list)


class DomainLease:
    """An exclusive ROS_DOMAIN_ID for this run (a file lock per domain, so parallel runs on
    one host never share one). Domains 1..101 (0 is left to the user's own graph)."""

    def __init__(self, preferred: int | None = None):
        DOMAIN_LOCK_DIR.mkdir(parents=True, exist_ok=True)
        candidates = [preferred] if preferred is not None else \
            [1 + (os.getpid() + k) % 101 for k in range(101)]
        for domain in candidates:
            handle = open(DOMAIN_LOCK_DIR / f"{domain}.lock", "w")
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                handle.close()
                continue
            self.domain, self._handle = domain, handle
            return
        raise RunError("no free ROS domain (all of 1..101 are used by runs on this host)")

    def release(self) -> None:
        self._handle.close()


def _params_file(path: Path, node_name: str, params: dict) -> Path:
    path.write_text(yaml.safe_dump({node_name: {"ros__parameters": params}}, sort_keys=False))
    return path


def _share(package: str, name: str) -> Path:
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory(package)) / "config" / name


OFF_PATH_NICENESS = 10
CONTROL_PATH = ("sim", "controller", "standby")
OFF_PATH = ("recorder", "shaper", "rerun_bridge")
LOGGING = ("recorder", "rerun_bridge")   # the nodes that only read (wake_period_s)


@dataclass(frozen=True)
class Scheduling:
    """How a run's processes share the CPUs (scripts/bench_realtime.py --levers measures each).
    The control path is the simulator and the controller(s); off it: recorder, shaper, Rerun bridge."""

    off_path_niceness: int = OFF_PATH_NICENESS  # nice value of the off-path nodes
    fifo_priority: int = 0      # > 0: the control path under SCHED_FIFO at this priority (1..98)
    pin: bool = False           # control path on the last CPU, the off-path nodes on the others
    # > 0: the recorder and the Rerun bridge read in batches, waking at most once per this
    # period [s] (their wake_period_s parameter, sixton_core.hot_loop)
    logging_wake_period_s: float = 0.0

    def validate(self) -> None:
        if not (isinstance(self.off_path_niceness, int) and 0 <= self.off_path_niceness <= 19):
            raise RunError(f"scheduling off_path_niceness must be an int in 0..19, got {self.off_path_niceness!r}")
        if not (isinstance(self.fifo_priority, int) and 0 <= self.fifo_priority <= 98):
            raise RunError(f"scheduling fifo_priority must be an int in 0..98 (0: off), got {self.fifo_priority!r}")
        from sixton_core.hot_loop import WAKE_PERIOD
        from sixton_core.schema import check

        # the logging nodes' own schema of the parameter it becomes
        check({WAKE_PERIOD.name: self.logging_wake_period_s}, [WAKE_PERIOD], "scheduling logging_wake_period_s",
              error=RunError)
        if self.pin and len(os.sched_getaffinity(0)) < 2:
            raise RunError("scheduling pin needs at least 2 CPUs available to this process")

    def control_cpus(self) -> tuple[int, ...]:
        """The CPUs the control path is pinned to: the last one available; () when not pinned."""
        return (sorted(os.sched_getaffinity(0))[-1],) if self.pin else ()

    def apply(self, spec: NodeSpec) -> NodeSpec:
        """``spec`` with this scheduling (the simulator one priority above the controllers)."""
        from dataclasses import replace

        cpus = sorted(os.sched_getaffinity(0))
        if spec.label in OFF_PATH:
            batched = {"wake_period_s": float(self.logging_wake_period_s)} \
                if self.logging_wake_period_s and spec.label in LOGGING else {}
            return replace(spec, niceness=self.off_path_niceness, cpus=tuple(cpus[:-1]) if self.pin else (),
                           parameters={**spec.parameters, **batched})
        if spec.label in CONTROL_PATH:
            priority = self.fifo_priority + (1 if spec.label == "sim" and self.fifo_priority else 0)
            return replace(spec, fifo_priority=priority, cpus=self.control_cpus())
        return spec


STANDBY_SUFFIX = "_standby"


def controller_node_names(scenario: Scenario, standby: bool) -> dict[str, str]:
    """label -> node name of the run's controllers: "controller", and "standby" with a hot standby."""
    name = CONTROLLER_NODES[scenario.controller][2]
    return {"controller": name, **({"standby": name + STANDBY_SUFFIX} if standby else {})}


def node_specs(scenario: Scenario, run_dir: Path, bag_dir: Path, respawn_controller: bool,
               sim_params: dict | None = None, controller_netns: str | None = None,
               standby: bool = False) -> list[NodeSpec]:
    """The run's nodes with their parameter files (package YAML, then the run's overrides;
    ``sim_params``: more simulator parameters, e.g. a benchmark's timing_log_file; ``standby``:
    a second controller of the same law, node name + "_standby", fed the same states and
    references and commanding too: the simulator applies the primary's commands while it answers,
    the standby's once it does not)."""
    params = run_dir / "params"
    params.mkdir(parents=True, exist_ok=True)
    lockstep = scenario.mode == "lockstep"
    names = controller_node_names(scenario, standby)
    def flat(points):
        return [v for point in points for v in point]

    from sixton_core.schema import check
    from sixton_sim.settings import SIM_PARAMETERS

    sim_values = check({
        "mode": scenario.mode, "duration_s": scenario.duration_s, "wind_up_profile": flat(scenario.wind_up),
        "wind_east_profile": flat(scenario.wind_east), "wind_north_profile": flat(scenario.wind_north),
        "turbulence_wind20_mps": scenario.turbulence_wind20_mps, "turbulence_seed": scenario.turbulence_seed,
        "battery_profile": flat(scenario.battery), "altitude_noise_m": scenario.altitude_noise_m,
        "attitude_noise_rad": scenario.attitude_noise_rad, "noise_seed": scenario.noise_seed,
        "command_delay_steps": scenario.command_delay_steps,
        # recorder, shaper and the controllers: nobody misses the start
        "wait_for_subscribers": 2 + len(names),
        # and the controllers' commands reach the simulator from the start
        "wait_for_commanders": len(names),
        **({"primary_controller": names["controller"]} if standby else {}),
        **(sim_params or {})}, SIM_PARAMETERS, "simulator", error=ScenarioError)
    sim = _params_file(params / "sim.yaml", "sixton_sim", sim_values)
    shaper = _params_file(params / "shaper.yaml", "sixton_reference_shaper",
                          {**typed_shaper_block(scenario.shaper), "schedule": scenario.schedule_parameter()})
    package, exe, node_name, yaml_name = CONTROLLER_NODES[scenario.controller]
    block = scenario.mpc if scenario.controller == "mpc" else scenario.pid
    overrides = typed_controller_block(scenario.controller, block)
    # lockstep: answer each state with its own reference (deterministic); wall-time gaps there
    # are the orchestrator's and the machine's, not the vehicle's: a generous stale timeout
    overrides.setdefault("sync_reference", lockstep)
    if lockstep:
        overrides.setdefault("stale_timeout_s", 2.0)
    # the simulator and the recorder read every command and status from the first
    overrides.setdefault("wait_for_command_readers", 2)
    overrides.setdefault("wait_for_status_readers", 1)
    if standby and lockstep:
        # a standby that fell behind catches up on every state it missed
        overrides.setdefault("queue_depth", 100)
    controller = _params_file(params / "controller.yaml", node_name, overrides)
    package_yaml = _share(package, yaml_name)
    controllers = [NodeSpec("controller", package, exe, [package_yaml, controller], respawn=respawn_controller,
                            netns=controller_netns)]
    if standby:
        # the same files under the standby's node name (a parameter file is keyed by node name)
        shipped = yaml.safe_load(package_yaml.read_text())[node_name]["ros__parameters"]
        name = names["standby"]
        controllers.append(NodeSpec("standby", package, exe,
                                    [_params_file(params / "standby_package.yaml", name, shipped),
                                     _params_file(params / "standby.yaml", name, overrides),
                                     ], respawn=respawn_controller, netns=controller_netns,
                                    node_name=name))
    recorder = _params_file(params / "recorder.yaml", "sixton_recorder", {"output": str(bag_dir),
                                                                           "use_sim_time": True})
    return [
        # the recorder (deep queues) and the shaper (one step ahead) are off the loop's critical
        # path sim -> controller -> sim: a lower CPU priority lets that path have the 2 cores
        NodeSpec("recorder", "sixton_tools", "recorder", [recorder], niceness=OFF_PATH_NICENESS),
        NodeSpec("shaper", "sixton_core", "reference_shaper", [_share("sixton_core", "shaper.yaml"), shaper],
                 niceness=OFF_PATH_NICENESS),
        *controllers,
        NodeSpec("sim", "sixton_sim", "sim_node", [sim]),
    ]


class Orchestrator:
    """Drives one run; see run()."""

    def __init__(self, scenario: Scenario, run_dir: Path, respawn_controller: bool = True,
                 timeout_factor: float = 4.0, progress=print, domain: int | None = None,
                 live_view: dict | None = None, sim_params: dict | None = None,
                 controller_netns: str | None = None, standby: bool = False,
                 faults: list[tuple[float, float, str, int]] | None = None,
                 scheduling: Scheduling | None = None):
        self.scenario = scenario
        self.scheduling = scheduling or Scheduling()
        self.scheduling.validate()
        if self.scheduling.fifo_priority:
            refusal = fifo_refusal(self.scheduling.fifo_priority + 1)
            if refusal:
                raise RunError(f"SCHED_FIFO priority {self.scheduling.fifo_priority + 1} is not permitted here "
                               f"({refusal}): it needs root, CAP_SYS_NICE or an rtprio limit (ulimit -r); "
                               "run without a real-time priority")
        self.standby = standby  # a hot standby controller (node_specs)
        # (sim time [s], then wall time [s], node label, signal): sent once the run's sim time has
        # reached the first and the wall time after it has passed (tests and benchmarks kill or
        # stop a controller mid-flight; a hung controller stops lockstep's sim time, so a resume
        # waits in wall time); sim time as the orchestrator hears it
        self.faults = sorted(faults or [])
        self._due: list[tuple[float, str, int]] = []   # (wall time to send, label, signal)
        self.run_dir = run_dir
        self.bag_dir = run_dir / "bag"
        self.respawn_controller = respawn_controller
        self.timeout_factor = timeout_factor
        self.progress = progress
        self.preferred_domain = domain
        self.live_view = live_view  # rerun_bridge parameters, or None
        self.sim_params = sim_params
        self.controller_netns = controller_netns  # the flight computer in another network namespace
        self.events: list[str] = []

    # --- graph helpers (an rclpy node of the orchestrator's own) ------------------------
    def _wait(self, what: str, condition, timeout_s: float, group: ProcessGroup) -> None:
        import rclpy

        deadline = time.monotonic() + timeout_s
        while not condition():
            self._check_alive(group)
            if time.monotonic() > deadline:
                raise RunError(f"timed out after {timeout_s:.0f} s waiting for {what}")
            rclpy.spin_once(self.node, timeout_sec=0.05)

    def _check_alive(self, group: ProcessGroup, allow: tuple[str, ...] = ()) -> None:
        for node in group.exited():
            label = node.spec.label
            if label in allow or (label == "sim" and node.process.returncode == 0):
                continue  # the simulator ends the flight by exiting 0: _fly handles it
            if node.spec.respawn and node.respawns < node.spec.max_respawns:
                self._respawn(group, node)
                continue
            raise RunError(f"node '{label}' exited with code {node.process.returncode}; its log:\n"
                           f"{group.log_tail(label)}")

    def _respawn(self, group: ProcessGroup, node) -> None:
        label = node.spec.label
        code = node.process.returncode
        self.events.append(f"{label} exited with {code} at sim time {self.sim_time:.2f} s: respawned")
        self.progress(f"[orchestrator] {label} died (exit {code}): respawning in {node.spec.respawn_delay_s} s")
        time.sleep(node.spec.respawn_delay_s)
        started = time.monotonic()
        group.start(node.spec)
        if label in self.controller_names:
            self._bring_up_controller(group, label)
        self.progress(f"[orchestrator] {label} back after {time.monotonic() - started:.2f} s "
                      f"(sim time {self.sim_time:.2f} s)")

    def _call(self, service_type, name: str, request, answer_timeout_s: float, group: ProcessGroup,
              ready_timeout_s: float = 60.0):
        """One service call with a fresh client: wait (up to ready_timeout_s) until the service is
        there, then up to answer_timeout_s for the answer; None on either timeout. An answer can
        be lost: the server may reply before its reply writer has matched our reader (the DDS
        service discovery race; and a respawned node's service has the dead one's name, which DDS
        may match until its lease ends), so callers retry."""
        import rclpy

        client = self.node.create_client(service_type, name)
        try:
            deadline = time.monotonic() + ready_timeout_s
            while not client.service_is_ready():
                self._check_alive(group)
                if time.monotonic() > deadline:
                    return None
                rclpy.spin_once(self.node, timeout_sec=0.05)
            # up to 50 ms more for the reply path to match (the race above; not measured on its own)
            rclpy.spin_once(self.node, timeout_sec=0.05)
            future = client.call_async(request)
            deadline = time.monotonic() + answer_timeout_s
            while not future.done():
                self._check_alive(group)
                if time.monotonic() > deadline:
                    return None
                rclpy.spin_once(self.node, timeout_sec=0.05)
            return future.result()
        finally:
            self.node.destroy_client(client)

    def _lifecycle(self, node_name: str, transition_id: int, goal_state: int, group: ProcessGroup,
                   label: str = "controller") -> None:
        from lifecycle_msgs.srv import ChangeState, GetState

        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            request = ChangeState.Request()
            request.transition.id = transition_id
            # an unanswered request is asked again after 1 s (measured: about one first request in
            # two to a node that just started went unanswered); a slow transition is not repeated,
            # as get_state, served after it, then reports the goal state
            result = self._call(ChangeState, f"/{node_name}/change_state", request, 1.0, group,
                                ready_timeout_s=deadline - time.monotonic())
            if result is not None and result.success:
                return
            state = self._call(GetState, f"/{node_name}/get_state", GetState.Request(), 1.0, group,
                               ready_timeout_s=max(0.0, deadline - time.monotonic()))
            if state is not None and state.current_state.id == goal_state:
                return  # an earlier, retried request did it
            if result is not None and not result.success and state is not None:
                raise RunError(f"{node_name}: lifecycle transition {transition_id} failed; its log:\n"
                               f"{group.log_tail(label)}")
        raise RunError(f"{node_name}: lifecycle transition {transition_id} timed out")

    @property
    def controller_names(self) -> dict[str, str]:
        return controller_node_names(self.scenario, self.standby)

    def _bring_up_controller(self, group: ProcessGroup, label: str = "controller") -> None:
        from lifecycle_msgs.msg import State, Transition

        node_name = self.controller_names[label]
        self._lifecycle(node_name, Transition.TRANSITION_CONFIGURE, State.PRIMARY_STATE_INACTIVE, group, label)
        self._lifecycle(node_name, Transition.TRANSITION_ACTIVATE, State.PRIMARY_STATE_ACTIVE, group, label)

    # --- the run ------------------------------------------------------------------------
    def run(self) -> RunResult:
        lease = DomainLease(self.preferred_domain)
        os.environ["ROS_DOMAIN_ID"] = str(lease.domain)
        env = dict(os.environ)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        group = ProcessGroup(self.run_dir / "logs", env)
        import rclpy
        from rosgraph_msgs.msg import Clock
        from sixton_core import topics
        from sixton_msgs.msg import SimulatorStatus

        rclpy.init()
        self.node = rclpy.create_node("sixton_orchestrator")
        self.sim_time = 0.0

        def on_time(stamp):
            self.sim_time = max(self.sim_time, topics.stamp_seconds(stamp))

        lockstep = self.scenario.mode == "lockstep"
        # progress: in lockstep from the 1 Hz simulator status (a /clock reader would wake this
        # process at the loop's rate, on the loop's cores); in real time from /clock
        self.node.create_subscription(SimulatorStatus, topics.SIM_STATUS, lambda m: on_time(m.header.stamp),
                                      topics.LATCHED_QOS)
        if not lockstep:
            self.node.create_subscription(Clock, topics.CLOCK, lambda m: on_time(m.clock), topics.CLOCK_QOS)
        started = time.monotonic()
        exit_codes: dict[str, int] = {}
        try:
            specs = {s.label: self.scheduling.apply(s)
                     for s in node_specs(self.scenario, self.run_dir, self.bag_dir, self.respawn_controller,
                                         self.sim_params, self.controller_netns, self.standby)}
            self.progress(f"[orchestrator] {self.scenario.name}: {self.scenario.controller}, {self.scenario.mode}, "
                          f"{self.scenario.duration_s:.0f} s, ROS domain {lease.domain}, run dir {self.run_dir}")
            # lockstep: the simulator starts with the others (it holds its first state until every
            # reader is there and the controller answers); real time: only once the graph is up
            for label in ["recorder", "shaper", *self.controller_names] + (["sim"] if lockstep else []):
                group.start(specs[label])
            if self.live_view is not None:
                bridge = _params_file(self.run_dir / "params" / "rerun_bridge.yaml", "sixton_rerun_bridge",
                                      {**self.live_view, "use_sim_time": True})
                # off the control path like the recorder (it had no lower priority before the levers
                # of scripts/bench_realtime.py --levers were measured)
                group.start(self.scheduling.apply(NodeSpec("rerun_bridge", "sixton_tools", "rerun_bridge", [bridge])))
            for label in self.controller_names:
                self._bring_up_controller(group, label)
            readers = 2 + len(self.controller_names)
            self._wait("the recorder, shaper and controller to subscribe to the state",
                       lambda: self.node.count_subscribers(topics.STATE) >= readers, 60.0, group)
            if not lockstep:
                group.start(specs["sim"])
            self._fly(group)
            self.progress(f"[orchestrator] done: {self.scenario.duration_s:.1f} s of flight in "
                          f"{time.monotonic() - started:.1f} s wall")
        except LaunchError as exc:
            raise RunError(str(exc)) from None
        finally:
            order = [lb for lb in ("sim", "controller", "standby", "shaper", "rerun_bridge", "recorder")
                     if lb in group.nodes]
            exit_codes = group.stop_all(order=order) if group.nodes else {}
            self.node.destroy_node()
            rclpy.try_shutdown()
            lease.release()
        bad = {k: v for k, v in exit_codes.items() if v not in (0, -2)}
        report = ", ".join(f"{k} {v}" for k, v in exit_codes.items())
        self.progress(f"[orchestrator] exit codes: {report}")
        if bad:
            tails = "".join(f"\n--- {label} (exit {code}):\n{group.log_tail(label, 5)}" for label, code in bad.items())
            raise RunError(f"nodes did not stop cleanly ({bad}); logs in {self.run_dir / 'logs'}{tails}")
        return RunResult(self.scenario, self.run_dir, self.bag_dir, lease.domain, time.monotonic() - started,
                         exit_codes, {k: n.respawns for k, n in group.nodes.items()}, self.events)

    def _fly(self, group: ProcessGroup) -> None:
        import rclpy

        duration = self.scenario.duration_s
        realtime = self.scenario.mode == "realtime"
        wall_limit = (duration if realtime else 0) + duration * self.timeout_factor + 60.0
        start = time.monotonic()
        last_report = start
        while True:
            sim = group.nodes["sim"].process
            if sim.poll() is not None:
                if sim.returncode != 0:
                    raise RunError(f"the simulator exited with code {sim.returncode}; its log:\n"
                                   f"{group.log_tail('sim')}")
                return
            while self.faults and self.sim_time >= self.faults[0][0]:
                _, after_s, label, sig = self.faults.pop(0)
                self._due.append((time.monotonic() + after_s, label, sig))
            for due in [d for d in self._due if time.monotonic() >= d[0]]:
                self._due.remove(due)
                _, label, sig = due
                self.events.append(f"sent {signal.Signals(sig).name} to {label} at sim time {self.sim_time:.2f} s")
                self.progress(f"[orchestrator] {self.events[-1]}")
                group.signal(label, sig)
            self._check_alive(group, allow=("sim",))
            now = time.monotonic()
            if now - start > wall_limit:
                raise RunError(f"the run did not finish within {wall_limit:.0f} s of wall time "
                               f"(sim time {self.sim_time:.2f} s of {duration} s)")
            if (now - last_report > 2.0 and sys.stdout.isatty()) or now - last_report > 10.0:
                self.progress(f"[orchestrator] sim time {self.sim_time:6.2f} / {duration:.1f} s "
                              f"({self.sim_time / max(now - start, 1e-9):.1f}x real time)")
                last_report = now
            rclpy.spin_once(self.node, timeout_sec=0.05)
