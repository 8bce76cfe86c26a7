"""A controller lost mid-flight (SIGKILL or SIGSTOP), with or without a hot standby: fly it
through the whole stack and measure what it cost, from the bag alone.

Every state says whose command its step applied and which state that command answered
(VehicleState.command_source, command_sequence), so the figures need nothing but the recording:
  gap_periods       the longest a step went without a fresh command: max(sequence -
                    command_sequence) over the flight [periods] (1 in a healthy loop)
  altitude_lost_m   the altitude at the loss minus the lowest in the 5 s after it [m]
  attitude_excursion_rad  the largest |roll|, |pitch| change from the loss over those 5 s [rad]
  takeovers         the changes of command source, in order (time [s], from, to)
Used by tests/test_standby.py and scripts/bench_standby.py.
"""
from __future__ import annotations

import signal
from pathlib import Path

import numpy as np

from .runner import Orchestrator, controller_node_names
from .scenario import Scenario

WINDOW_S = 5.0        # what a loss costs is measured over this long after it [s]
FAULTS = {"kill": (signal.SIGKILL, None), "stop": (signal.SIGSTOP, signal.SIGCONT)}


def fly_with_fault(scenario: Scenario, run_dir: Path, fault: str, at_s: float, standby: bool,
                   resume_after_s: float = 6.0, progress=print):
    """Fly ``scenario`` and send the primary controller ``fault`` ("kill": SIGKILL, respawned by
    the orchestrator; "stop": SIGSTOP, then SIGCONT ``resume_after_s`` of wall time later, so that
    a hung controller that comes back is seen too) once sim time reaches ``at_s``."""
    first, then = FAULTS[fault]
    faults = [(at_s, 0.0, "controller", first)]
    if then is not None:
        faults.append((at_s, resume_after_s, "controller", then))
    return Orchestrator(scenario, run_dir, standby=standby, faults=faults, progress=progress).run()


def applied(bag: Path) -> dict:
    """Per state (first copy of each): t [s], sequence, command_source, command_sequence,
    altitude [m], roll, pitch [rad]; and the command count per source."""
    from sixton_tools.run_data import decoded_messages

    rows, _ = decoded_messages(bag, ("/sixton/state", "/sixton/motor_command"))
    seen, states = set(), []
    for s in rows["/sixton/state"]:
        if s.sequence not in seen:
            seen.add(s.sequence)
            states.append(s)
    sources: dict[str, int] = {}
    for c in rows["/sixton/motor_command"]:
        sources[c.source] = sources.get(c.source, 0) + 1
    return {"t": np.array([s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec for s in states]),
            "sequence": np.array([s.sequence for s in states], dtype=np.int64),
            "command_source": [s.command_source for s in states],
            "command_sequence": np.array([s.command_sequence for s in states], dtype=np.int64),
            "altitude": np.array([s.altitude for s in states]), "roll": np.array([s.roll for s in states]),
            "pitch": np.array([s.pitch for s in states]), "commands_by_source": sources,
            "commands": rows["/sixton/motor_command"], "states": states}


def fault_time(result) -> float:
    """The sim time [s] at which the orchestrator sent the first fault (as it heard sim time:
    at most its report interval late)."""
    for event in result.events:
        if event.startswith("sent "):
            return float(event.rsplit("sim time ", 1)[1].split()[0])
    raise ValueError("no fault was sent in this run")


def loss_figures(bag: Path, fault_at_s: float) -> dict:
    """The figures of the module docstring, for a flight in which a controller was lost at
    about ``fault_at_s`` (fault_time: the loss itself is found in the bag where it shows)."""
    a = applied(bag)
    flying = np.flatnonzero(np.array([src != "" for src in a["command_source"]]))
    if flying.size == 0:
        raise ValueError(f"{bag}: no state applied a controller's command")
    start = flying[0]
    lag = a["sequence"][start:] - a["command_sequence"][start:]
    takeovers, last = [], a["command_source"][start]
    for i in range(start, len(a["t"])):
        src = a["command_source"][i]
        if src and src != last:
            takeovers.append((float(a["t"][i]), last, src))
            last = src
    period = float(np.median(np.diff(a["t"])))
    # the loss: the first takeover, else the start of the longest gap, else (a lockstep flight
    # whose hung controller stopped sim time: no gap shows in it) when the fault was sent; a
    # state whose command answered ``lag`` states back was last served fresh lag - 1 periods before
    if takeovers:
        first = start + int(np.searchsorted(a["t"][start:], takeovers[0][0]))
    elif lag.max() > 1:
        first = start + int(np.argmax(lag))
    else:
        first = None
    lost_at = fault_at_s if first is None else float(a["t"][first]) - (int(lag[first - start]) - 1) * period
    window = (a["t"] >= lost_at) & (a["t"] <= lost_at + WINDOW_S)
    at = int(np.searchsorted(a["t"], lost_at))
    return {"gap_periods": int(lag.max()), "lost_at_s": float(lost_at),
            "altitude_lost_m": float(max(0.0, a["altitude"][at] - a["altitude"][window].min())),
            "attitude_excursion_rad": float(max(np.abs(a["roll"][window] - a["roll"][at]).max(),
                                                np.abs(a["pitch"][window] - a["pitch"][at]).max())),
            "takeovers": takeovers, "commands_by_source": a["commands_by_source"],
            "steps": len(a["t"])}


def primary_and_standby(scenario: Scenario) -> tuple[str, str]:
    names = controller_node_names(scenario, standby=True)
    return names["controller"], names["standby"]
