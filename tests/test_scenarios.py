"""Every shipped scenario flown through the orchestrator with real processes; assertions on what
the MCAP holds, read with rosbags (not with our own reader).

Tolerances (final 3 s of a 30 s run, after every disturbance stopped changing at 20 s):
|phi|, |theta|, |psi| errors within 0.01 rad (0.6 deg: a tenth of the smallest attitude step of
eq. 7, well above sensor-free numerical noise) and |h| error within 0.05 m (1 % of the climb).
"""
import json
import math

import numpy as np
import pytest
from bag_check import ALT_TOL, final_errors, read_topics, tracks
from sixton_core import jsonio
from sixton_orchestration import scenario as scenarios
from testenv import REPO

SCENARIOS = scenarios.available()
PAPER = [s for s in SCENARIOS if not s.startswith(("aggressive", "envelope", "yaw_seam", "horizontal"))]
STRESS_MPC = [s for s in SCENARIOS if s.startswith("envelope") and s.endswith("_mpc")]
RESULTS = REPO / "runs" / "test_scenarios"


def mv_limits():
    from sixton_core.vehicle import VehicleParams, default_params_path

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
        check_certified_statuses(run_dir, name)


def check_certified_statuses(run_dir, name: str):
    """Every MPC step reports GPAD's certified iteration bound beside its cap (the one the same
    law certifies when built in this process from the scenario: the node's parameters reached
    the law), and lies inside the operating envelope that bound covers (the flight never left it)."""
    from sixton_core.vehicle import VehicleParams, default_params_path
    from sixton_orchestration import inprocess

    statuses = read_topics(run_dir / "bag", {"/sixton/controller_status"})["/sixton/controller_status"]
    assert len(statuses) >= 3000
    law = inprocess.build_law(scenarios.load(name), VehicleParams.from_yaml(default_params_path()))
    assert {s.iteration_bound for s in statuses} == {law.iteration_bound}
    assert {s.iteration_limit for s in statuses} == {law.iteration_limit}
    assert law.iteration_bound > law.iteration_limit > 0
    assert all(s.within_certified_envelope for s in statuses)
    assert max(s.iterations for s in statuses) < law.iteration_limit   # no step stopped at the cap
    from sixton_msgs.msg import ControllerStatus

    solved = [s for s in statuses if s.solver_status == ControllerStatus.SOLVER_SOLVED]
    assert len(solved) >= 0.99 * len(statuses)
    assert all(0 <= s.suboptimality_bound <= 1.01e-3 * max(1.0, abs(s.cost)) for s in solved)


@pytest.mark.parametrize("case", ["aggressive_wind", "aggressive_battery"])
def test_aggressive_cases_mpc_tracks_and_the_baseline_is_reported(flown, case):
    mpc_errors, _, mv = final_errors(flown(f"{case}_mpc"), f"{case}_mpc")
    assert tracks(mpc_errors), mpc_errors
    check_certified_statuses(flown(f"{case}_mpc"), f"{case}_mpc")
    lo, hi = mv_limits()
    assert np.all(mv >= lo - 1e-9) and np.all(mv <= hi + 1e-9)
    pid_errors, _, mv_pid = final_errors(flown(f"{case}_pid"), f"{case}_pid")
    assert np.all(mv_pid >= lo - 1e-9) and np.all(mv_pid <= hi + 1e-9)
    # The paper reports the baseline failing here; ours does not (scripts/bench_flight.py's
    # aggressive rows): it tracks too, and a change that breaks it shows here
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"{case}.json").write_text(jsonio.dumps({"mpc": mpc_errors, "pid": pid_errors,
                                                        "pid_tracks": tracks(pid_errors)}, indent=2))
    assert tracks(pid_errors), pid_errors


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
    assert all(rows[f"/wind/wind_{axis}"] >= 3000 for axis in ("east", "north", "up"))
    for part in ("body", "arms", "rotors"):
        assert rows[f"/world/vehicle/{part}"] == 1


def _rrd_scalars(reader, entity: str) -> dict[int, float]:
    """sim time [ms, rounded: the .rrd's nanoseconds come from float seconds] -> the scalar an
    entity of the .rrd holds there (the first of a time)."""
    out: dict[int, float] = {}
    for chunk in reader.stream().to_chunks():
        batch = chunk.to_record_batch() if str(chunk.entity_path) == entity else None
        if batch is not None and "Scalars:scalars" in batch.schema.names:   # not the static line style
            times = batch.column("sim_time").cast("int64").to_pylist()
            for t, v in zip(times, batch.column("Scalars:scalars").to_pylist(), strict=True):
                out.setdefault(round(t / 1e6), v[0])
    return out


def test_rrd_channels_hold_the_bags_values_and_the_file_its_blueprint(flown):
    """What the viewer shows is what was flown: each state channel of the .rrd equals the bag's
    value at the same sim time (the bag read with rosbags), and the blueprint read back from the
    file lays out the views a user expects."""
    from rerun.chunk import RrdReader

    run_dir = flown("nominal_mpc")
    reader = RrdReader(run_dir / "run.rrd")
    states = read_topics(run_dir / "bag", {"/sixton/state"})["/sixton/state"]
    bag = {}
    for s in states:
        bag.setdefault(round(s.header.stamp.sec * 1e3 + s.header.stamp.nanosec / 1e6), s)
    for channel in ("roll", "pitch", "yaw", "altitude"):
        shown = _rrd_scalars(reader, f"/states/{channel}/actual")
        assert len(shown) >= 3000 and set(shown) <= set(bag)
        wrong = [t for t, v in shown.items() if v != pytest.approx(getattr(bag[t], channel), abs=1e-12)]
        assert wrong == [], f"{channel}: {len(wrong)} values differ from the bag, first at {wrong[:3]} ms"
    for name, axis in (("east", "x"), ("north", "y"), ("up", "z")):
        shown = _rrd_scalars(reader, f"/wind/wind_{name}")
        assert len(shown) >= 3000 and set(shown) <= set(bag)
        assert all(v == getattr(bag[t].wind_velocity, axis) for t, v in shown.items()), name
    blueprint = reader.blueprints()
    assert len(blueprint) == 1
    views = set()
    for chunk in reader.stream(store=blueprint[0]).to_chunks():
        batch = chunk.to_record_batch()
        if "ViewBlueprint:class_identifier" in batch.schema.names:
            views.add((batch.column("ViewBlueprint:class_identifier").to_pylist()[0][0],
                       batch.column("ViewBlueprint:space_origin").to_pylist()[0][0],
                       batch.column("ViewBlueprint:display_name").to_pylist()[0][0]))
    assert views == {("TimeSeries", "/states/roll", "roll [rad]"), ("TimeSeries", "/states/pitch", "pitch [rad]"),
                     ("TimeSeries", "/states/yaw", "yaw [rad]"), ("TimeSeries", "/states/altitude", "altitude [m]"),
                     ("TimeSeries", "/mv", "MV [(RPS)^2] and hard limits"),
                     ("TimeSeries", "/solver/iterations", "solver iterations"),
                     ("TimeSeries", "/solver/solve_time_ms", "solve time [ms]"),
                     ("TimeSeries", "/wind", "wind, world ENU [m/s]"), ("3D", "/world", "vehicle")}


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
