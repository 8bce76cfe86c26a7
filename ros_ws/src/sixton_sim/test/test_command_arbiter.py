"""The hot-standby arbitration alone (no ROS): one source applied at a time, takeover when the
active controller stops answering, never back by itself."""
import numpy as np
import pytest
from sixton_sim.command_arbiter import Command, CommandArbiter

PERIOD_S = 0.01


def cmd(source: str, sequence: int, at_s: float = 0.0) -> Command:
    return Command(source, sequence, np.full(6, float(sequence)), at_s)


def test_lockstep_applies_only_the_primary_while_it_answers():
    arbiter = CommandArbiter("primary", takeover_s=0.025, lockstep_takeover_s=0.025)
    for seq in range(50):
        # the standby answers first half of the time: it must still never be applied
        order = ("standby", "primary") if seq % 2 else ("primary", "standby")
        chosen = []
        for source in order:
            arbiter.receive(cmd(source, seq))
            chosen.append(arbiter.choose_lockstep(seq, waited_s=0.001))
        applied = [c.source for c in chosen if c is not None]
        assert set(applied) == {"primary"}, (seq, applied)
    assert arbiter.takeovers == []


def test_lockstep_takes_over_after_the_grace_and_never_gives_back():
    arbiter = CommandArbiter("primary", takeover_s=0.025, lockstep_takeover_s=0.025)
    for seq in range(10):
        arbiter.receive(cmd("primary", seq))
        arbiter.receive(cmd("standby", seq))
        assert arbiter.choose_lockstep(seq, 0.001).source == "primary"
    arbiter.receive(cmd("standby", 10))           # the primary is dead: only the standby answers
    assert arbiter.choose_lockstep(10, 0.010) is None   # within the grace: wait for the primary
    chosen = arbiter.choose_lockstep(10, 0.030)
    assert chosen.source == "standby" and chosen.state_sequence == 10
    assert arbiter.takeovers == [("primary", "standby")]
    # the primary comes back (SIGCONT, or respawned): it is the standby now
    for seq in range(11, 20):
        arbiter.receive(cmd("primary", seq))
        assert arbiter.choose_lockstep(seq, 0.001) is None  # the active one (the standby) has not answered yet
        arbiter.receive(cmd("standby", seq))
        assert arbiter.choose_lockstep(seq, 0.001).source == "standby"
    assert arbiter.takeovers == [("primary", "standby")]


def test_lockstep_waits_for_the_primary_at_the_start():
    arbiter = CommandArbiter("primary", takeover_s=0.025, lockstep_takeover_s=0.025)
    arbiter.receive(cmd("standby", 0))
    assert arbiter.choose_lockstep(0, 0.002) is None
    arbiter.receive(cmd("primary", 0))
    assert arbiter.choose_lockstep(0, 0.003).source == "primary"
    assert arbiter.takeovers == []


def test_an_answer_to_another_state_is_not_applied():
    arbiter = CommandArbiter("primary", takeover_s=0.025, lockstep_takeover_s=0.025)
    arbiter.receive(cmd("primary", 4))
    arbiter.receive(cmd("standby", 4))
    assert arbiter.choose_lockstep(5, 1.0) is None   # nobody answered state 5
    arbiter.receive(cmd("primary", 3))                # a late answer to an older state
    assert arbiter.latest["primary"].state_sequence == 4


def test_realtime_holds_the_primary_then_switches_within_three_periods():
    arbiter = CommandArbiter("primary", takeover_s=2.5 * PERIOD_S)
    for k in range(20):
        arbiter.receive(cmd("primary", k, k * PERIOD_S))
        arbiter.receive(cmd("standby", k, k * PERIOD_S))
        assert arbiter.choose_realtime(k, PERIOD_S).source == "primary"
    applied = []
    for k in range(20, 30):                          # the primary is dead: its last answer was to 19
        arbiter.receive(cmd("standby", k, k * PERIOD_S))
        applied.append(arbiter.choose_realtime(k, PERIOD_S))
    sources = [c.source for c in applied]
    switch = sources.index("standby")
    # the primary's last command is held while it is at most 2.5 periods old, then the standby's
    assert switch == 2, sources
    assert set(sources[switch:]) == {"standby"}
    assert arbiter.takeovers == [("primary", "standby")]


