"""The orchestrator's sub-commands as a user types them: list, run --controller, convert and
report over several runs (run, replay and campaign have their own tests)."""
import json
import subprocess
import sys
from pathlib import Path

from testenv import REPO, child_env

CLI = [sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py")]


def cli(*args, timeout_s: float = 600.0) -> subprocess.CompletedProcess:
    return subprocess.run([*CLI, *args], env=child_env(), capture_output=True, text=True, timeout=timeout_s)


def test_list_names_every_shipped_scenario_with_its_description():
    from sixton_orchestration import scenario as scenarios

    out = cli("list")
    assert out.returncode == 0, out.stderr
    listed = {line.split()[0]: line.split(None, 1)[1] for line in out.stdout.splitlines() if line.strip()}
    assert set(listed) == set(scenarios.available())
    assert listed["nominal_mpc"].strip() == scenarios.load("nominal_mpc").description


def _orchestrator():
    from sixton_orchestration import cli as orchestrator_cli

    return orchestrator_cli


def test_an_explicit_out_is_the_run_directory_and_the_default_names_the_law():
    import argparse

    run_dir_of = _orchestrator().run_dir_of

    runs = REPO / "runs"

    def args(out=None, controller=None):
        return argparse.Namespace(scenario="nominal_mpc", controller=controller, out=out, runs_root=runs)

    # --out: the directory as given, whatever the law (no _pid appended)
    assert run_dir_of(args("/tmp/x/flight", "pid")) == Path("/tmp/x/flight")
    assert run_dir_of(args("flight")) == Path("flight")
    # the default: runs/<time>_<scenario>, and _<law> where --controller changes it
    assert run_dir_of(args(), "20250101-120000") == runs / "20250101-120000_nominal_mpc"
    assert run_dir_of(args(controller="mpc"), "20250101-120000") == runs / "20250101-120000_nominal_mpc"
    assert run_dir_of(args(controller="pid"), "20250101-120000") == runs / "20250101-120000_nominal_mpc_pid"


def test_controller_override_convert_and_a_report_of_two_runs(flown, tmp_path):
    from rerun.chunk import RrdReader

    # --controller flies the other law on the same scenario, into the --out directory as given
    pid_run = tmp_path / "flight"
    run = cli("run", "nominal_mpc", "--controller", "pid", "--duration", "8", "--out", str(pid_run),
              "--rerun", "none", "--no-report")
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flight"]
    params = (pid_run / "params" / "controller.yaml").read_text()
    assert params.startswith("sixton_pid:")
    # convert: the bag to a Rerun recording holding the flight's states
    rrd = tmp_path / "pid.rrd"
    conv = cli("convert", str(pid_run), "--rrd", str(rrd))
    assert conv.returncode == 0 and conv.stdout.strip() == str(rrd), conv.stderr
    entities = {str(c.entity_path) for c in RrdReader(rrd).stream().to_chunks()}
    assert {"/states/roll/actual", "/mv/mv1", "/world/vehicle"} <= entities
    # report: one table and one figure over both runs, each run's metrics from its own bag
    out = tmp_path / "report"
    rep = cli("report", str(flown("nominal_mpc")), str(pid_run), "--out", str(out))
    assert rep.returncode == 0, rep.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    assert [m["controller"] for m in metrics] == ["mpc", "pid"]
    assert metrics[0]["duration_s"] > 29 and 7.5 < metrics[1]["duration_s"] < 8.5
    assert (out / "states_and_mvs.png").stat().st_size > 10_000
    first_table = (out / "metrics.md").read_text().split("\n\n")[0].splitlines()[2:]   # below its header
    rows = [line.split("|")[1:3] for line in first_table]
    # four channels per run in the first table
    assert [(run.strip(), law.strip()) for run, law in rows] == [("run", "mpc")] * 4 + [("flight", "pid")] * 4


def test_batched_logging_records_every_step(tmp_path):
    """--logging-wake-period: the recorder reads every 50 ms (the real-time lever; the live Rerun
    bridge, started with --rerun live only, takes the same parameter) and still holds every step."""
    import numpy as np
    from rerun.chunk import RrdReader
    from sixton_tools.run_data import load_run, one_sample_per_step

    run = cli("run", "nominal_mpc", "--duration", "8", "--out", str(tmp_path / "run"), "--logging-wake-period",
              "0.05", "--no-report")
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "-p wake_period_s:=0.05" in (tmp_path / "run" / "logs" / "recorder.log").read_text()
    # (lockstep repeats the first state until every reader is there: one sample per step)
    t = np.asarray(one_sample_per_step(load_run(tmp_path / "run" / "bag")).state.t)
    assert t[0] == 0.0 and t[-1] >= 7.99 and np.allclose(np.diff(t), 0.01, atol=1e-6)   # no step missing
    entities = {str(c.entity_path) for c in RrdReader(tmp_path / "run" / "run.rrd").stream().to_chunks()}
    assert "/states/roll/actual" in entities


def test_a_bad_logging_wake_period_is_refused_by_name(tmp_path):
    run = cli("run", "nominal_mpc", "--duration", "1", "--out", str(tmp_path / "run"), "--logging-wake-period", "5")
    assert run.returncode != 0 and "logging_wake_period_s" in run.stderr + run.stdout
    assert "Traceback" not in run.stderr
