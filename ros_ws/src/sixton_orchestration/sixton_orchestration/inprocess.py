"""A scenario flown in one process: the simulator, the reference shaper and the controller law
(the same objects the nodes wrap) stepped in the lockstep order of the ROS graph, without the
transport. Deterministic; a 30 s flight takes about a second.

The order per step k is the graph's: the simulator's state k; the shaper's reference stamped for
state k (it starts from the first state's attitude and altitude and steps once per state); the
controller's command answering (state k, reference k); the simulator advances with it.

The result is a sixton_tools RunData, so the report's metrics and figures work on it unchanged.
With ``bag_dir`` the flight is also written as the recorder writes a run through the stack
(sixton_tools.recording: the same topics, types and QoS metadata; each message filled by the
nodes' own functions, sixton_core.messages and sixton_sim.messages; stamped with sim time).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import yaml

from .scenario import CONTROLLER_NODE_KEYS as NODE_KEYS
from .scenario import Scenario


def _shaper_node_keys() -> set[str]:
    """The shaper node's parameters that are not its law's (sixton_core.reference_shaper), with rclpy's."""
    from sixton_core.controller_parameters import ROS_PARAMETERS
    from sixton_core.reference_shaper import SHAPER_NODE_PARAMETERS

    return {p.name for p in SHAPER_NODE_PARAMETERS} | set(ROS_PARAMETERS)


def _package_parameters(package: str, file_name: str, node_name: str) -> dict:
    from ament_index_python.packages import get_package_share_directory

    path = Path(get_package_share_directory(package)) / "config" / file_name
    return dict(yaml.safe_load(path.read_text())[node_name]["ros__parameters"])


def controller_parameters(scenario: Scenario) -> dict:
    """The controller node's parameters as it gets them: package YAML, then the scenario's block."""
    if scenario.controller == "mpc":
        return {**_package_parameters("sixton_mpc", "mpc.yaml", "sixton_mpc"), **scenario.mpc}
    return {**_package_parameters("sixton_baseline", "pid.yaml", "sixton_pid"), **scenario.pid}


def build_law(scenario: Scenario, vehicle, overrides: dict | None = None):
    """The scenario's control law (MpcController or CascadedPid), as its node would build it."""
    params = {**controller_parameters(scenario), **(overrides or {})}
    from sixton_core.constants import FAILSAFE_MV_SCALE

    scale = float(params.get("failsafe_mv_scale", FAILSAFE_MV_SCALE))
    law_params = {k: v for k, v in params.items() if k not in NODE_KEYS}
    if scenario.controller == "mpc":
        from sixton_mpc.parameters import build_controller

        return build_controller(vehicle, law_params, failsafe_mv_scale=scale)
    from sixton_baseline.pid import build_pid

    return build_pid(vehicle, law_params, failsafe_mv_scale=scale)


def build_shaper(scenario: Scenario):
    from sixton_core.reference_shaper import ReferenceShaper, shaper_settings_of

    params = {**_package_parameters("sixton_core", "shaper.yaml", "sixton_reference_shaper"), **scenario.shaper}
    node_keys = _shaper_node_keys()
    return ReferenceShaper(shaper_settings_of({k: v for k, v in params.items() if k not in node_keys}))


def build_simulator(scenario: Scenario, vehicle):
    from sixton_sim.simulator import Disturbances, Profile, SixtonSimulator

    disturbances = Disturbances(wind_up_mps=Profile.from_points(scenario.wind_up, "wind_up"),
                                wind_east_mps=Profile.from_points(scenario.wind_east, "wind_east"),
                                wind_north_mps=Profile.from_points(scenario.wind_north, "wind_north"),
                                turbulence_wind20_mps=scenario.turbulence_wind20_mps,
                                turbulence_seed=scenario.turbulence_seed,
                                battery_voltage_v=Profile.from_points(scenario.battery, "battery"),
                                altitude_noise_m=scenario.altitude_noise_m,
                                attitude_noise_rad=scenario.attitude_noise_rad, seed=scenario.noise_seed)
    return SixtonSimulator(vehicle, disturbances, command_delay_steps=scenario.command_delay_steps)