def test_realtime_a_resumed_controller_answering_old_states_does_not_win():
    arbiter = CommandArbiter("primary", takeover_s=0.025)
    for k in range(10):
        arbiter.receive(cmd("primary", k, k * PERIOD_S))
        arbiter.receive(cmd("standby", k, k * PERIOD_S))
        arbiter.choose_realtime(k, PERIOD_S)
    for k in range(10, 20):                          # the primary hangs; the standby takes over
        arbiter.receive(cmd("standby", k, k * PERIOD_S))
        arbiter.choose_realtime(k, PERIOD_S)
    assert arbiter.active == "standby"
    # the primary resumes with its backlog (answers to states 10..14, arriving now) while the
    # standby is late once: the old answers are not fresh, so the role stays
    for k in range(10, 15):
        arbiter.receive(cmd("primary", k, 0.2))
    assert arbiter.choose_realtime(22, PERIOD_S).source == "standby"
    assert arbiter.takeovers == [("primary", "standby")]


def test_realtime_without_any_fresh_command_keeps_the_last_one_and_no_takeover():
    arbiter = CommandArbiter("primary", takeover_s=0.025)
    arbiter.receive(cmd("primary", 0, 0.0))
    arbiter.receive(cmd("standby", 0, 0.0))
    chosen = arbiter.choose_realtime(100, PERIOD_S)   # both silent: nobody to take over
    assert chosen.source == "primary" and arbiter.takeovers == []


def test_realtime_waits_for_the_primary_at_the_start():
    arbiter = CommandArbiter("primary", takeover_s=0.025)
    arbiter.receive(cmd("standby", 0, 0.0))
    assert arbiter.choose_realtime(1, PERIOD_S) is None
    arbiter.receive(cmd("primary", 1, 0.01))
    assert arbiter.choose_realtime(1, PERIOD_S).source == "primary"


def test_without_a_primary_the_first_source_is_active():
    arbiter = CommandArbiter("", takeover_s=0.025)
    arbiter.receive(cmd("only", 0))
    assert arbiter.choose_lockstep(0, 0.0).source == "only"
    assert arbiter.active == "only"


def test_takeover_times_must_be_positive():
    with pytest.raises(ValueError, match="takeover_s"):
        CommandArbiter("primary", takeover_s=0.0)
    with pytest.raises(ValueError, match="lockstep_takeover_s"):
        CommandArbiter("primary", lockstep_takeover_s=-1.0)


def test_lockstep_waits_for_a_standby_in_step_and_drops_one_that_misses_the_wait():
    arbiter = CommandArbiter("primary", lockstep_takeover_s=1.0, standby_wait_s=0.05)
    for source in ("primary", "standby"):
        arbiter.receive(cmd(source, 0))
    assert arbiter.choose_lockstep(0, 0.001).source == "primary"
    assert arbiter.in_step == {"primary", "standby"}
    arbiter.receive(cmd("primary", 1))
    assert arbiter.choose_lockstep(1, 0.001) is None        # the standby in step has not answered
    arbiter.receive(cmd("standby", 1))
    assert arbiter.choose_lockstep(1, 0.002).source == "primary"
    arbiter.receive(cmd("primary", 2))                      # the standby misses state 2
    assert arbiter.choose_lockstep(2, 0.01) is None
    assert arbiter.choose_lockstep(2, 0.06).source == "primary"
    assert arbiter.in_step == {"primary"}
    arbiter.receive(cmd("primary", 3))
    assert arbiter.choose_lockstep(3, 0.0).source == "primary"   # not waited for any more
    arbiter.receive(cmd("standby", 4))                      # caught up: it answers state 4 first
    arbiter.receive(cmd("primary", 4))
    assert arbiter.choose_lockstep(4, 0.0).source == "primary"
    assert arbiter.in_step == {"primary", "standby"}        # and is in step again
    assert arbiter.takeovers == []


def test_lockstep_starts_only_when_every_expected_controller_answered():
    arbiter = CommandArbiter("primary", lockstep_takeover_s=1.0, standby_wait_s=0.05, expected_sources=2)
    arbiter.receive(cmd("primary", 0))
    assert arbiter.choose_lockstep(0, 0.5) is None          # the standby has not answered yet
    arbiter.receive(cmd("standby", 0))
    assert arbiter.choose_lockstep(0, 0.5).source == "primary"
    assert arbiter.in_step == {"primary", "standby"}
    # a standby that never answers costs the start one takeover grace, no more
    late = CommandArbiter("primary", lockstep_takeover_s=1.0, expected_sources=2)
    late.receive(cmd("primary", 0))
    assert late.choose_lockstep(0, 1.0).source == "primary"
