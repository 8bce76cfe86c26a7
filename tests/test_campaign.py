"""Campaigns: files validated like scenarios, runs reproducible from (seed, index), a table that
keeps every finished run and resumes, success rates with Wilson intervals."""
import subprocess
import sys

import numpy as np
import pytest
import yaml
from testenv import REPO, child_env

sys.path.insert(0, str(REPO / "scripts"))
from orchestration import campaign as campaigns

BASE = {"scenarios": ["nominal_mpc"], "controllers": ["mpc"], "count": 3, "seed": 7, "duration_s": 3.0,
        "parameters": {"vehicle.mass_scale": {"uniform": [0.9, 1.1]}, "loop.command_delay_steps": {"grid": [0, 2]},
                       "sensors.attitude_noise_rad": {"normal": {"mean": 0.001, "std": 0.001, "min": 0.0,
                                                                 "max": 0.002}}}}


@pytest.mark.parametrize(("change", "message"), [
    ({"cuont": 3}, r"unknown key\(s\) \['cuont'\]"),
    ({"parameters": {"vehicle.mass": {"uniform": [0.9, 1.1]}}}, r"parameters: unknown key\(s\) \['vehicle.mass'\]"),
    ({"parameters": {"vehicle.mass_scale": {"gauss": [0.9, 1.1]}}}, "unknown distribution 'gauss'"),
    ({"parameters": {"vehicle.mass_scale": {"uniform": [1.1, 0.9]}}}, "need lo <= hi"),
    ({"parameters": {"vehicle.mass_scale": {"normal": {"mean": 1.0}}}}, r"expected \{mean, std, min, max\}"),
    ({"controllers": ["lqr"]}, "controllers: expected a list of mpc and/or pid"),
    ({"scenarios": ["no_such_scenario"]}, "scenarios: cannot read scenario"),
    ({"count": 0}, "count: expected an int >= 1"),
])
def test_a_bad_campaign_file_is_an_error_naming_the_field(change, message):
    with pytest.raises((campaigns.CampaignError, ValueError), match=message):
        campaigns.parse({**BASE, **change}, "bad")


def test_a_runs_parameters_come_from_seed_and_index_alone():
    a, b = campaigns.parse(BASE, "a"), campaigns.parse(dict(BASE, count=1000), "b")
    assert [a.sample(k) for k in range(3)] == [b.sample(k) for k in range(3)]
    assert a.sample(1) != a.sample(2)
    assert [a.sample(k)["loop.command_delay_steps"] for k in range(4)] == [0, 2, 0, 2]   # grid: exact
    assert all(0.0 <= a.sample(k)["sensors.attitude_noise_rad"] <= 0.002 for k in range(50))
    assert campaigns.parse(dict(BASE, seed=8), "c").sample(0) != a.sample(0)


def test_wilson_interval_known_values():
    lo, hi = campaigns.wilson_interval(0, 10)
    assert lo == 0 and hi == pytest.approx(0.2775, abs=1e-3)
    lo, hi = campaigns.wilson_interval(50, 100)
    assert lo == pytest.approx(0.4038, abs=1e-3) and hi == pytest.approx(0.5962, abs=1e-3)


def test_a_small_campaign_runs_resumes_and_summarises(tmp_path):
    import pyarrow.parquet as pq

    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(dict(BASE, controllers=["mpc", "pid"])))
    out = tmp_path / "out"
    results = campaigns.run_campaign(path, out, workers=2, count=2, progress=lambda _: None)
    table = pq.read_table(results).to_pydict()
    assert sorted(zip(table["run_index"], table["controller"], strict=True)) == [
        (0, "mpc"), (0, "pid"), (1, "mpc"), (1, "pid")]
    assert all(e == "" for e in table["error"])
    assert table["vehicle.mass_scale"][0] == campaigns.load(path).sample(table["run_index"][0])["vehicle.mass_scale"]
    with pytest.raises(campaigns.CampaignError, match="--resume"):
        campaigns.run_campaign(path, out, count=2, progress=lambda _: None)
    said = []
    results = campaigns.run_campaign(path, out, workers=2, count=3, resume=True, progress=said.append)
    assert "4 done, 2 to fly" in said[0]
    assert len(pq.read_table(results)) == 6
    summary = campaigns.summarise(results)
    assert {c: s["runs"] for c, s in summary.items()} == {"mpc": 3, "pid": 3}
    # the solver's worst step, from the table's iterations_max: the PID has no solver
    table = pq.read_table(results).to_pydict()
    mpc_its = [v for v, c in zip(table["iterations_max"], table["controller"], strict=True) if c == "mpc"]
    assert summary["pid"]["iterating_runs"] == 0 and summary["pid"]["iterations_max"] == 0
    assert summary["mpc"]["iterating_runs"] == sum(v > 0 for v in mpc_its)
    assert summary["mpc"]["iterating_successful_runs"] == sum(
        v > 0 and ok for v, ok, c in zip(table["iterations_max"], table["success"], table["controller"], strict=True)
        if c == "mpc")
    assert summary["mpc"]["iterations_max"] == max(mpc_its)


