"""A controller killed with SIGKILL mid-flight is respawned by the orchestrator and the flight
goes on. What the loss costs (commands missing, altitude lost) is a figure of this VM's start-up
time: scripts/bench_standby.py measures it, beside the hot standby that avoids it."""
import subprocess
import sys
import time

import numpy as np
import yaml
from bag_check import read_topics, state_arrays
from testenv import REPO, child_env


def test_killed_controller_is_respawned_and_the_flight_continues(tmp_path):
    run_dir = tmp_path / "run"
    orchestrator = subprocess.Popen([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "run",
                                     "nominal_mpc", "--mode", "realtime", "--duration", "30", "--out", str(run_dir),
                                     "--rerun", "none", "--no-report"],
                                    env=child_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    params = run_dir / "params" / "controller.yaml"
    killed_at_wall = None
    deadline = time.monotonic() + 300
    # wait until the flight is well under way (the recorder's metadata shows states), then kill
    while time.monotonic() < deadline and orchestrator.poll() is None and killed_at_wall is None:
        meta = run_dir / "bag" / "metadata.yaml"
        if meta.exists():
            try:
                info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
            except (yaml.YAMLError, KeyError, TypeError):
                info = {"topics_with_message_count": []}  # caught mid-rewrite
            states = sum(t["message_count"] for t in info["topics_with_message_count"]
                         if t["topic_metadata"]["name"] == "/sixton/state")
            if states > 800:  # ~8 s of flight: hovering at 5 m
                subprocess.run(["pkill", "-KILL", "-f", f"mpc_node.*{params}"], check=False)
                killed_at_wall = time.monotonic()
        time.sleep(0.2)
    out = orchestrator.communicate(timeout=600)[0]
    assert killed_at_wall is not None, out
    assert orchestrator.returncode == 0, out
    assert "controller died" in out and "respawning" in out, out
    msgs = read_topics(run_dir / "bag", {"/sixton/state", "/sixton/controller_status"})
    st = state_arrays(msgs["/sixton/state"])
    statuses = msgs["/sixton/controller_status"]
    # the gap in the controller's answers is where it was dead
    seq_t = {s.state_sequence: s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec for s in statuses}
    answered = np.array(sorted(seq_t))
    assert answered[-1] >= 2990  # it answered to the end of the 30 s flight
    gaps = np.diff(answered)
    assert gaps.max() > 10  # it really was dead for a while
    final = st["altitude"][st["t"] >= st["t"][-1] - 2.0]
    assert np.max(np.abs(final - 5.0)) < 0.05  # and flies its setpoint again
    # once back, the respawned controller answered every state to the end
    back = answered[np.argmax(gaps) + 1:]
    assert back.size > 100 and np.all(np.diff(back) == 1)
