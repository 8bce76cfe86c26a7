"""The orchestrator's scheduling levers (issue #20): which node gets which niceness, SCHED_FIFO
priority and CPUs, that a started process really runs under them, and clear refusals."""
import os
import subprocess

import pytest
from sixton_orchestration.processes import NodeSpec, apply_scheduling, fifo_refusal
from sixton_orchestration.runner import CONTROL_PATH, OFF_PATH, RunError, Scheduling

LABELS = [*CONTROL_PATH, *OFF_PATH]


def specs(scheduling):
    return {label: scheduling.apply(NodeSpec(label, "pkg", "exe")) for label in LABELS}


def test_default_lowers_only_the_off_path():
    out = specs(Scheduling())
    assert all(out[label].niceness == 10 for label in OFF_PATH)
    assert all(out[label].niceness == 0 and out[label].fifo_priority == 0 for label in CONTROL_PATH)
    assert all(out[label].cpus == () for label in LABELS)


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="pinning needs 2 CPUs")
def test_fifo_and_pinning_keep_the_control_path_apart():
    out = specs(Scheduling(fifo_priority=50, pin=True))
    assert out["sim"].fifo_priority == 51 and out["controller"].fifo_priority == 50
    assert all(out[label].fifo_priority == 0 for label in OFF_PATH)
    control = {cpu for label in CONTROL_PATH for cpu in out[label].cpus}
    rest = {cpu for label in OFF_PATH for cpu in out[label].cpus}
    assert len(control) == 1 and rest and not control & rest


def test_batched_logging_reaches_only_the_logging_nodes_command_lines():
    from sixton_orchestration.processes import command_for

    out = specs(Scheduling(logging_wake_period_s=0.05))
    for label in LABELS:
        batched = label in ("recorder", "rerun_bridge")
        assert out[label].parameters == ({"wake_period_s": 0.05} if batched else {}), label
    line = command_for(NodeSpec("recorder", "sixton_tools", "recorder", parameters={"wake_period_s": 0.05}))
    assert line[-2:] == ["-p", "wake_period_s:=0.05"]
    assert all(spec.parameters == {} for spec in specs(Scheduling()).values())


@pytest.mark.parametrize("field, value", [("fifo_priority", 99), ("fifo_priority", -1), ("off_path_niceness", 20),
                                          ("logging_wake_period_s", -0.1), ("logging_wake_period_s", 2.0)])
def test_out_of_range_settings_name_the_field(field, value):
    with pytest.raises(RunError, match=field):
        Scheduling(**{field: value}).validate()


def test_a_started_process_runs_under_its_scheduling():
    cpu = sorted(os.sched_getaffinity(0))[-1]
    fifo = fifo_refusal(10) is None
    spec = NodeSpec("sim", "pkg", "exe", niceness=3, cpus=(cpu,), fifo_priority=10 if fifo else 0)
    child = subprocess.Popen(["sleep", "5"], preexec_fn=lambda: apply_scheduling(spec))
    try:
        assert os.sched_getaffinity(child.pid) == {cpu}
        assert os.getpriority(os.PRIO_PROCESS, child.pid) == os.getpriority(os.PRIO_PROCESS, 0) + 3
        if fifo:   # where the host refuses it, fifo_refusal's message is what the orchestrator reports
            assert os.sched_getscheduler(child.pid) == os.SCHED_FIFO
            assert os.sched_getparam(child.pid).sched_priority == 10
    finally:
        child.kill()
        child.wait()