def test_the_command_line_reports_a_bad_file_in_one_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({**BASE, "cuont": 1}))
    result = subprocess.run([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "campaign", str(path),
                             "--out", str(tmp_path / "o")], env=child_env(), capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 2 and "cuont" in result.stderr and "Traceback" not in result.stderr, result.stderr


@pytest.mark.parametrize("name", ["robustness", "delay_sweep", "envelope"])
def test_shipped_campaigns_load(name):
    c = campaigns.load(name)
    assert c.count >= 1000 and set(c.controllers) == {"mpc", "pid"}


def _campaign_file(tmp_path, **changes):
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump({**BASE, "controllers": ["mpc", "pid"], **changes}))
    return path


def test_the_ray_engine_gives_the_local_engines_table_bit_for_bit(tmp_path):
    """A local Ray of two workers and a 20-run campaign: the same rows, NaN and all, as the
    process pool (but the wall-clock columns)."""
    path = _campaign_file(tmp_path, count=20, duration_s=2.0)
    local = campaigns.run_campaign(path, tmp_path / "local", workers=2, progress=lambda _: None)
    ray = campaigns.run_campaign(path, tmp_path / "ray", workers=2, engine="ray", progress=lambda _: None)
    import pyarrow.parquet as pq

    table = pq.read_table(local).to_pydict()
    assert len(table["run_index"]) == 40 and all(e == "" for e in table["error"])
    assert len(set(table["vehicle.mass_scale"])) == 20          # 20 different vehicles really flew
    assert campaigns.table_bytes(local) == campaigns.table_bytes(ray)
    assert campaigns.table_bytes(local) != campaigns.table_bytes(
        campaigns.run_campaign(_campaign_file(tmp_path, count=20, duration_s=2.0, seed=8), tmp_path / "other",
                               workers=2, progress=lambda _: None))   # a table that can differ does


