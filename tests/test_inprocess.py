"""The in-process path (sixton_orchestration/inprocess.py) is the DDS path without the
transport: the same scenario flown both ways records the same states and commands, bit for bit
(the bag's re-sent states, lockstep's repeats of an unanswered state, counted once)."""

import numpy as np
import pytest
from bag_check import read_topics
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios


@pytest.mark.parametrize("name", ["nominal_mpc", "wind_pid", "horizontal_gust_mpc"])
def test_in_process_flight_equals_the_recorded_dds_flight(flown, name):
    data = inprocess.fly(scenarios.load(name))
    msgs = read_topics(flown(name) / "bag", {"/sixton/state", "/sixton/motor_command"})
    states, commands = {}, {}
    for s in msgs["/sixton/state"]:
        states.setdefault(s.sequence, s)
    for c in msgs["/sixton/motor_command"]:
        commands.setdefault(c.state_sequence, np.array(c.mv))
    assert sorted(states) == list(range(len(data.state.t)))
    for key in ("roll", "pitch", "yaw", "altitude", "roll_rate", "climb_rate"):
        recorded = np.array([getattr(states[q], key) for q in sorted(states)])
        assert np.array_equal(recorded, data.state[key]), key
    for axis, key in (("x", "wind_east"), ("y", "wind_north"), ("z", "wind_up")):
        recorded = np.array([getattr(states[q].wind_velocity, axis) for q in sorted(states)])
        assert np.array_equal(recorded, data.state[key]), key
    position = np.array([[states[q].position.x, states[q].position.y] for q in sorted(states)])
    assert np.array_equal(position, data.state["position"][:, :2])
    answered = sorted(q for q in commands if q < len(data.state.t))
    assert len(answered) == len(data.state.t)
    assert np.array_equal(np.array([commands[q] for q in answered]), data.command["mv"][answered])