class FlightTimeoutError(RuntimeError):
    """The flight ran past its wall-clock deadline."""


def fly(scenario: Scenario, vehicle=None, law=None, law_overrides: dict | None = None,
        deadline_s: float | None = None, timings: dict | None = None, bag_dir: Path | None = None):
    """Fly ``scenario`` in process; returns a sixton_tools.run_data.RunData (bag: None).
    ``deadline_s``: a time.monotonic() past which the flight stops with FlightTimeoutError.
    ``timings``: filled with the wall time [s] spent in each phase (simulator, shaper,
    controller, solve: the part of controller spent in the solver, loop: the rest) and steps.
    ``bag_dir``: write the flight there as a rosbag2 MCAP directory (module docstring)."""
    from sixton_core.reference_shaper import as_state_reference
    from sixton_core.vehicle import VehicleParams, default_params_path

    vehicle = vehicle or VehicleParams.from_yaml(default_params_path())
    law = law or build_law(scenario, vehicle, law_overrides)
    sim = build_simulator(scenario, vehicle)
    shaper = build_shaper(scenario)
    steps = round(scenario.duration_s / sim.period_s)
    schedule = [(sp["time_s"], np.array([sp["roll"], sp["pitch"], sp["yaw"], sp["altitude"]]))
                for sp in scenario.setpoints]
    rec = _Recorder(steps + 1)
    bag = _BagRecorder(bag_dir, scenario, law, sim) if bag_dir is not None else None
    # the shaper's plan, as its node publishes it (FlightReference's plan_*), for the bag and for a
    # law that reads it (MpcSettings.tilt_preview); a plan shorter than the law reads is not given
    # to it, as the controller node does (which says so)
    published_steps = shaper.settings.plan_steps
    law_steps = getattr(law, "plan_steps", 0)
    plan_steps = published_steps if (bag is not None or law_steps) else 0
    law_reads_plan = 0 < law_steps <= published_steps
    if law_steps > published_steps:
        print(f"inprocess: tilt_preview: the shaper's plan has {published_steps} periods, the law reads {law_steps}: "
              "flying on the reference alone (raise the shaper's plan_steps)", file=sys.stderr)
    first = sim.measurement()
    shaper.reset([first.roll, first.pitch, first.yaw, first.altitude])
    target = None
    clock = time.perf_counter
    spent = dict.fromkeys(("simulator", "shaper", "controller", "solve"), 0.0)
    started = clock()
    try:
        for k in range(steps + 1):
            if deadline_s is not None and k % 100 == 0 and time.monotonic() > deadline_s:
                raise FlightTimeoutError(f"flight stopped at {k * sim.period_s:.2f} s of {scenario.duration_s} s: "
                                         "its wall-time budget ran out")
            t0 = clock()
            m = sim.measurement()
            t1 = clock()
            active = [v for t, v in schedule if t <= m.time_s + 1e-9]
            target = active[-1] if active else (target if target is not None else shaper.value)
            value, rate = shaper.step(target, sim.period_s)
            reference = as_state_reference(value, rate)
            plan = shaper.plan(target, plan_steps, sim.period_s) if plan_steps else None
            t2 = clock()
            if law_reads_plan:
                result = law.step(m.mpc_state(), reference, battery_voltage_v=m.battery_voltage_v, plan=plan)
            else:
                result = law.step(m.mpc_state(), reference, battery_voltage_v=m.battery_voltage_v)
            t3 = clock()
            rec.add(k, m, reference, target, result)
            if bag is not None:
                bag.add(k, m, value, rate, target, result, t3 - t2, plan, sim.period_s)
            t4 = clock()
            if k < steps:
                sim.step(result.mv)
            t5 = clock()
            spent["simulator"] += (t1 - t0) + (t5 - t4)
            spent["shaper"] += t2 - t1
            spent["controller"] += t3 - t2
            spent["solve"] += result.solve_time_s
    finally:
        if bag is not None:   # a flight stopped early: its bag is still closed and readable
            bag.close(k + 1)
    if timings is not None:
        total = clock() - started
        timings.update(spent, steps=steps + 1, total=total,
                       loop=total - spent["simulator"] - spent["shaper"] - spent["controller"])
    return rec.run_data(scenario, law)