def test_dds_mode_rows_and_states_equal_the_in_process_ones(tmp_path):
    """The full stack as processes, the simulator flying each run's perturbed vehicle: the same
    row as in process, and the recorded states (--record) are the in-process flight's."""
    from bag_check import read_topics
    from orchestration import inprocess
    from sixton_sim.vehicle import VehicleParams, default_params_path

    path = _campaign_file(tmp_path, count=2, duration_s=3.0)
    ours = campaigns.run_campaign(path, tmp_path / "inprocess", workers=2, record=(1,), progress=lambda _: None)
    dds = campaigns.run_campaign(path, tmp_path / "dds", workers=2, mode="dds", record=(1,), progress=lambda _: None)
    assert campaigns.table_bytes(ours) == campaigns.table_bytes(dds)
    camp = campaigns.load(path)
    params = camp.sample(1)
    assert params["vehicle.mass_scale"] != 1.0
    nominal = VehicleParams.from_yaml(default_params_path())
    sc = campaigns.run_scenario(camp, params, "mpc", 1)
    # the controller keeps the nominal model; the simulator flies the perturbed vehicle
    data = inprocess.fly(sc, vehicle=campaigns.perturbed_vehicle(nominal, params), law=inprocess.build_law(sc, nominal))
    states = {}
    for s in read_topics(tmp_path / "dds" / "bags" / "00001_mpc" / "bag", {"/sixton/state"})["/sixton/state"]:
        states.setdefault(s.sequence, s)
    assert sorted(states) == list(range(len(data.state.t)))
    for key in ("roll", "pitch", "yaw", "altitude", "climb_rate"):
        assert np.array_equal([getattr(states[q], key) for q in sorted(states)], data.state[key]), key
    nominal_flight = inprocess.fly(sc, vehicle=nominal)     # and the perturbation did act in the node
    assert not np.array_equal(nominal_flight.state["altitude"], data.state["altitude"])
    # --record in process writes the bag the stack's recorder wrote: every topic, and each step's
    # state, reference, command and status the same message (first copy of a lockstep re-send)
    topics = ("/sixton/state", "/sixton/reference", "/sixton/motor_command", "/sixton/controller_status",
              "/sixton/setpoint", "/clock", "/sixton/sim_status")
    bags = [read_topics(tmp_path / d / "bags" / "00001_mpc" / "bag", set(topics)) for d in ("inprocess", "dds")]
    assert all(bag[t] for bag in bags for t in topics), {t: [len(b[t]) for b in bags] for t in topics}

    def per_step(messages, key):
        out = {}
        for msg in messages:
            out.setdefault(key(msg), msg)
        return out

    ignore = {"compute_time", "solve_time"}   # wall-clock figures of the step
    for topic, key in (("/sixton/state", lambda m: m.sequence),
                       ("/sixton/reference", lambda m: (m.header.stamp.sec, m.header.stamp.nanosec)),
                       ("/sixton/motor_command", lambda m: m.state_sequence),
                       ("/sixton/controller_status", lambda m: m.state_sequence)):
        mine, theirs = (per_step(bag[topic], key) for bag in bags)
        if topic == "/sixton/reference":   # the shaper node also sends one for the state after the last
            theirs = {k: v for k, v in theirs.items() if k in mine or k <= max(mine)}
        assert sorted(mine) == sorted(theirs), topic
        fields = [f for f in mine[next(iter(mine))].__dataclass_fields__ if f not in ignore]
        for k in mine:
            for f in fields:
                a, b = getattr(mine[k], f), getattr(theirs[k], f)
                assert np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b, (topic, k, f, a, b)


def test_a_run_over_its_time_budget_is_a_row_with_its_reason(tmp_path):
    results = campaigns.run_campaign(_campaign_file(tmp_path, count=2, duration_s=30.0), tmp_path / "o", workers=2,
                                     run_timeout_s=0.05, progress=lambda _: None)
    import pyarrow.parquet as pq

    errors = pq.read_table(results).to_pydict()["error"]
    assert len(errors) == 4 and all("FlightTimeoutError" in e and "wall-time budget" in e for e in errors), errors


@pytest.mark.parametrize(("kwargs", "message"), [({"engine": "spark"}, "engine: expected one of local, ray"),
                                                 ({"mode": "ros"}, "mode: expected one of inprocess, dds"),
                                                 ({"record": (5,), "mode": "dds"}, r"record: run indices")])
def test_bad_engine_mode_or_record_is_an_error_naming_it(tmp_path, kwargs, message):
    with pytest.raises(campaigns.CampaignError, match=message):
        campaigns.run_campaign(_campaign_file(tmp_path), tmp_path / "o", progress=lambda _: None, **kwargs)


def test_the_lift_limited_corner_is_solved_by_the_exact_finish_without_iterating():
    """The robustness campaign's three vehicles whose steps iterated (heavy, weak rotors, low
    battery: rotors at their limits for 10-17 s; 71-303 GPAD iterations a step). Their QPs hold 26
    rows active at rank 10, so the finish's joining row often depends on the working rows; it now
    takes the place of the row Goldfarb and Idnani's ratio test picks (GPAD_POLISH_DEPENDENT_TOL)
    instead of ending the try, and no step iterates."""
    from orchestration import inprocess
    from sixton_sim.vehicle import VehicleParams, default_params_path

    robustness = campaigns.load("robustness")
    nominal = VehicleParams.from_yaml(default_params_path())
    for index in (96, 696, 736):
        params = robustness.sample(index)
        assert params["vehicle.mass_scale"] > 1.1 and params["environment.battery_v"] < 12.5  # the corner
        sc = campaigns.run_scenario(robustness, params, "mpc", index)
        data = inprocess.fly(sc, vehicle=campaigns.perturbed_vehicle(nominal, params),
                             law=inprocess.build_law(sc, nominal))
        assert data.status["iterations"].max() == 0, index
        assert data.status["polish_steps"].max() > 2   # the finish did change rows
