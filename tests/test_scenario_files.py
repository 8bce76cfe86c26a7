"""Scenario files are checked against the nodes' schemas before any process starts: a wrong key,
type or range in a controller or shaper block, or a block for the controller the scenario does
not fly, is an error naming it (issue: a typo in `mpc:` flew on the default weights, exit 0)."""
import subprocess
import sys

import pytest
import yaml
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios
from testenv import REPO, child_env

BASE = {"controller": "mpc", "duration_s": 1.0,
        "setpoints": [{"time_s": 0.0, "roll": 0.0, "pitch": 0.0, "yaw": 0.0, "altitude": 1.0}]}


@pytest.mark.parametrize(("extra", "message"), [
    ({"mpc": {"state_wieghts": [1.0] * 8}}, r"mpc: unknown MPC parameter\(s\) \['state_wieghts'\]"),
    ({"mpc": {"horizon": "twenty"}}, "mpc: parameter 'horizon' must be an integer"),
    ({"mpc": {"horizon": 0}}, r"mpc: parameter 'horizon' must be in \[1, 200\]"),
    ({"mpc": {"control_horizon": 30}}, "control_horizon"),
    ({"pid": {"angle_kp": [1.0, 2.0, 3.0]}}, "pid: a block for the PID, but the scenario flies the MPC"),
    ({"controller": "pid", "pid": {"angle_kpp": [1.0, 2.0, 3.0]}}, r"pid: unknown PID parameter\(s\) \['angle_kpp'\]"),
    ({"controller": "pid", "pid": {"rate_kp": [1.0, 2.0]}},
     "pid: parameter 'rate_kp' must be a list of 3 finite numbers"),
    ({"shaper": {"mdoe": "slew"}}, r"shaper: unknown key\(s\) \['mdoe'\]"),
    ({"shaper": {"rate_limits": [1.0, -1.0, 1.0, 1.0]}}, "shaper: shaper rate_limits must be 4 numbers > 0"),
    ({"mpc": {"stale_timeout_s": "soon"}}, "mpc: parameter 'stale_timeout_s' must be a finite number"),
    # the simulator's ranges, before any process starts
    ({"disturbances": {"attitude_noise_rad": 2}}, r"disturbances.attitude_noise_rad: must be <= 1"),
    ({"disturbances": {"altitude_noise_m": -0.1}}, r"disturbances.altitude_noise_m: must be >= 0"),
    ({"duration_s": 2e6}, r"duration_s: must be <= 1e\+06"),
])
def test_a_bad_block_is_an_error_naming_the_key(extra, message):
    with pytest.raises(scenarios.ScenarioError, match=message):
        scenarios.parse({**BASE, **extra}, "bad")


def test_a_valid_block_reaches_the_law():
    sc = scenarios.parse({**BASE, "mpc": {"horizon": 30, "profile": "paper", "stale_timeout_s": 0.05}}, "ok")
    from sixton_core.vehicle import VehicleParams, default_params_path

    law = inprocess.build_law(sc, VehicleParams.from_yaml(default_params_path()))
    assert law.settings.horizon == 30 and law.settings.terminal_cost == "none"   # paper profile


def test_the_run_writes_the_blocks_as_the_nodes_declare_them(tmp_path):
    """An integer for a float parameter (rho_stage: 1000, rate_limits: [1, 1, 1, 10]) is valid in a
    scenario; the node's parameter file holds it as a float (rclpy refuses an INTEGER for a DOUBLE)."""
    from sixton_orchestration.runner import node_specs

    sc = scenarios.parse({**BASE, "mpc": {"rho_stage": 1000, "horizon": 30},
                          "shaper": {"rate_limits": [1, 1, 1, 10]}}, "ints")
    node_specs(sc, tmp_path, tmp_path / "bag", respawn_controller=False)
    controller = yaml.safe_load((tmp_path / "params" / "controller.yaml").read_text())
    law = next(iter(controller.values()))["ros__parameters"]
    assert law["rho_stage"] == 1000.0 and isinstance(law["rho_stage"], float) and law["horizon"] == 30
    assert isinstance(law["horizon"], int)
    shaper = next(iter(yaml.safe_load((tmp_path / "params" / "shaper.yaml").read_text()).values()))
    assert all(isinstance(v, float) for v in shaper["ros__parameters"]["rate_limits"])
    with pytest.raises(scenarios.ScenarioError, match="duration_s"):
        sc.with_overrides(duration_s=2e6)


def test_switching_the_controller_checks_the_other_block():
    sc = scenarios.parse({**BASE, "mpc": {"horizon": 30}}, "ok")
    with pytest.raises(scenarios.ScenarioError, match="pid"):
        scenarios.parse({**BASE, "controller": "pid", "pid": {"angle_kp": [1.0]}}, "bad")
    assert sc.with_overrides(controller="pid").controller == "pid"   # an empty pid block is valid


def test_the_orchestrator_refuses_a_typo_before_take_off(tmp_path):
    path = tmp_path / "typo.yaml"
    path.write_text(yaml.safe_dump({**BASE, "mpc": {"state_wieghts": [1.0] * 8}}))
    result = subprocess.run([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "run", str(path),
                             "--out", str(tmp_path / "run")], env=child_env(), capture_output=True, text=True,
                            timeout=60)
    out = result.stdout + result.stderr
    assert result.returncode != 0, out
    assert "state_wieghts" in out and "Traceback" not in out, out
    assert not (tmp_path / "run" / "bag").exists()   # nothing flew


def test_every_shipped_scenario_passes_its_checks():
    for name in scenarios.available():
        scenarios.load(name)
