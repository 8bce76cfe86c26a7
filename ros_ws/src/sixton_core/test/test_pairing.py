"""State/reference pairing of the controller nodes, without processes."""
from sixton_core.pairing import StateReferencePairing


def test_lockstep_answers_each_state_with_its_own_reference_in_either_arrival_order():
    p = StateReferencePairing(sync=True)
    assert p.add_state(10, "s10") == []            # its reference is not here yet
    assert p.add_reference(20, "r20") == []        # the next state's reference, early
    assert p.add_state(20, "s20") == []            # waits behind s10: answers stay in order
    assert p.add_reference(10, "r10") == [("s10", "r10"), ("s20", "r20")]
    assert p.add_reference(30, "r30") == []
    assert p.add_state(30, "s30") == [("s30", "r30")]


def test_without_sync_a_state_is_answered_at_once_with_the_latest_reference():
    p = StateReferencePairing(sync=False)
    assert p.add_state(10, "s10") == [("s10", None)]   # none yet: the node commands its failsafe
    p.add_reference(50, "r50")
    p.add_reference(40, "r40")
    assert p.add_state(10, "s11") == [("s11", "r40")]


def test_states_whose_reference_never_comes_are_released_with_the_latest():
    p = StateReferencePairing(sync=True)
    p.add_reference(5, "r5")
    p.add_state(10, "s10")
    p.add_state(20, "s20")
    assert p.waiting == 2
    assert p.take_waiting() == [("s10", "r5"), ("s20", "r5")]
    assert p.waiting == 0


def test_history_is_bounded():
    p = StateReferencePairing(sync=True, max_references=3, max_waiting=2)
    for k in range(10):
        p.add_reference(k, f"r{k}")
    assert p.add_state(0, "old") == []                  # forgotten reference
    assert p.add_state(100, "s100") == []
    # the bound overflows: the oldest waiting state is answered with the latest reference, not lost
    assert p.add_state(101, "s101") == [("old", "r9")]
    assert p.waiting == 2 and p.released_on_overflow == 1 and p.released_on_timeout == 0
    # the watchdog's release is counted apart: the node's overflow warning counts only overflows
    assert p.take_waiting() == [("s100", "r9"), ("s101", "r9")]
    assert (p.released_on_overflow, p.released_on_timeout, p.released_unpaired) == (1, 2, 3)


def test_a_stream_far_ahead_of_the_other_loses_no_state_within_the_bounds():
    # a replayed bag whose recorder lagged on the references by 200 samples
    p = StateReferencePairing.for_queue_depth(sync=True, queue_depth=1000)
    answered = []
    for k in range(200):
        answered += p.add_state(k, f"s{k}")
    for k in range(200):
        answered += p.add_reference(k, f"r{k}")
    assert answered == [(f"s{k}", f"r{k}") for k in range(200)] and p.released_unpaired == 0


def test_a_resent_sequence_is_recognised_once_answered():
    p = StateReferencePairing(sync=True)
    assert not p.is_resend(7)
    p.mark_answered(7)
    assert p.is_resend(7) and not p.is_resend(8)
