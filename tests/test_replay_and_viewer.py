"""Replay of a recorded run into a fresh controller, the live Rerun bridge, and the served Rerun
web viewer rendering a run's plots in headless Chromium."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import rclpy
from bag_check import read_topics
from cdp_screenshot import chromium, free_port, screenshot
from testenv import REPO, child_env, helper_command, require


def test_replayed_states_make_a_fresh_mpc_command_what_was_recorded(flown, ros_domain):
    from ament_index_python.packages import get_package_prefix, get_package_share_directory
    from sixton_core import topics
    from sixton_msgs.msg import MotorCommand
    from sixton_tools.replay_node import replay

    run = flown("nominal_mpc")
    recorded = {m.state_sequence: np.array(m.mv) for m in read_topics(run / "bag", {"/sixton/motor_command"})
                ["/sixton/motor_command"]}
    mpc = subprocess.Popen([f"{get_package_prefix('sixton_mpc')}/lib/sixton_mpc/mpc_node", "--ros-args",
                            "--params-file", f"{get_package_share_directory('sixton_mpc')}/config/mpc.yaml",
                            "-p", "autostart:=true", "-p", "sync_reference:=true", "-p", "stale_timeout_s:=5.0",
                            "-p", "queue_depth:=1000"],
                           env=child_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    rclpy.init()
    answers = {}
    try:
        node = rclpy.create_node("replay_test")
        node.create_subscription(MotorCommand, topics.MOTOR_COMMAND,
                                 lambda m: answers.setdefault(m.state_sequence, np.array(m.mv)),
                                 topics.RECORD_QOS)  # deep: the node answers a burst at once
        deadline = time.monotonic() + 30
        while node.count_subscribers(topics.STATE) < 1 and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.1)
        n = replay(run / "bag", topics={topics.CLOCK, topics.STATE, topics.REFERENCE}, rate="realtime",
                   node=node, until_s=3.5)
        end = time.monotonic() + 2
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        rclpy.try_shutdown()
        mpc.send_signal(signal.SIGINT)
        out = mpc.communicate(timeout=10)[0]
    assert n > 600, out
    common = sorted(set(answers) & set(recorded))
    # 3 s of 100 Hz states: those whose references the recorder logged after the 3.5 s cut are not
    # replayed, nor answered (a lagging recorder delays one topic by up to 20 samples)
    assert len(common) >= 300, (len(common), out[-2000:])
    diffs = np.array([np.max(np.abs(answers[k] - recorded[k])) for k in common])
    # the same controller on the same inputs: the same commands (to rounding), step after step
    assert np.all(diffs < 1e-6), (np.flatnonzero(diffs >= 1e-6)[:10], np.percentile(diffs, [50, 90, 99]), out[-1500:])


def test_served_web_viewer_renders_the_runs_plots(flown, tmp_path):
    require(chromium() is not None, "Debian's chromium is not installed "
            "(scripts/setup_test_tools.sh installs it when run as root)")
    from sixton_tools.rerun_view import disable_analytics, serve_command

    rrd = flown("nominal_mpc") / "run.rrd"
    web, grpc = free_port(), free_port()
    disable_analytics()
    log = open(tmp_path / "rerun.log", "w")
    server = subprocess.Popen(serve_command(rrd, "127.0.0.1", web, grpc), env=child_env(), stdout=log,
                              stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.monotonic() + 30
        listening = ""
        while time.monotonic() < deadline and f"127.0.0.1:{web}" not in listening:
            listening = subprocess.run(["ss", "-ltn"], capture_output=True, text=True).stdout
            time.sleep(0.3)
        # every server the stack opens binds to loopback only
        ports = [line.split()[3] for line in listening.splitlines()[1:]]
        ours = [p for p in ports if p.endswith((f":{web}", f":{grpc}"))]
        assert ours and all(p.startswith("127.0.0.1:") for p in ours), ours
        url = f"http://127.0.0.1:{web}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}%2Fproxy"
        shot = screenshot(url, tmp_path / "viewer.png", wait_s=25)
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:  # the viewer server may ignore SIGTERM while serving
            os.killpg(server.pid, signal.SIGKILL)
            server.wait(timeout=10)
        log.close()
    from PIL import Image

    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    # the series colours of the blueprint: roll blue, pitch red, yaw green, altitude purple
    for rgb in ([31, 119, 180], [214, 39, 40], [44, 160, 44], [148, 103, 189]):
        hits = np.sum(np.all(np.abs(image - rgb) <= 12, axis=2))
        assert hits > 200, (rgb, hits)


def test_live_bridge_sends_every_state_it_heard_in_order(ros_domain, tmp_path):
    """The live bridge (saving an .rrd) batches rows into columns: every state it heard must be
    in the recording once, in order, on the state's time, with the vehicle's pose beside it."""
    from ament_index_python.packages import get_package_prefix
    from rerun.chunk import RrdReader

    rrd = tmp_path / "live.rrd"
    bridge = subprocess.Popen([f"{get_package_prefix('sixton_tools')}/lib/sixton_tools/rerun_bridge", "--ros-args",
                               "-p", "mode:=save", "-p", f"path:={rrd}"], env=child_env(),
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    streamer = subprocess.Popen(helper_command("state_streamer.py"), env=child_env(), stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
    try:
        time.sleep(6.0)
    finally:
        streamer.send_signal(signal.SIGINT)
        streamer.communicate(timeout=10)
        time.sleep(0.5)  # the last states reach the bridge
        bridge.send_signal(signal.SIGINT)
        log = bridge.communicate(timeout=20)[0]
    assert bridge.returncode == 0, log
    times, altitudes, poses = [], [], 0
    for chunk in RrdReader(rrd).stream().to_chunks():
        if str(chunk.entity_path) == "/states/altitude/actual":
            batch = chunk.to_record_batch()
            times += [1e-9 * t for t in batch.column("sim_time").cast("int64").to_pylist()]  # ns
            altitudes += [v[0] for v in batch.column("Scalars:scalars").to_pylist()]
        elif str(chunk.entity_path) == "/world/vehicle":
            poses += chunk.num_rows
    sequences = np.round((np.array(altitudes) - 0.1) / 0.001).astype(int)  # the streamer's altitude
    assert len(sequences) >= 300, len(sequences)  # ~5 s at 100 Hz after discovery
    assert list(sequences) == list(range(sequences[0], sequences[0] + len(sequences)))  # all, once, in order
    assert np.allclose(times, sequences * 0.01)
    assert poses == len(sequences)


def _replay_through_the_cli(bag, extra, topics, ros_domain, timeout_s=120.0):
    """Run `sixton_orchestrator.py replay BAG --rate max ...` and return, per topic, the CDR bytes
    a reliable reader with a queue deep enough for the whole bag received, in order."""
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    from sixton_msgs.msg import FlightReference, VehicleState

    kinds = {"/sixton/state": VehicleState, "/sixton/reference": FlightReference}
    rclpy.init()
    got = {t: [] for t in topics}
    try:
        node = rclpy.create_node("replay_fidelity")
        qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE)
        for t in topics:
            node.create_subscription(kinds[t], t, lambda m, t=t: got[t].append(bytes(m)), qos, raw=True)
        replay = subprocess.Popen([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "replay",
                                   str(bag), "--rate", "max", "--topics", *topics, *extra],
                                  env=child_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        deadline = time.monotonic() + timeout_s
        while replay.poll() is None and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        settle = time.monotonic() + 2.0
        while time.monotonic() < settle:
            rclpy.spin_once(node, timeout_sec=0.05)
        out = replay.communicate(timeout=10)[0]
    finally:
        rclpy.try_shutdown()
    assert replay.returncode == 0, out
    return got, out


def _recorded(bag, topics):
    from rosbags.rosbag2 import Reader

    rows = {t: [] for t in topics}
    with Reader(bag) as reader:
        for connection, _, raw in reader.messages(connections=[c for c in reader.connections if c.topic in topics]):
            rows[connection.topic].append(bytes(raw))
    return rows


def test_replay_at_max_rate_publishes_what_was_recorded_message_by_message(flown, ros_domain):
    topics = ("/sixton/state", "/sixton/reference")
    bag = flown("nominal_mpc") / "bag"
    recorded = _recorded(bag, topics)
    got, out = _replay_through_the_cli(bag, [], topics, ros_domain)
    for t in topics:
        assert len(recorded[t]) > 3000
        assert got[t] == recorded[t], (t, len(got[t]), len(recorded[t]), out[-500:])


def test_replay_recovers_a_truncated_bag_and_publishes_its_complete_prefix(flown, ros_domain, tmp_path):
    import shutil

    topics = ("/sixton/state",)
    source = flown("nominal_mpc") / "bag"
    recorded = _recorded(source, topics)["/sixton/state"]
    mcap = next(source.glob("*.mcap"))
    broken = tmp_path / "bag"
    broken.mkdir()
    shutil.copy(source / "metadata.yaml", broken / "metadata.yaml")
    data = mcap.read_bytes()
    (broken / mcap.name).write_bytes(data[: len(data) * 6 // 10])   # a recorder killed mid-write
    got, out = _replay_through_the_cli(broken, ["--recover"], topics, ros_domain)
    states = got["/sixton/state"]
    # what could be read back is a prefix of the flight, every message as recorded
    assert 0.3 * len(recorded) < len(states) < 0.7 * len(recorded), (len(states), out[-500:])
    assert states == recorded[: len(states)]
