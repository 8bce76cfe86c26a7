"""Every shipped scenario flown through the orchestrator with real processes; assertions on what
the MCAP holds, read with rosbags (not with our own reader).

Tolerances (final 3 s of a 30 s run, after every disturbance stopped changing at 20 s):
|phi|, |theta|, |psi| errors within 0.01 rad (0.6 deg: a tenth of the smallest attitude step of
eq. 7, well above sensor-free numerical noise) and |h| error within 0.05 m (1 % of the climb).
"""
import json
import math
import sys

import numpy as np
import pytest
from bag_check import ALT_TOL, final_errors, read_topics, tracks
from testenv import REPO

sys.path.insert(0, str(REPO / "scripts"))
from orchestration import scenario as scenarios

SCENARIOS = scenarios.available()
PAPER = [s for s in SCENARIOS if not s.startswith(("aggressive", "envelope"))]
STRESS_MPC = [s for s in SCENARIOS if s.startswith("envelope") and s.endswith("_mpc")]
RESULTS = REPO / "runs" / "test_scenarios"


def mv_limits():
    from sixton_sim.vehicle import VehicleParams, default_params_path

    return VehicleParams.from_yaml(default_params_path()).mv_limits()


@pytest.mark.parametrize("name", PAPER)
def test_paper_scenarios_track_eq_7(flown, name):
    run_dir = flown(name)
    errors, st, mv = final_errors(run_dir, name)
    assert st["t"][-1] == pytest.approx(30.0, abs=0.011)
    # nothing lost: every state of the flight is in the bag, in order
    sequences = sorted(set(st["sequence"].tolist()))
    assert sequences == list(range(3001))
    assert tracks(errors), errors
    lo, hi = mv_limits()
    assert np.all(mv >= lo - 1e-9) and np.all(mv <= hi + 1e-9)  # hard rotor limits, every command
    # soft limits: the setpoint respects them, so the flight does too
    assert np.max(np.abs(st["roll"])) <= math.pi / 4 and np.max(np.abs(st["pitch"])) <= math.pi / 4
    assert np.min(st["altitude"]) >= 0.1 - 1e-6
    if name.endswith("_mpc"):
        check_certified_statuses(run_dir)


def check_certified_statuses(run_dir):
    """Every MPC step reports GPAD's certified iteration bound beside its cap, and lies inside the
    operating envelope that bound covers (the flight never left it)."""
    statuses = read_topics(run_dir / "bag", {"/sixton/controller_status"})["/sixton/controller_status"]
    assert len(statuses) >= 3000
    bounds = {s.iteration_bound for s in statuses}
    assert len(bounds) == 1 and bounds.pop() > statuses[0].iteration_limit > 0
    assert all(s.within_certified_envelope for s in statuses)
    assert all(s.iterations <= s.iteration_bound for s in statuses)
    from sixton_msgs.msg import ControllerStatus

    solved = [s for s in statuses if s.solver_status == ControllerStatus.SOLVER_SOLVED]
    assert len(solved) >= 0.99 * len(statuses)
    assert all(0 <= s.suboptimality_bound <= 1.01e-3 * max(1.0, abs(s.cost)) for s in solved)


@pytest.mark.parametrize("case", ["aggressive_wind", "aggressive_battery"])
def test_aggressive_cases_mpc_tracks_and_the_baseline_is_reported(flown, case):
    mpc_errors, _, mv = final_errors(flown(f"{case}_mpc"), f"{case}_mpc")
    assert tracks(mpc_errors), mpc_errors
    check_certified_statuses(flown(f"{case}_mpc"))
    lo, hi = mv_limits()
    assert np.all(mv >= lo - 1e-9) and np.all(mv <= hi + 1e-9)
    pid_errors, _, mv_pid = final_errors(flown(f"{case}_pid"), f"{case}_pid")
    assert np.all(mv_pid >= lo - 1e-9) and np.all(mv_pid <= hi + 1e-9)
    # The paper reports the baseline failing here. Our honest PID may not: record, don't force.
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"{case}.json").write_text(json.dumps({"mpc": mpc_errors, "pid": pid_errors,
                                                      "pid_tracks": tracks(pid_errors)}, indent=2))
    print(f"{case}: MPC errors {mpc_errors}; PID errors {pid_errors} (PID tracks: {tracks(pid_errors)})")


def test_rrd_of_a_run_holds_the_expected_entities(flown):
    from rerun.chunk import RrdReader

    rrd = flown("nominal_mpc") / "run.rrd"
    rows = {}
    for chunk in RrdReader(rrd).stream().to_chunks():
        rows[str(chunk.entity_path)] = rows.get(str(chunk.entity_path), 0) + chunk.num_rows
    for k in ("roll", "pitch", "yaw", "altitude"):
        assert rows[f"/states/{k}/actual"] >= 3000 and rows[f"/states/{k}/reference"] >= 3000
    assert all(rows[f"/mv/mv{i}"] >= 3000 for i in range(1, 7))
    assert rows["/solver/iterations"] >= 3000 and rows["/solver/solve_time_ms"] >= 3000
    assert rows["/world/vehicle"] >= 700  # 25 Hz pose
    for part in ("body", "arms", "rotors"):
        assert rows[f"/world/vehicle/{part}"] == 1


def test_report_holds_figures_and_metrics(flown):
    report = flown("nominal_mpc") / "report"
    assert (report / "states_and_mvs.png").stat().st_size > 10_000
    metrics = json.loads((report / "metrics.json").read_text())[0]
    assert metrics["controller"] == "mpc" and metrics["hard_limit_violation"] == 0
    assert metrics["channels"]["altitude"]["steady_state_error"] < ALT_TOL
    assert metrics["iteration_bound"] > metrics["iteration_limit"] == 2000 and metrics["certified_steps_pct"] == 100
    assert "2000 / " in (report / "metrics.md").read_text()


@pytest.mark.parametrize("name", STRESS_MPC)
def test_stress_scenarios_through_the_stack_keep_the_mpc_off_the_ground_and_within_the_tilt_limit(flown, name):
    """The same promise as tests/test_flight_quality.py, through the nodes and DDS (the MPC node
    gets the battery voltage from VehicleState): every state is recorded, the vehicle never
    touches the ground after take-off, |roll|, |pitch| <= pi/4 + 0.02 rad, no hard limit crossed."""
    run_dir = flown(name)
    msgs = read_topics(run_dir / "bag", {"/sixton/state", "/sixton/motor_command"})
    states = msgs["/sixton/state"]
    assert sorted({s.sequence for s in states}) == list(range(3001))
    h = np.array([s.altitude for s in states])
    airborne = np.argmax(h > 0.3)
    assert airborne > 0
    assert not any(s.on_ground for s in states[airborne:]), "ground contact after take-off"
    tilt = np.array([max(abs(s.roll), abs(s.pitch)) for s in states])
    assert tilt.max() <= math.pi / 4 + 0.02, tilt.max()
    lo, hi = mv_limits()
    mv = np.array([list(m.mv) for m in msgs["/sixton/motor_command"]])
    assert np.all(mv >= lo - 1e-9) and np.all(mv <= hi + 1e-9)
