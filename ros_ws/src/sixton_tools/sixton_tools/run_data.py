"""A recorded run as numpy arrays (decoded from the bag's own ros2msg schemas with
mcap-ros2-support), for the Rerun view, the report and the tests.

Time axis: the simulator time of each message's header stamp [s]."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory
from sixton_core.topics import stamp_seconds

from .bag import BagError, read_bag

STATE_FIELDS = ("roll", "pitch", "yaw", "altitude", "roll_rate", "pitch_rate", "yaw_rate", "climb_rate",
                "battery_voltage")


@dataclass
class Series:
    t: np.ndarray                      # [s], sim time
    values: dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, key: str) -> np.ndarray:
        return self.values[key]

    def __len__(self) -> int:
        return len(self.t)


@dataclass
class RunData:
    bag: Path
    state: Series                      # STATE_FIELDS + position (n,3), orientation_xyzw (n,4), rotor_speed_rpm
    reference: Series                  # roll, pitch, yaw, altitude and rates (shaped)
    setpoint: Series                   # roll, pitch, yaw, altitude (raw)
    command: Series                    # mv (n, 6) [(RPS)^2]
    status: Series                     # iterations, solve_time, solver_status, failsafe_active, cost, ...
    controller: str
    solver: str
    counts: dict[str, int]


def _decoders():
    factory = DecoderFactory()
    cache = {}

    def decode(msg):
        fn = cache.get(msg.type_name)
        if fn is None:
            # the factory caches by schema id: one id per type
            fn = cache[msg.type_name] = factory.decoder_for(
                "cdr", Schema(id=len(cache) + 1, name=msg.type_name, encoding="ros2msg",
                              data=msg.schema_text.encode()))
        return fn(msg.data)

    return decode


def _stamp(msg) -> float:
    return stamp_seconds(msg.header.stamp)


def load_run(bag: str | Path, recover: bool = False) -> RunData:
    """Decode a run's bag (a run directory, its bag/ directory, or an .mcap file); a bag whose
    schemas or messages are corrupt raises BagError."""
    try:
        return _load_run(Path(bag), recover)
    except (AttributeError, TypeError, ValueError, IndexError) as exc:
        raise BagError(f"{bag}: corrupt content ({type(exc).__name__}: {exc})") from None


def decoded_messages(bag: str | Path, topics, recover: bool = False) -> tuple[dict[str, list], dict[str, int]]:
    """The messages of ``topics`` decoded, in the bag's order (a bag directory or its .mcap, as
    read_bag takes it), and the message count of every topic in the bag."""
    decode = _decoders()
    rows: dict[str, list] = {t: [] for t in topics}
    counts: dict[str, int] = {}
    for m in read_bag(bag, recover=recover):
        counts[m.topic] = counts.get(m.topic, 0) + 1
        if m.topic in rows:
            try:
                rows[m.topic].append(decode(m))
            except Exception as exc:
                raise BagError(f"{bag}: cannot decode a {m.type_name} on {m.topic}: {exc}") from None
    return rows, counts


def _load_run(bag: Path, recover: bool) -> RunData:
    if (bag / "bag").is_dir():
        bag = bag / "bag"
    rows, counts = decoded_messages(bag, ("/sixton/state", "/sixton/reference", "/sixton/setpoint",
                                          "/sixton/motor_command", "/sixton/controller_status"), recover)
    st = rows["/sixton/state"]
    if not st:
        raise BagError(f"{bag}: no /sixton/state messages")
    state = Series(np.array([_stamp(s) for s in st]),
                   {k: np.array([getattr(s, k) for s in st], dtype=float) for k in STATE_FIELDS})
    state.values["position"] = np.array([[s.position.x, s.position.y, s.position.z] for s in st])
    state.values["orientation_xyzw"] = np.array([[s.orientation.x, s.orientation.y, s.orientation.z,
                                                  s.orientation.w] for s in st])
    state.values["rotor_speed_rpm"] = np.array([list(s.rotor_speed_rpm) for s in st])
    state.values["wind_east"] = np.array([s.wind_velocity.x for s in st])
    state.values["wind_north"] = np.array([s.wind_velocity.y for s in st])
    state.values["wind_up"] = np.array([s.wind_velocity.z for s in st])
    state.values["sequence"] = np.array([s.sequence for s in st])
    state.values["on_ground"] = np.array([s.on_ground for s in st], dtype=bool)

    def refs(msgs, keys) -> Series:
        return Series(np.array([_stamp(r) for r in msgs]),
                      {k: np.array([getattr(r, k) for r in msgs], dtype=float) for k in keys})

    reference = refs(rows["/sixton/reference"], ("roll", "pitch", "yaw", "altitude", "roll_rate", "pitch_rate",
                                                 "yaw_rate", "climb_rate"))
    setpoint = refs(rows["/sixton/setpoint"], ("roll", "pitch", "yaw", "altitude"))
    cmds, sts = rows["/sixton/motor_command"], rows["/sixton/controller_status"]
    if len({getattr(c, "source", "") for c in cmds}) > 1:
        # a hot standby commanded too: keep what the simulator applied (each state says whose
        # command its step applied), so that a step's command and status are the flown ones
        applied = {(s.command_source, s.command_sequence) for s in st}
        cmds = [c for c in cmds if (c.source, c.state_sequence) in applied]
        sts = [s for s in sts if (s.source, s.state_sequence) in applied]
    command = Series(np.array([_stamp(c) for c in cmds]), {"mv": np.array([list(c.mv) for c in cmds]).reshape(-1, 6),
                                                           "state_sequence": np.array([c.state_sequence for c in cmds],
                                                                                      dtype=np.int64)})
    status = Series(np.array([_stamp(s) for s in sts]), {
        k: np.array([getattr(s, k, math.nan) for s in sts], dtype=float)  # nan: a field older bags lack
        for k in ("iterations", "polish_steps", "solve_time", "compute_time", "solver_status", "cost",
                  "constraint_violation", "slack_attitude", "slack_terminal", "iteration_limit", "iteration_bound")})
    status.values["state_sequence"] = np.array([s.state_sequence for s in sts], dtype=np.int64)
    status.values["failsafe_active"] = np.array([s.failsafe_active for s in sts], dtype=bool)
    status.values["saturated"] = np.array([s.saturated for s in sts], dtype=bool)
    status.values["within_certified_envelope"] = np.array([getattr(s, "within_certified_envelope", False)
                                                           for s in sts], dtype=bool)
    controller = sts[-1].controller if sts else ""
    solver = sts[-1].solver if sts else ""
    return RunData(bag, state, reference, setpoint, command, status, controller, solver, counts)


def _first_per(series: Series, keys: np.ndarray, wanted: np.ndarray) -> Series:
    """The first sample of each wanted key, in the keys' order of first appearance."""
    _, first = np.unique(keys, return_index=True)
    first = np.sort(first)
    first = first[np.isin(keys[first], wanted)]
    return Series(series.t[first], {k: v[first] for k, v in series.values.items()})


def one_sample_per_step(data: RunData) -> RunData:
    """The run with each simulator step once: the first copy of every state (lockstep re-sends a
    state until it is answered, and the bag records every copy), and the first command and
    controller status answering each of those states (the watchdog's statuses before the first
    state and after the last are not a step's). This is what an in-process flight records
    (sixton_orchestration/inprocess.py), so metrics of the two agree."""
    st = data.state
    sequences = np.unique(st["sequence"])
    state = _first_per(st, st["sequence"], sequences)
    command = _first_per(data.command, data.command["state_sequence"], sequences) \
        if "state_sequence" in data.command.values else data.command
    status = _first_per(data.status, data.status["state_sequence"], sequences) \
        if "state_sequence" in data.status.values else data.status
    return RunData(data.bag, state, data.reference, data.setpoint, command, status, data.controller, data.solver,
                   data.counts)
