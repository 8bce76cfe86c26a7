"""Reading recorded runs with rosbags (an independent reader: not our own bag code)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from testenv import REPO


def typestore():
    store = get_typestore(Stores.ROS2_JAZZY)
    for path in (REPO / "ros_ws" / "src" / "sixton_msgs" / "msg").glob("*.msg"):
        store.register(get_types_from_msg(path.read_text(), f"sixton_msgs/msg/{path.stem}"))
    return store


def read_topics(bag: Path, topics: set[str]) -> dict[str, list]:
    """Deserialised messages per topic, in order."""
    store = typestore()
    out = {t: [] for t in topics}
    with Reader(bag) as reader:
        connections = [c for c in reader.connections if c.topic in topics]
        for connection, _, raw in reader.messages(connections=connections):
            out[connection.topic].append(store.deserialize_cdr(raw, connection.msgtype))
    return out


def state_arrays(states: list) -> dict[str, np.ndarray]:
    t = np.array([s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec for s in states])
    return {"t": t, **{k: np.array([getattr(s, k) for s in states]) for k in
                       ("roll", "pitch", "yaw", "altitude", "climb_rate", "sequence")}}


# Tracking tolerances of the scenario tests (tests/test_scenarios.py says why these numbers)
ANGLE_TOL, ALT_TOL = 0.01, 0.05


def final_errors(run_dir: Path, name: str):
    """Max |error| per channel over the final 3 s against the scenario's last setpoint; also the
    states and the commands (n, 6)."""
    from sixton_core.angles import wrap_angle
    from sixton_orchestration import scenario as scenarios

    scen = scenarios.load(name)
    msgs = read_topics(run_dir / "bag", {"/sixton/state", "/sixton/motor_command"})
    st = state_arrays(msgs["/sixton/state"])
    target = scen.final_setpoint()
    last = st["t"] >= st["t"][-1] - 3.0
    errors = {}
    for k in ("roll", "pitch", "yaw", "altitude"):
        error = st[k][last] - target[k]
        errors[k] = float(np.max(np.abs(wrap_angle(error) if k == "yaw" else error)))   # yaw on the circle
    return errors, st, np.array([list(m.mv) for m in msgs["/sixton/motor_command"]])


def tracks(errors: dict) -> bool:
    return all(errors[k] <= ANGLE_TOL for k in ("roll", "pitch", "yaw")) and errors["altitude"] <= ALT_TOL
