"""Bad input reaches no flight (issue #16): every node refuses, with a message naming the
parameter and no traceback, a wrong key in its parameter file, a wrong type and an out-of-range
value on its command line, and a running node refuses a read-only or bad change and says why.
(Scenario and campaign files: tests/test_scenario_files.py, tests/test_campaign.py.)"""
from __future__ import annotations

import subprocess
import time

import pytest
import rclpy
import yaml
from ament_index_python.packages import get_package_prefix, get_package_share_directory
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.parameter import Parameter, parameter_value_to_python
from testenv import child_env


def _exe(package: str, name: str) -> str:
    return f"{get_package_prefix(package)}/lib/{package}/{name}"


def _config(package: str, name: str) -> list[str]:
    return ["--params-file", f"{get_package_share_directory(package)}/config/{name}"]


# node: (executable, ROS node name, base arguments, a wrong-typed -p, an out-of-range -p or None,
#        a read-only parameter and a new value for it)
NODES = {
    "sim": (_exe("sixton_sim", "sim_node"), "sixton_sim", [], "period_s:=fast", "period_s:=5.0",
            ("period_s", 0.02)),
    "mpc": (_exe("sixton_mpc", "mpc_node"), "sixton_mpc", _config("sixton_mpc", "mpc.yaml"), "rho_stage:=high",
            "horizon:=1000", ("horizon", 30)),
    "pid": (_exe("sixton_baseline", "pid_node"), "sixton_pid", _config("sixton_baseline", "pid.yaml"),
            "stale_timeout_s:=soon", "stale_timeout_s:=100.0", ("stale_timeout_s", 0.05)),
    "shaper": (_exe("sixton_core", "reference_shaper"), "sixton_reference_shaper",
               _config("sixton_core", "shaper.yaml"), "sample_time_s:=often", "sample_time_s:=5.0",
               ("sample_time_s", 0.02)),
    "recorder": (_exe("sixton_tools", "recorder"), "sixton_recorder", ["-p", "output:={tmp}/bag"], "output:=[1, 2]",
                 None, ("output", "elsewhere")),
    "rerun_bridge": (_exe("sixton_tools", "rerun_bridge"), "sixton_rerun_bridge",
                     ["-p", "mode:=save", "-p", "path:={tmp}/live.rrd"], "mode:=[1, 2]", None, ("mode", "spawn")),
}


def _command(node: str, tmp_path, *extra: str) -> list[str]:
    """The node's command line: its base arguments, less any "-p name:=..." that ``extra`` sets
    again (ROS takes the first of two), then ``extra``."""
    exe, _, base, *_ = NODES[node]
    given = {extra[i + 1].split(":=")[0] for i in range(len(extra) - 1) if extra[i] == "-p"}
    args, i = [], 0
    while i < len(base):
        if base[i] == "-p" and base[i + 1].split(":=")[0] in given:
            i += 2
            continue
        args.append(base[i].format(tmp=tmp_path))
        i += 1
    return [exe, "--ros-args", *args, *extra]


def _refused(cmd: list[str], *needles: str) -> str:
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=60, env=child_env())
    text = run.stdout + run.stderr
    assert run.returncode != 0, f"{cmd} started with bad input:\n{text[-2000:]}"
    assert "Traceback" not in text, text[-3000:]
    for needle in needles:
        assert needle in text, (needle, text[-2000:])
    return text


@pytest.mark.parametrize("node", sorted(NODES))
def test_a_wrong_key_in_a_parameter_file_is_refused(ros_domain, tmp_path, node):
    name = NODES[node][1]
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({name: {"ros__parameters": {"no_such_parameter": 1.0}}}))
    _refused(_command(node, tmp_path, "--params-file", str(bad)), "unknown parameter", "no_such_parameter")


@pytest.mark.parametrize("node", sorted(NODES))
def test_a_wrong_type_on_the_command_line_is_refused(ros_domain, tmp_path, node):
    wrong = NODES[node][3]
    _refused(_command(node, tmp_path, "-p", wrong), wrong.split(":=")[0])


