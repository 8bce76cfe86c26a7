"""One parameter schema (issue #33, item 3): every node declares its parameters from its Param
table and nothing else, the orchestrator validates scenario blocks against the same tables,
each default is written once, and docs/parameters.md is what the tables say."""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]

# each node as its module builds it: (module, class), the schema names it must declare
_DECLARED = r"""
import json, sys
import rclpy
from sixton_core.controller_parameters import ROS_PARAMETERS
rclpy.init()
out = {}
for module, cls in json.loads(sys.argv[1]):
    mod = __import__(module, fromlist=[cls])
    node = getattr(mod, cls)()
    out[cls] = sorted(n for n in node._parameters if n not in ROS_PARAMETERS)
    node.destroy_node()
rclpy.shutdown()
print(json.dumps(out))
"""
NODES = [("sixton_mpc.mpc_node", "MpcNode"), ("sixton_baseline.pid_node", "PidNode"),
         ("sixton_core.shaper_node", "ShaperNode"), ("sixton_sim.sim_node", "SimNode")]


def _schemas() -> dict:
    from sixton_baseline.pid import PID_PARAMETERS
    from sixton_core.controller_parameters import CONTROLLER_NODE_PARAMETERS
    from sixton_core.reference_shaper import SHAPER_PARAMETERS
    from sixton_mpc.parameters import PROFILE_PARAMETER, law_parameters
    from sixton_sim.settings import SIM_PARAMETERS

    return {"MpcNode": (*CONTROLLER_NODE_PARAMETERS, PROFILE_PARAMETER, *law_parameters()),
            "PidNode": (*CONTROLLER_NODE_PARAMETERS, *PID_PARAMETERS),
            "ShaperNode": SHAPER_PARAMETERS, "SimNode": SIM_PARAMETERS}


def test_each_node_declares_exactly_its_schema(ros_domain):
    result = subprocess.run([sys.executable, "-c", _DECLARED, json.dumps(NODES)], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr[-3000:]
    declared = json.loads(result.stdout.strip().splitlines()[-1])
    for cls, schema in _schemas().items():
        assert declared[cls] == sorted(p.name for p in schema), cls


def test_no_node_declares_a_parameter_outside_a_schema():
    """Only sixton_core.schema.declare calls rclpy's declare_parameter or builds descriptors."""
    offenders = []
    for path in sorted((REPO / "ros_ws" / "src").glob("sixton_*/sixton_*/*.py")):
        if path.name == "schema.py":
            continue
        text = path.read_text()
        if "declare_parameter(" in text or "ParameterDescriptor(" in text:
            offenders.append(str(path.relative_to(REPO)))
    assert not offenders, offenders


@pytest.mark.parametrize("controller", ["mpc", "pid"])
def test_every_controller_node_key_is_validated_by_the_scenario_check(controller):
    from sixton_core.controller_parameters import CONTROLLER_NODE_PARAMETERS
    from sixton_orchestration import scenario

    for p in CONTROLLER_NODE_PARAMETERS:
        scenario.check_controller_block(controller, {p.name: p.default}, controller)   # its default passes
        wrong = "text" if p.kind != "str" else 1.5
        with pytest.raises(scenario.ScenarioError, match=p.name):
            scenario.check_controller_block(controller, {p.name: wrong}, controller)
        if p.span is not None:
            with pytest.raises(scenario.ScenarioError, match=rf"{p.name}' must be in"):
                scenario.check_controller_block(controller, {p.name: p.span[1] + 1}, controller)


@pytest.mark.parametrize(("package", "file_name", "node", "schema"), [
    ("sixton_mpc", "mpc.yaml", "sixton_mpc", "MpcNode"),
    ("sixton_baseline", "pid.yaml", "sixton_pid", "PidNode"),
    ("sixton_core", "shaper.yaml", "sixton_reference_shaper", "ShaperNode"),
])
def test_package_yaml_repeats_no_default(package, file_name, node, schema):
    """A package's parameter file sets only what differs from the schema's default (each default
    is written once, in its settings dataclass)."""
    values = yaml.safe_load((REPO / "ros_ws" / "src" / package / "config" / file_name).read_text())[node]
    values = values["ros__parameters"]
    defaults = {p.name: p.default for p in _schemas()[schema]}
    assert set(values) <= set(defaults) | {"use_sim_time"}, set(values) - set(defaults)
    repeated = sorted(k for k, v in values.items() if k in defaults and defaults[k] == v)
    assert not repeated, f"{file_name} repeats the default of {repeated}"


def test_the_shared_constants_are_written_once():
    """The failsafe command scale and the control period are sixton_core.constants' only: a
    product source that writes 0.97, or a period / sample time of 0.01, has a second copy."""
    from sixton_core.constants import CONTROL_PERIOD_S, FAILSAFE_MV_SCALE

    sources = sorted((REPO / "ros_ws" / "src").glob("sixton_*/sixton_*/**/*.py"))
    scale = re.compile(rf"(?<![\d.]){re.escape(repr(FAILSAFE_MV_SCALE))}(?!\d)")
    period = re.compile(rf"(period_s|sample_time_s|SAMPLE_TIME_S)[^\n#]*?[=:,(]\s*{re.escape(repr(CONTROL_PERIOD_S))}"
                        r"(?!\d)")
    copies = [f"{path.relative_to(REPO)}:{n}" for path in sources if path.name != "constants.py"
              for n, line in enumerate(path.read_text().splitlines(), 1)
              if scale.search(line.split("#")[0]) or period.search(line)]
    assert not copies, copies


def test_the_parameter_page_is_what_the_schemas_say():
    result = subprocess.run([sys.executable, str(REPO / "scripts" / "parameter_tables.py"), "--check"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr


def test_a_schema_refuses_what_it_does_not_allow():
    from sixton_core.reference_shaper import ShaperConfigError, shaper_settings_of

    with pytest.raises(ShaperConfigError, match=re.escape("'mode' must be one of slew | second_order | off")):
        shaper_settings_of({"mode": "sine"})
    with pytest.raises(ShaperConfigError, match="'rate_limits' must be a list of 4 finite numbers"):
        shaper_settings_of({"rate_limits": [1.0, 1.0]})
    with pytest.raises(ShaperConfigError, match=r"unknown parameter\(s\) \['rate_limit'\]"):
        shaper_settings_of({"rate_limit": [1.0] * 4})
