"""Campaigns: files validated like scenarios, runs reproducible from (seed, index), a table that
keeps every finished run and resumes, success rates with Wilson intervals."""
import subprocess
import sys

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
