"""Campaigns: files validated like scenarios, runs reproducible from (seed, index), a table that
keeps every finished run and resumes, success rates with Wilson intervals."""
import subprocess
import sys

import numpy as np
import pytest
import yaml
from sixton_orchestration import campaign as campaigns
from sixton_orchestration import programs
from testenv import REPO, child_env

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
    ({"mpc": {"horizn": 20}}, "mpc: .*horizn"),
    ({"mpc": {"implementation": "fortran"}}, "implementation"),
    ({"pid": "fast"}, "pid: expected a mapping"),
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


@pytest.mark.parametrize("name", ["robustness", "delay_sweep", "envelope", "maneuvers"])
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
    from sixton_core.vehicle import VehicleParams, default_params_path
    from sixton_orchestration import inprocess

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
    takes the place of the row Goldfarb and Idnani's ratio test picks (GPAD_EXACT_FINISH_DEPENDENT_TOL)
    instead of ending the try, and no step iterates."""
    from sixton_core.vehicle import VehicleParams, default_params_path
    from sixton_orchestration import inprocess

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


# --- maneuvers: sampled set-point programs, a verdict for them, a held-out seed -----------------
PROGRAM = {"scenarios": ["nominal_mpc"], "controllers": ["pid"], "count": 2, "seed": 7, "holdout_seed": 8,
           "duration_s": 8.0, "program": {"first_event_s": [1.0, 1.5], "event_gap_s": [0.5, 1.0],
                                          "final_hold_s": 4.0, "gust_start_s": [1.0, 3.0]}}


def test_the_shipped_campaigns_sample_what_they_sampled_before_programs_existed():
    """The robustness, delay_sweep and envelope tables stay bit-identical: their first 1000 runs'
    parameters, hashed as they were before campaigns could carry a program."""
    import hashlib
    import json

    pinned = {"robustness": "933362edd967d5d9378ed96c12f7298b91679e2fb4e0204705965005747b19df",
              "delay_sweep": "cb1446e52da973053bfaebb5775fc544d8343fa95ab75234ad08c0481d985daa",
              "envelope": "4a6da985d8b8ac5befe8e97c39e90c708903f90a56e0cb2503d90b26f79252e6"}
    for name, digest in pinned.items():
        c = campaigns.load(name)
        assert c.program is None and c.flown == "seed"
        text = json.dumps([c.sample(k) for k in range(1000)], sort_keys=True)
        assert hashlib.sha256(text.encode()).hexdigest() == digest, name


@pytest.mark.parametrize(("change", "message"), [
    ({"program": {"tilt_amplitud_rad": [0.1, 1.2]}}, r"program: unknown key\(s\) \['tilt_amplitud_rad'\]"),
    ({"program": {"tilt_amplitude_rad": [1.2, 0.1]}}, r"program.tilt_amplitude_rad: need lo <= hi"),
    ({"program": {"tilt_amplitude_rad": [0.1, 2.0]}}, r"program.tilt_amplitude_rad: must lie within"),
    ({"program": {"tilt_amplitude_rad": 1.2}}, r"program.tilt_amplitude_rad: expected \[lo, hi\]"),
    ({"program": {"final_hold_s": 2.0, "first_event_s": [1.0, 1.5]}}, r"program.final_hold_s: must lie in \[4.0"),
    ({"program": {"final_altitude_m": [0.5, 2.0], "final_hold_s": 4.0}}, r"program.final_altitude_m: must lie within"),
    ({"program": {"events": {"loop": 1.0}}}, r"program.events: unknown event kind\(s\) \['loop'\]"),
    ({"program": {"events": dict.fromkeys(programs.EVENT_KINDS, 0.0)}}, r"program.events: weights must be"),
    ({"program": {"battery_sag_share": "half"}}, r"program.battery_sag_share: expected a finite number"),
    ({"program": {"final_hold_s": 4.0}, "duration_s": 5.0}, r"duration_s: a program needs a flight of at least"),
    ({"holdout_seed": None}, r"holdout_seed: required for a campaign with a program"),
    ({"holdout_seed": 7}, r"holdout_seed: must differ from seed \(7\)"),
    ({"holdout_seed": -1}, r"holdout_seed: expected an int >= 0"),
    ({"parameters": {"environment.battery_v": {"uniform": [11, 14]}}},
     r"parameters: \['environment.battery_v'\] beside a program"),
])
def test_a_bad_program_or_holdout_seed_is_an_error_naming_the_field(change, message):
    data = {**PROGRAM, **change}
    data = {k: v for k, v in data.items() if v is not None}
    with pytest.raises(campaigns.CampaignError, match=message):
        campaigns.parse(data, "bad")


def test_a_programs_run_flies_its_program_from_seed_and_index_alone():
    with_program = campaigns.parse({**PROGRAM, "parameters": BASE["parameters"], "count": 1000}, "p")
    without = campaigns.parse(BASE, "b")
    for k in range(3):
        params = with_program.sample(k)
        # the parameters' draws are those of the same campaign without a program
        assert {n: v for n, v in params.items() if not n.startswith("program.")} == without.sample(k)
        assert params == campaigns.parse(PROGRAM | {"parameters": BASE["parameters"]}, "q").sample(k)
        assert params["program.events"] >= 1
        sc = campaigns.run_scenario(with_program, params, "pid", k)
        program = with_program.program_of(k)
        assert sc.setpoints == program.setpoints and sc.battery == program.battery and sc.wind_up == program.wind_up
    assert with_program.program_of(0) != with_program.program_of(1)
    assert with_program.holdout().program_of(0) != with_program.program_of(0)
    with pytest.raises(campaigns.CampaignError, match="holdout_seed: campaign b has none"):
        without.holdout()


def test_the_holdout_flies_the_held_out_seeds_programs(tmp_path):
    import json

    import pyarrow.parquet as pq

    path = tmp_path / "prog.yaml"
    path.write_text(yaml.safe_dump(dict(PROGRAM, count=1)))
    camp = campaigns.load(path)
    held = camp.holdout()
    assert (held.seed, held.flown, held.out_name()) == (8, "holdout_seed", "campaign_prog_holdout")
    assert camp.out_name() == "campaign_prog"
    results = campaigns.run_campaign(path, tmp_path / "held", workers=1, holdout=True, progress=lambda _: None)
    row = {k: v[0] for k, v in pq.read_table(results).to_pydict().items()}
    assert row["error"] == ""
    program_columns = {k: v for k, v in held.sample(0).items() if k.startswith("program.")}
    assert {k: row[k] for k in program_columns} == program_columns
    assert program_columns != {k: v for k, v in camp.sample(0).items() if k.startswith("program.")}
    # the row is the held-out run's flight, not the seed's
    assert row["altitude_iae"] == campaigns.fly_run(held, 0, "pid")["altitude_iae"]
    assert row["altitude_iae"] != campaigns.fly_run(camp, 0, "pid")["altitude_iae"]
    assert json.loads((tmp_path / "held" / "flown.json").read_text()) == {"campaign": "prog", "flown": "holdout_seed",
                                                                          "seed": 8}
    with pytest.raises(campaigns.CampaignError, match="holds the runs of"):
        campaigns.run_campaign(path, tmp_path / "held", resume=True, progress=lambda _: None)
    document = campaigns.summary_document(held, results)
    assert (document["flown"], document["seed"]) == ("holdout_seed", 8)
    assert document["controllers"]["pid"]["maneuvers"]["flown_runs"] == 1


def test_the_command_line_flies_the_held_out_seed_and_says_so(tmp_path):
    import json

    path = tmp_path / "prog.yaml"
    path.write_text(yaml.safe_dump(dict(PROGRAM, count=1, duration_s=7.0)))
    result = subprocess.run([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "campaign", str(path),
                             "--holdout", "--workers", "1", "--out", str(tmp_path / "o")], env=child_env(),
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert (summary["campaign"], summary["flown"], summary["seed"]) == ("prog", "holdout_seed", 8)
    assert summary["controllers"]["pid"]["runs"] == 1 and "holdout_seed 8" in result.stdout
    path.write_text(yaml.safe_dump({**BASE, "count": 1}))
    result = subprocess.run([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "campaign", str(path),
                             "--holdout", "--out", str(tmp_path / "p")], env=child_env(), capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2 and "holdout_seed" in result.stderr and "Traceback" not in result.stderr


def _table(tmp_path, rows):
    import pyarrow as pa
    import pyarrow.parquet as pq

    keys = list(dict.fromkeys(k for r in rows for k in r))
    path = tmp_path / "results.parquet"
    pq.write_table(pa.Table.from_pylist([{k: r.get(k) for k in keys} for r in rows]), path)
    return path


def test_the_maneuvers_summary_keeps_raised_runs_apart_and_reads_the_yaw_travel(tmp_path):
    def run(ok, travel, shortest, iae, **kw):
        return {"run_index": 0, "controller": "mpc", "program.events": 5, "success": ok, "no_ground_contact": ok,
                "tilt_limit_held": True, "settled": ok, "roll_iae": iae, "pitch_iae": iae, "yaw_iae": iae,
                "altitude_iae": iae, "hard_limit_steps": 3, "iterations_max": 0.0, "yaw_travel_rad": travel,
                "yaw_shortest_rad": shortest, "error": "", **kw}

    rows = [run(True, 1.0, 1.0, 1.0), run(True, 1.04, 1.0, 2.0), run(False, 4.0, 2.0, 9.0),
            run(True, 3.0, 0.2, 3.0),                          # too little yaw asked: no ratio
            {"run_index": 1, "controller": "mpc", "success": False, "error": "RuntimeError: boom"}]
    s = campaigns.summarise(_table(tmp_path, rows))["mpc"]
    assert (s["runs"], s["successes"], s["crashed_runs"]) == (5, 3, 1)     # the robustness summary's meaning
    m = s["maneuvers"]
    assert (m["flown_runs"], m["errors"], m["successes"]) == (4, 1, 3) and m["success_rate"] == 0.75
    assert m["wilson95"] == list(campaigns.wilson_interval(3, 4))
    assert m["failures"] == {"ground_contact": 1, "tilt_limit_exceeded": 0, "not_settled": 1}
    assert m["median_iae"] == {"roll": 2.5, "pitch": 2.5, "yaw": 2.5, "altitude": 2.5}
    # no program.seam_crossings column in this table: no seam programs to judge apart
    assert m["yaw_travel"] == {"runs": 3, "ratio_median": 1.04, "within_5pct_share": pytest.approx(2 / 3),
                               "seam": {"runs": 0, "ratio_median": None, "within_5pct_share": None}}
    no_yaw = [{k: v for k, v in r.items() if not k.startswith("yaw_")} for r in rows]
    assert campaigns.summarise(_table(tmp_path, no_yaw))["mpc"]["maneuvers"]["yaw_travel"] is None
    plain = [{k: v for k, v in r.items() if not k.startswith("program.")} for r in rows]
    assert "maneuvers" not in campaigns.summarise(_table(tmp_path, plain))["mpc"]


def test_results_put_the_held_out_seed_beside_the_seed_and_say_where_it_is_worse():
    from sixton_bench import results

    def entry(flown, seed, rate, roll_iae):
        m = {"flown_runs": 100, "errors": 0, "successes": round(100 * rate), "success_rate": rate,
             "wilson95": list(campaigns.wilson_interval(round(100 * rate), 100)),
             "failures": {"ground_contact": 1, "tilt_limit_exceeded": 2, "not_settled": 3},
             "median_iae": {"roll": roll_iae, "pitch": 1.0, "yaw": 1.0, "altitude": 1.0},
             "hard_limit_steps_median": 10.0, "runs_with_hard_limit_steps": 50, "yaw_travel": None}
        return {"description": "d", "flown": flown, "seed": seed, "count": 100, "workers": 2, "flight_s": 30.0,
                "wall_s": 10.0, "flights": 200, "flights_per_s": 20.0, "table": "t", "law_commit": f"law{seed}",
                "summary": {"mpc": {"runs": 100, "successes": m["successes"], "success_rate": rate,
                                    "wilson95": m["wilson95"], "maneuvers": m}}}

    c = entry("seed", 4, 0.9, 1.0)
    c["holdout"] = entry("holdout_seed", 104, 0.7, 0.5)
    text = "\n".join(results.campaigns_section({"campaigns": {"maneuvers": c}}))
    assert "| MPC, seed | MPC, held out |" in text and "`holdout_seed: 104`" in text
    assert "MPC success 70.0 % against 90.0 % (below the seed's 95 % interval)" in text
    assert "roll IAE" not in text.split("Where the held-out")[1]          # better on roll: not listed
    c["holdout"] = entry("holdout_seed", 104, 0.95, 0.5)
    assert "No held-out figure is worse" in "\n".join(results.campaigns_section({"campaigns": {"maneuvers": c}}))
    block = results.readme_campaigns_block({"campaigns": {"maneuvers": c}})
    # each seed's row names the laws it flew (a seed re-run on a newer law than the other's)
    assert "seed (seed 4, law law4)" in block and "held out (holdout_seed 104, law law104)" in block
    section = "\n".join(results.campaigns_section({"campaigns": {"maneuvers": c}}))
    assert "`holdout_seed: 104`, laws of commit law104" in section


def test_the_shipped_maneuvers_campaign_chooses_on_one_seed_and_judges_on_another():
    c = campaigns.load("maneuvers")
    assert c.program is not None and c.holdout_seed is not None and c.holdout_seed != c.seed
    assert c.count >= 1000 and set(c.controllers) == {"mpc", "pid"} and 25.0 <= c.duration_s <= 35.0


def test_a_reused_law_flies_each_run_as_a_new_one_does():
    """fly_run builds a configuration's law once per process and resets it per run
    (campaign._cached_law): the rows equal those of a law built for the run alone."""
    from sixton_core.vehicle import VehicleParams, default_params_path

    c = campaigns.load("maneuvers")
    fresh = VehicleParams.from_yaml(default_params_path())   # a given vehicle: a new law each run
    for controller in ("mpc", "pid"):
        campaigns._LAWS.clear()
        reused = [campaigns.fly_run(c, k, controller) for k in (3, 1)]   # run 1 after run 3 on one law
        assert len(campaigns._LAWS) == 1
        new = [campaigns.fly_run(c, k, controller, vehicle=fresh) for k in (3, 1)]
        for a, b in zip(reused, new, strict=True):
            assert not a["error"], a["error"]
            drop = set(campaigns.TIMING_COLUMNS)
            # repr: a NaN figure equals itself
            assert {k: repr(v) for k, v in a.items() if k not in drop} == \
                {k: repr(v) for k, v in b.items() if k not in drop}


def test_a_campaigns_controller_block_reaches_each_runs_controller_and_only_it():
    c = campaigns.parse({**BASE, "mpc": {"precision": "float"}}, "blocks")
    params = c.sample(0)
    assert campaigns.run_scenario(c, params, "mpc", 0).mpc["precision"] == "float"
    assert "precision" not in campaigns.run_scenario(c, params, "pid", 0).pid
