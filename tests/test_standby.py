"""Hot standby through the whole stack (lockstep, real processes): the standby computes every
step and is never applied while the primary answers; a killed or hung primary is replaced
within three periods at no measurable altitude cost; the old primary, back (respawned or
resumed), is never applied again. The real-time figures are scripts/bench_standby.py's."""

import numpy as np
import pytest
from sixton_orchestration import faults
from sixton_orchestration import scenario as scenarios
from sixton_orchestration.runner import Orchestrator

GAP_PERIODS, ALTITUDE_LOST_M = 3, 0.05   # the goals


def _scenario(duration_s: float):
    return scenarios.load("nominal_mpc").with_overrides(mode="lockstep", duration_s=duration_s)


def test_the_standby_computes_every_step_and_is_never_applied_while_the_primary_answers(tmp_path):
    sc = _scenario(10.0)
    primary, standby = faults.primary_and_standby(sc)
    Orchestrator(sc, tmp_path / "run", standby=True, progress=lambda _: None).run()
    a = faults.applied(tmp_path / "run" / "bag")
    flown = a["command_source"][1:]
    assert set(flown) == {primary}, sorted(set(flown))   # every step applied the primary's command
    assert a["command_sequence"][1:].tolist() == (a["sequence"][1:] - 1).tolist()  # a fresh one
    by_source = {src: {} for src in (primary, standby)}
    for c in a["commands"]:
        by_source[c.source].setdefault(c.state_sequence, np.array(c.mv))
    # from the 10th state on: the recorder can match a writer a few states after the flight
    # started (discovery runs per pair of endpoints; the simulator waits for its own matches only)
    answered = set(a["sequence"][10:-1].tolist())
    for src in (primary, standby):
        missing = sorted(answered - set(by_source[src]))
        assert missing == [], f"{src} left {len(missing)} states unanswered, first {missing[:5]}"
    answered = set(by_source[primary]) & set(by_source[standby])
    # warm: the standby's command equals the primary's for every state (same law, same inputs)
    differ = [k for k in sorted(answered) if not np.array_equal(by_source[primary][k], by_source[standby][k])]
    assert differ == [], f"{len(differ)} states where the standby's command differs, first {differ[:5]}"


@pytest.mark.parametrize("fault", ["kill", "stop"])
def test_a_lost_primary_is_replaced_within_three_periods(tmp_path, fault):
    sc = _scenario(22.0)
    primary, standby = faults.primary_and_standby(sc)
    result = faults.fly_with_fault(sc, tmp_path / "run", fault, at_s=8.0, standby=True, progress=lambda _: None)
    fig = faults.loss_figures(result.bag_dir, faults.fault_time(result))
    assert [(old, new) for _, old, new in fig["takeovers"]] == [(primary, standby)], fig["takeovers"]
    assert fig["gap_periods"] <= GAP_PERIODS, fig
    assert fig["altitude_lost_m"] <= ALTITUDE_LOST_M, fig
    a = faults.applied(result.bag_dir)
    taken = fig["takeovers"][0][0]
    back = [c for c in a["commands"] if c.source == primary and c.header.stamp.sec + 1e-9 * c.header.stamp.nanosec
            > taken + 1.0]
    # the old primary came back (respawned after SIGKILL, resumed after SIGSTOP) and commanded
    # again, but no step applied it: one source at a time
    assert back, "the old primary never commanded again"
    if fault == "kill":
        assert result.respawns.get("controller") == 1
    after = a["t"] >= taken
    assert set(np.array(a["command_source"], dtype=object)[after]) == {standby}