class _BagRecorder:
    """The flight as the recorder's bag: per step the state (saying which command its step
    applied), the clock, the reference stamped for it, the command and the status answering it;
    the set-point when it changes; the simulator's status at the end."""

    def __init__(self, bag_dir: Path, scenario: Scenario, law, sim):
        # imported once per flight, not per step (the loop's cost is the campaigns' throughput)
        from rclpy.serialization import serialize_message
        from rosgraph_msgs.msg import Clock
        from sixton_core import messages, topics
        from sixton_msgs.msg import ControllerStatus, FlightReference, MotorCommand, SimulatorStatus, VehicleState
        from sixton_sim.messages import fill_vehicle_state
        from sixton_tools.recording import open_run_bag

        from .runner import controller_node_names

        self.bag = open_run_bag(Path(bag_dir))
        self._serialize, self._topics, self._messages = serialize_message, topics, messages
        self._fill_state = fill_vehicle_state
        self.source = controller_node_names(scenario, standby=False)["controller"]
        # one message of each kind, refilled every step (as the nodes do)
        self._state, self._clock, self._setpoint = VehicleState(), Clock(), FlightReference()
        self._reference, self._command = FlightReference(), MotorCommand()
        self._status, self._sim_status = ControllerStatus(), SimulatorStatus()
        self._status.controller, self._status.solver = scenario.controller, law.solver_name
        self._status.iteration_limit, self._status.iteration_bound = int(law.iteration_limit), int(law.iteration_bound)
        self.applied = ("", 0, sim.mv_min.copy())   # before the first command: idle
        self.target = None
        self._last_stamp = None

    def _write(self, topic: str, msg, stamp_ns: int) -> None:
        self.bag.write(topic, self._serialize(msg), stamp_ns)

    def add(self, k: int, m, value, rate, target, result, compute_time_s: float, plan=None,
            period_s: float = 0.0) -> None:
        topics, messages = self._topics, self._messages
        state = self._fill_state(self._state, m, k, *self.applied)
        stamp = topics.stamp_nanoseconds(state.header.stamp)
        self._write(topics.STATE, state, stamp)
        self._clock.clock = state.header.stamp
        self._write(topics.CLOCK, self._clock, stamp)
        if self.target is None or not np.array_equal(target, self.target):
            self.target = np.array(target, dtype=float)
            self._write(topics.SETPOINT, messages.fill_setpoint(self._setpoint, stamp, target), stamp)
        messages.fill_flight_reference(self._reference, stamp, value, rate)
        messages.fill_reference_plan(self._reference, *(plan if plan is not None else (np.empty((0, 4)),) * 2),
                                     period_s)
        self._write(topics.REFERENCE, self._reference, stamp)
        self._write(topics.MOTOR_COMMAND, messages.fill_command(self._command, state, self.source, result), stamp)
        self._write(topics.CONTROLLER_STATUS,
                    messages.fill_status(self._status, state, self.source, result, compute_time_s), stamp)
        self.applied = (self.source, k, np.array(result.mv, dtype=float))
        self._last_stamp = stamp

    def close(self, steps: int) -> None:
        if self._last_stamp is not None:
            status = self._sim_status
            self._topics.set_stamp_nanoseconds(status.header.stamp, self._last_stamp)
            status.mode, status.steps, status.commands_accepted = "lockstep", steps - 1, steps - 1
            self._write(self._topics.SIM_STATUS, status, self._last_stamp)
        self.bag.close()


