"""Yaw across the +-pi seam (issue #32): the program of sixton_orchestration/scenarios/yaw_seam_*.yaml,
0 -> 3.0 -> -3.0 -> 3.1 rad at 4 m (3.0 -> -3.0 is 0.28 rad the short way, through pi), flown by
both controllers in process, and once by the MPC through the orchestrator (DDS).

Bounds: the flown yaw travel within 5 % of the shortest path through the set-points (a turn the
long way round more than doubles it); the shaped reference heading, given out in (-pi, pi],
moves at most its slew rate per step, the seam too, and its rate is what it moves by; near each
crossing of the seam (of the measured heading and of the reference) the command changes per step
by no more than at the start of a yaw set-point step (where the reference's rate jumps from 0 to
its limit, the largest change the program asks for): nothing physical happens at +-pi, so a 2 pi
jump reaching a controller shows as a larger step there (the MPC's 274 (RPS)^2 against 146 when
its reference heading was not continued).
"""
import json
import math

import numpy as np
import pytest
from bag_check import read_topics
from sixton_core.angles import wrap_angle
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

CONTROLLERS = ["mpc", "pid"]
SHORTEST_RAD = 3.0 + (2 * math.pi - 6.0) + abs(wrap_angle(3.1 - -3.0))   # 3.47 rad
TRAVEL_MARGIN = 1.05
WINDOW_S = 0.05     # a crossing's neighbourhood: 5 control periods either side


@pytest.fixture(scope="module")
def flights():
    cache = {}

    def fly(controller: str):
        if controller not in cache:
            scenario = scenarios.load(f"yaw_seam_{controller}")
            cache[controller] = (inprocess.fly(scenario), inprocess.build_shaper(scenario).settings)
        return cache[controller]

    return fly


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_the_heading_turns_the_short_way_round(flights, controller):
    from sixton_tools.report import envelope_metrics, yaw_travel

    data, _ = flights(controller)
    travelled, shortest = yaw_travel(data)
    assert shortest == pytest.approx(SHORTEST_RAD, abs=1e-9)
    assert travelled <= TRAVEL_MARGIN * shortest, (travelled, shortest)
    assert abs(wrap_angle(data.state["yaw"][-1] - 3.1)) < 0.01       # and it got there
    env = envelope_metrics(data)
    assert (env["yaw_travel_rad"], env["yaw_shortest_rad"]) == (travelled, shortest)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_the_shaped_reference_heading_is_continuous_on_the_circle(flights, controller):
    data, shaper = flights(controller)
    ref, dt = data.reference, float(np.median(np.diff(data.reference.t)))
    yaw, rate = ref["yaw"], ref["yaw_rate"]
    limit = shaper.rate_limits[2]
    assert np.all((yaw > -math.pi) & (yaw <= math.pi))                # published as a REP-103 angle
    assert np.sum(np.abs(np.diff(yaw)) > math.pi) == 2                # across the seam, both ways
    moved = wrap_angle(np.diff(yaw))
    assert np.all(np.abs(moved) <= limit * dt + 1e-9)                 # no jump, the seam too
    assert np.all(np.abs(rate) <= limit * (1 + 1e-9))
    assert np.allclose(moved, rate[1:] * dt, atol=1e-9)               # the rate is the move: no jump in it
    assert np.sum(np.abs(moved)) == pytest.approx(SHORTEST_RAD, abs=1e-6)


def _crossings(t: np.ndarray, heading: np.ndarray) -> np.ndarray:
    return t[1:][np.abs(np.diff(heading)) > math.pi]


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_the_command_has_no_step_at_the_seam(flights, controller):
    data, _ = flights(controller)
    t, mv = data.command.t, data.command["mv"]
    step = np.r_[0.0, np.max(np.abs(np.diff(mv, axis=0)), axis=1)]
    crossings = np.concatenate([_crossings(data.state.t, data.state["yaw"]),
                                _crossings(data.reference.t, data.reference["yaw"])])
    assert len(crossings) >= 4, crossings           # the vehicle and its reference, through pi twice
    near = np.zeros(len(t), dtype=bool)
    for tc in crossings:
        near |= np.abs(t - tc) <= WINDOW_S + 1e-9
    sp = data.setpoint
    changes = sp.t[1:][np.abs(np.diff(sp["yaw"])) > 0]
    assert changes.tolist() == pytest.approx([4.0, 12.0, 17.0], abs=0.011)
    starts = np.zeros(len(t), dtype=bool)
    for tc in changes:
        starts |= (t >= tc - 1e-9) & (t <= tc + WINDOW_S + 1e-9)
    assert step[near].max() <= step[starts].max(), (step[near].max(), step[starts].max())


def test_the_seam_through_the_stack(flown):
    """The MPC through the nodes and DDS: the recorded flight turns the short way, the shaper
    publishes the heading in (-pi, pi] across the seam, and the run's report shows the travel."""
    run_dir = flown("yaw_seam_mpc")
    msgs = read_topics(run_dir / "bag", {"/sixton/state", "/sixton/reference"})
    states = {s.sequence: s for s in msgs["/sixton/state"]}     # one per step (lockstep may re-send one)
    assert sorted(states) == list(range(2401))
    heading = np.array([states[k].yaw for k in range(2401)])
    reference = np.array([r.yaw for r in msgs["/sixton/reference"]])
    assert np.sum(np.abs(wrap_angle(np.diff(heading)))) <= TRAVEL_MARGIN * SHORTEST_RAD
    assert np.all((reference > -math.pi) & (reference <= math.pi))
    assert np.any(np.abs(np.diff(reference)) > math.pi)
    envelope = json.loads((run_dir / "report" / "metrics.json").read_text())[0]["envelope"]
    assert envelope["yaw_shortest_rad"] == pytest.approx(SHORTEST_RAD, abs=1e-9)
    assert envelope["yaw_travel_rad"] <= TRAVEL_MARGIN * envelope["yaw_shortest_rad"]
    assert "yaw travel / shortest path [rad]" in (run_dir / "report" / "metrics.md").read_text()