@pytest.mark.parametrize("node", sorted(n for n in NODES if NODES[n][4]))
def test_an_out_of_range_value_on_the_command_line_is_refused(ros_domain, tmp_path, node):
    out_of_range = NODES[node][4]
    _refused(_command(node, tmp_path, "-p", out_of_range), out_of_range.split(":=")[0])


class ParameterCaller:
    """Calls a running node's parameter services."""

    def __init__(self, node_name: str):
        rclpy.init()
        self.node = rclpy.create_node("bad_input_caller")
        self.set = self.node.create_client(SetParameters, f"/{node_name}/set_parameters")
        self.get = self.node.create_client(GetParameters, f"/{node_name}/get_parameters")

    def _call(self, client, request, timeout_s=20.0):
        deadline = time.monotonic() + timeout_s
        while not client.service_is_ready():
            assert time.monotonic() < deadline, f"{client.srv_name} never came up"
            rclpy.spin_once(self.node, timeout_sec=0.05)
        future = client.call_async(request)
        while not future.done():
            assert time.monotonic() < deadline, f"{client.srv_name} did not answer"
            rclpy.spin_once(self.node, timeout_sec=0.05)
        return future.result()

    def set_one(self, name: str, value):
        request = SetParameters.Request()
        request.parameters = [Parameter(name, value=value).to_parameter_msg()]
        return self._call(self.set, request).results[0]

    def get_one(self, name: str):
        request = GetParameters.Request()
        request.names = [name]
        return parameter_value_to_python(self._call(self.get, request).values[0])

    def close(self):
        self.node.destroy_node()
        rclpy.try_shutdown()


@pytest.mark.parametrize("node", sorted(NODES))
def test_a_running_node_refuses_a_read_only_change_and_says_why(ros_domain, tmp_path, node):
    name, (param, value) = NODES[node][1], NODES[node][5]
    proc = subprocess.Popen(_command(node, tmp_path), env=child_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    caller = ParameterCaller(name)
    try:
        before = caller.get_one(param)
        result = caller.set_one(param, value)
        assert not result.successful and param in result.reason and "read-only" in result.reason, result
        assert caller.get_one(param) == before
        assert proc.poll() is None
    finally:
        caller.close()
        proc.terminate()
        out = proc.communicate(timeout=20)[0]
    assert "Traceback" not in out, out[-3000:]


def test_the_simulator_checks_and_applies_its_writable_parameters(ros_domain, tmp_path):
    """command_timeout_s, timeout_mv_scale, lockstep_resend_s and duration_s may change in flight:
    each new value checked against the schema (out of range, wrong type, NaN refused, naming it),
    a good one applied (duration_s: the simulator ends there)."""
    proc = subprocess.Popen(_command("sim", tmp_path, "-p", "mode:=realtime"), env=child_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    caller = ParameterCaller("sixton_sim")
    try:
        # rclpy's own checks come first (range, then type: its type message does not name the
        # parameter; the request does), then the schema's (sixton_core.schema.guard_changes)
        for value, why in ((100.0, "command_timeout_s out of range"), (float("nan"), "command_timeout_s out of range"),
                           ("soon", "Wrong parameter type")):
            result = caller.set_one("command_timeout_s", value)
            assert not result.successful and why in result.reason, (value, result)
        assert caller.get_one("command_timeout_s") == 0.05
        assert caller.set_one("command_timeout_s", 0.2).successful
        assert caller.get_one("command_timeout_s") == 0.2
        assert caller.set_one("duration_s", 0.5).successful   # the simulator flies to 0.5 s and exits
        proc.wait(timeout=20)
        assert proc.returncode == 0
    finally:
        caller.close()
        if proc.poll() is None:
            proc.terminate()
        out = proc.communicate(timeout=20)[0]
    assert "parameter command_timeout_s set to 0.2" in out and "Traceback" not in out, out[-3000:]