class _Recorder:
    """Preallocated columns of one flight, turned into a RunData at the end."""

    STATE = ("roll", "pitch", "yaw", "altitude", "roll_rate", "pitch_rate", "yaw_rate", "climb_rate",
             "battery_voltage", "wind_east", "wind_north", "wind_up", "on_ground")
    # ControllerStatus's field names, as a bag's columns (run_data.py): polish_steps holds
    # ControlResult.exact_finish_steps (the recorded name is kept)
    STATUS = ("iterations", "polish_steps", "solve_time", "solver_status", "cost", "constraint_violation",
              "slack_attitude", "slack_terminal")

    def __init__(self, n: int):
        self.t = np.zeros(n)
        self.state = {k: np.zeros(n) for k in self.STATE}
        self.position = np.zeros((n, 3))
        self.orientation = np.zeros((n, 4))
        self.rotor_speed = np.zeros((n, 6))
        self.reference = np.zeros((n, 8))
        self.setpoint = np.zeros((n, 4))
        self.mv = np.zeros((n, 6))
        self.status = {k: np.zeros(n) for k in self.STATUS}
        self.flags = {k: np.zeros(n, dtype=bool) for k in ("failsafe_active", "saturated",
                                                            "within_certified_envelope")}

    def add(self, k: int, m, reference: np.ndarray, target: np.ndarray, result) -> None:
        self.t[k] = m.time_s
        x = m.mpc_state()
        for name, value in zip(self.STATE[:8], (x[0], x[2], x[4], x[6], x[1], x[3], x[5], x[7]), strict=True):
            self.state[name][k] = value
        self.state["battery_voltage"][k] = m.battery_voltage_v
        self.state["wind_east"][k], self.state["wind_north"][k], self.state["wind_up"][k] = m.wind_mps
        self.state["on_ground"][k] = m.on_ground
        self.position[k] = m.position_m
        w, xq, yq, zq = m.orientation_wxyz
        self.orientation[k] = (xq, yq, zq, w)
        self.rotor_speed[k] = m.rotor_speed_rpm
        self.reference[k] = reference
        self.setpoint[k] = target
        self.mv[k] = result.mv
        for name, value in zip(self.STATUS, (result.iterations, result.exact_finish_steps, result.solve_time_s,
                                             result.solver_status,
                                             result.cost, result.violation, result.slack_stage,
                                             result.slack_terminal), strict=True):
            self.status[name][k] = value
        self.flags["failsafe_active"][k] = bool(result.failsafe_reason)
        self.flags["saturated"][k] = result.saturated
        self.flags["within_certified_envelope"][k] = result.within_envelope

    def run_data(self, scenario: Scenario, law):
        from sixton_core.topics import stamped_seconds
        from sixton_tools.run_data import RunData, Series

        # the bag's time axis exactly (its header stamps), once per flight, not in the step loop
        self.t = np.array([stamped_seconds(t) for t in self.t])

        state = Series(self.t, dict(self.state))
        state.values["position"] = self.position
        state.values["orientation_xyzw"] = self.orientation
        state.values["rotor_speed_rpm"] = self.rotor_speed
        state.values["sequence"] = np.arange(len(self.t))
        names = ("roll", "roll_rate", "pitch", "pitch_rate", "yaw", "yaw_rate", "altitude", "climb_rate")
        reference = Series(self.t, {n: self.reference[:, i] for i, n in enumerate(names)})
        setpoint = Series(self.t, {n: self.setpoint[:, i] for i, n in enumerate(("roll", "pitch", "yaw", "altitude"))})
        status = Series(self.t, {**self.status, **self.flags})
        status.values["iteration_limit"] = np.full(len(self.t), float(law.iteration_limit))
        status.values["iteration_bound"] = np.full(len(self.t), float(law.iteration_bound))
        status.values["compute_time"] = np.full(len(self.t), np.nan)
        return RunData(bag=None, state=state, reference=reference, setpoint=setpoint,
                       command=Series(self.t, {"mv": self.mv}), status=status, controller=scenario.controller,
                       solver=law.solver_name, counts={})
