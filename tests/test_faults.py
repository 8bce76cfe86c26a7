"""Faults: corrupt MCAP files, a recorder killed with SIGKILL, bad scenario files, exposure."""
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from testenv import REPO, child_env, helper_command

N_FUZZ_CASES = 240


@pytest.fixture(scope="module")
def small_bag(tmp_path_factory):
    """A real bag written by our writer: 300 VehicleStates and 300 MotorCommands (CDR)."""
    from rclpy.serialization import serialize_message
    from sixton_msgs.msg import MotorCommand, VehicleState
    from sixton_tools.bag import BagWriter

    path = tmp_path_factory.mktemp("bag") / "bag"
    with BagWriter(path, chunk_bytes=8 * 1024) as bag:
        bag.add_topic("/sixton/state", "sixton_msgs/msg/VehicleState")
        bag.add_topic("/sixton/motor_command", "sixton_msgs/msg/MotorCommand")
        for k in range(300):
            s, c = VehicleState(), MotorCommand()
            s.sequence, s.altitude = k, 0.1 + k * 0.01
            c.state_sequence, c.mv = k, [1546.0, 1362.0] * 3
            bag.write("/sixton/state", serialize_message(s), k * 10_000_000)
            bag.write("/sixton/motor_command", serialize_message(c), k * 10_000_000 + 1)
    return path


def read_everything(path, recover):
    from sixton_tools.run_data import load_run

    return load_run(path, recover=recover)


def run_with_deadline(fn, seconds):
    """fn() in a thread; ('ok', value) / ('error', exc) / ('hang', None)."""
    out = []

    def target():
        try:
            out.append(("ok", fn()))
        except Exception as exc:
            out.append(("error", exc))

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(seconds)
    return out[0] if out else ("hang", None)


def wrong_in(run, recover: bool) -> str:
    """What a successful read of small_bag got wrong ("" if nothing): every state and command must
    be the original one, in order, from the first; without recover, all 300 of each."""
    seqs, alts = run.state["sequence"], run.state["altitude"]
    cmds, answered = run.command["mv"], run.command["state_sequence"]
    if not recover and (len(seqs) != 300 or len(answered) != 300):
        return f"a complete read returned {len(seqs)} states and {len(answered)} commands, not 300 each"
    if list(seqs) != list(range(len(seqs))) or list(answered) != list(range(len(answered))):
        return "states or commands out of order, repeated or with gaps"
    if not np.array_equal(alts, [0.1 + k * 0.01 for k in seqs]):
        return "a state's altitude differs from the one written"
    if not np.array_equal(cmds, np.tile([1546.0, 1362.0] * 3, (len(cmds), 1))):
        return "a command's mv differs from the one written"
    return ""


def fuzz(small_bag, tmp_path, cases: int) -> dict:
    """Read ``cases`` corrupted copies of small_bag both ways; counts of reads, BagErrors and reads
    that returned data other than the original (with the case)."""
    from sixton_tools.bag import BagError, mcap_path

    original = mcap_path(small_bag).read_bytes()
    rng = np.random.default_rng(1234)
    outcomes = {"read": 0, "BagError": 0, "wrong": []}
    for case in range(cases):
        data = bytearray(original)
        if case % 2:  # truncation anywhere
            data = data[: int(rng.integers(0, len(data)))]
        else:  # 1..8 bit flips anywhere
            for _ in range(int(rng.integers(1, 9))):
                pos = int(rng.integers(0, len(data)))
                data[pos] ^= 1 << int(rng.integers(0, 8))
        bag = tmp_path / f"case{case}"
        bag.mkdir()
        (bag / "case.mcap").write_bytes(bytes(data))
        for recover in (False, True):
            kind, value = run_with_deadline(lambda bag=bag, recover=recover: read_everything(bag, recover), 20)
            assert kind != "hang", f"case {case}: reading hung"
            if kind == "error":
                assert isinstance(value, BagError), f"case {case}: {type(value).__name__}: {value}"
                assert str(value)
                outcomes["BagError"] += 1
            else:
                outcomes["read"] += 1
                why = wrong_in(value, recover)
                if why:
                    outcomes["wrong"].append((case, recover, why))
    return outcomes


def test_fuzzed_bags_give_the_original_data_or_a_clear_error_never_a_hang(small_bag, tmp_path):
    outcomes = fuzz(small_bag, tmp_path, N_FUZZ_CASES)
    print(f"fuzz: {N_FUZZ_CASES} corrupted files x 2 modes: {outcomes['read']} read, {outcomes['BagError']} "
          f"BagError, {len(outcomes['wrong'])} wrong")
    assert outcomes["wrong"] == []
    assert outcomes["BagError"] > 0 and outcomes["read"] > 0


def test_the_fuzz_comparison_sees_wrong_data_when_crcs_are_not_checked(small_bag, tmp_path, monkeypatch):
    """The comparison above has teeth: with the readers' CRC checks off (a planted fault) some
    corrupted files read as wrong data, and it says so (measured: 26 of 480 reads)."""
    from sixton_tools import bag

    monkeypatch.setattr(bag, "VALIDATE_CRCS", False)
    assert len(fuzz(small_bag, tmp_path, N_FUZZ_CASES)["wrong"]) > 0


def test_recorder_killed_mid_run_leaves_a_readable_bag(ros_domain, tmp_path):
    from ament_index_python.packages import get_package_prefix
    from sixton_tools.bag import BagError, read_bag

    out = tmp_path / "bag"
    recorder = subprocess.Popen([f"{get_package_prefix('sixton_tools')}/lib/sixton_tools/recorder", "--ros-args",
                                 "-p", f"output:={out}"], env=child_env(), stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
    streamer = subprocess.Popen(helper_command("state_streamer.py"), env=child_env(), stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
    try:
        time.sleep(6.0)
        recorder.send_signal(signal.SIGKILL)
        recorder.wait(timeout=10)
    finally:
        streamer.send_signal(signal.SIGINT)
        streamer.communicate(timeout=10)
    with pytest.raises(BagError, match="recover"):
        list(read_bag(out))  # the normal reader refuses: no summary, no footer
    states = [m for m in read_bag(out, recover=True) if m.topic == "/sixton/state"]
    from rclpy.serialization import deserialize_message
    from sixton_msgs.msg import VehicleState

    sequences = [deserialize_message(m.data, VehicleState).sequence for m in states]
    assert len(states) >= 200, len(states)  # ~5 s of 100 Hz minus the chunk being written
    assert sequences == list(range(sequences[0], sequences[0] + len(sequences)))  # contiguous
    print(f"recorder SIGKILL after 6 s: recovered {len(states)} states (seq {sequences[0]}..{sequences[-1]})")


BAD_SCENARIOS = [
    ("duration_s: thirty\ncontroller: mpc\nsetpoints: [{time_s: 0, roll: 0, pitch: 0, yaw: 0, altitude: 5}]\n",
     "duration_s"),
    ("duration_s: 30\ncontroller: mpc\nsetpoints: [{time_s: 0, roll: 0, pitch: 0, yaw: 0, altitude: 5}]\n"
     "windd: 3\n", "unknown key(s) ['windd']"),
    ("duration_s: 30\ncontroller: lqr\nsetpoints: [{time_s: 0, roll: 0, pitch: 0, yaw: 0, altitude: 5}]\n",
     "controller"),
    ("duration_s: 30\ncontroller: mpc\nsetpoints: [{time_s: 0, roll: 0, pitch: 0, yaw: 0}]\n",
     "setpoints[0]: missing ['altitude']"),
    ("duration_s: 30\ncontroller: mpc\nsetpoints: [{time_s: 0, roll: 0, pitch: 0, yaw: 0, altitude: 5}]\n"
     "disturbances: {wind_up: [[0, 0], [0, 5]]}\n", "disturbances.wind_up"),
    ("duration_s: 30\ncontroller: mpc\nsetpoints: [{time_s: 0, roll: .nan, pitch: 0, yaw: 0, altitude: 5}]\n",
     "setpoints[0].roll"),
    # expect: was parsed and never checked by anything: a promise without a test, removed
    ("duration_s: 30\ncontroller: mpc\nsetpoints: [{time_s: 0, roll: 0, pitch: 0, yaw: 0, altitude: 5}]\n"
     "expect: {roll: 0.01}\n", "['expect']"),
    ("- just\n- a list\n", "expected a mapping"),
    ("duration_s: [30\n", "not valid YAML"),
]


@pytest.mark.parametrize(("text", "message"), BAD_SCENARIOS)
def test_bad_scenario_files_name_the_field(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    result = subprocess.run([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "run", str(path)],
                            env=child_env(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert message in result.stderr, result.stderr


def test_unknown_scenario_lists_the_shipped_ones():
    result = subprocess.run([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "run", "no_such"],
                            env=child_env(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "nominal_mpc" in result.stderr and "Traceback" not in result.stderr


def test_stack_is_seen_on_its_own_domain_only_and_binds_no_other_interface(ros_domain):
    from ament_index_python.packages import get_package_prefix

    sim = subprocess.Popen([f"{get_package_prefix('sixton_sim')}/lib/sixton_sim/sim_node", "--ros-args", "-p",
                            "duration_s:=20.0"], env=child_env(), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    probe = ("import rclpy, time\nrclpy.init(); n = rclpy.create_node('probe'); t = time.time()\n"
             "while time.time() - t < 4: rclpy.spin_once(n, timeout_sec=0.1)\n"
             "print(sorted(x for x, _ in n.get_topic_names_and_types() if x.startswith('/sixton')))\n")
    try:
        time.sleep(1.0)
        same = subprocess.run([sys.executable, "-c", probe], env=child_env(), capture_output=True, text=True,
                              timeout=60)
        other = subprocess.run([sys.executable, "-c", probe], env=child_env(ROS_DOMAIN_ID=str((ros_domain % 100) + 1)),
                               capture_output=True, text=True, timeout=60)
        default_env = {k: v for k, v in child_env().items()
                       if k not in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "FASTDDS_DEFAULT_PROFILES_FILE",
                                    "FASTRTPS_DEFAULT_PROFILES_FILE")}
        default = subprocess.run([sys.executable, "-c", probe], env=default_env, capture_output=True, text=True,
                                 timeout=60)
        sockets = subprocess.run(["ss", "-uantp"], capture_output=True, text=True).stdout
    finally:
        sim.terminate()
        sim.communicate(timeout=10)
    assert "/sixton/state" in same.stdout, same.stdout + same.stderr
    assert other.stdout.strip() == "[]", other.stdout
    assert default.stdout.strip() == "[]", default.stdout
    ours = [line for line in sockets.splitlines() if f"pid={sim.pid}," in line]
    local = [line.split()[4] for line in ours]
    # loopback addresses only (and the loopback-joined discovery multicast group)
    assert ours and all(addr.startswith(("127.", "239.255.0.1:")) for addr in local), ours


# the field of each message that names the state it belongs to
SEQUENCE_FIELD = {"/sixton/state": "sequence", "/sixton/motor_command": "state_sequence"}


def fly_with_recorder_stalls(ros_domain: int, run_dir, stalls):
    """Fly nominal_pid in lockstep through the orchestrator, stopping its recorder (SIGSTOP) during
    the flight. stalls: (state sequence to stop at, resume) pairs; resume is a wall time [s] or
    ("step", k): resume once the simulator has published state k.
    Returns (the orchestrator's CompletedProcess, published): published maps /sixton/state and
    /sixton/motor_command to the state sequence of every sample a reliable bystander received
    (the lockstep simulator re-sends an unanswered state, so one sequence can be two samples, and
    DDS counts samples lost, not sequences)."""
    import psutil
    import rclpy
    from rclpy.event_handler import SubscriptionEventCallbacks
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import qos_profile_sensor_data
    from sixton_core.topics import RECORD_QOS
    from sixton_msgs.msg import MotorCommand, VehicleState

    orchestrator = subprocess.Popen([sys.executable, str(REPO / "scripts" / "sixton_orchestrator.py"), "run",
                                     "nominal_pid", "--mode", "lockstep", "--rerun", "none", "--no-report",
                                     "--domain", str(ros_domain), "--out", str(run_dir)],
                                    env=child_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("recorder_staller", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    latest = [-1]
    # best effort, depth 1: a bystander that never holds the loop or the recorder's writers up
    node.create_subscription(VehicleState, "/sixton/state", lambda m: latest.__setitem__(0, m.sequence),
                             qos_profile_sensor_data)
    # reliable, as deep as the recorder's and never stalled: every sample the writers sent
    published: dict[str, list[int]] = {topic: [] for topic in SEQUENCE_FIELD}
    bystander_lost = []
    for msg_type, topic in ((VehicleState, "/sixton/state"), (MotorCommand, "/sixton/motor_command")):
        events = SubscriptionEventCallbacks(
            message_lost=lambda info, t=topic: bystander_lost.append((t, info.total_count_change)))
        node.create_subscription(
            msg_type, topic, lambda m, t=topic: published[t].append(getattr(m, SEQUENCE_FIELD[t])),
            RECORD_QOS, event_callbacks=events)
    try:
        deadline = time.monotonic() + 120
        for stop_at, resume in stalls:
            while latest[0] < stop_at and orchestrator.poll() is None and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.01)
            recorder = next(p for p in psutil.Process(orchestrator.pid).children(recursive=True)
                            if any(part.endswith("sixton_tools/recorder") for part in p.cmdline()))
            recorder.suspend()
            stopped = time.monotonic()
            try:
                while orchestrator.poll() is None and time.monotonic() < deadline and (
                        latest[0] < resume[1] if isinstance(resume, tuple) else time.monotonic() - stopped < resume):
                    executor.spin_once(timeout_sec=0.01)
            finally:
                recorder.resume()
            print(f"recorder stopped at state {stop_at} for {time.monotonic() - stopped:.2f} s "
                  f"(until state {latest[0]})")
        output = orchestrator.communicate(timeout=120)[0]
        drained = time.monotonic()
        while time.monotonic() - drained < 1.0:  # what DDS still holds for the bystander
            executor.spin_once(timeout_sec=0.05)
    finally:
        if orchestrator.poll() is None:
            orchestrator.kill()
            orchestrator.communicate()
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
    assert not bystander_lost, bystander_lost
    return subprocess.CompletedProcess(orchestrator.args, orchestrator.returncode, output), published


def test_a_recorder_stalled_for_half_the_writers_history_loses_nothing(ros_domain, tmp_path):
    """The writers keep 1000 samples and repair within a heartbeat (100 ms,
    scripts/fastdds_localhost.xml): a recorder stopped for 500 steps (5 s of flight; in lockstep
    about 1 s of wall time) catches up on everything while the loop runs on at full speed.
    The stall is counted in steps, the unit of the writers' history: a stall of one wall second
    is 100 steps in real time but 600-900 in lockstep, whose speed depends on the machine (a 1 s
    stall ending at 905 steps behind lost 2-4 samples per topic while the recorder caught up)."""
    from bag_check import read_topics

    run, _ = fly_with_recorder_stalls(ros_domain, tmp_path / "run", [(300, ("step", 800)), (1500, ("step", 2000))])
    assert run.returncode == 0, run.stdout[-3000:]
    msgs = read_topics(tmp_path / "run" / "bag", {"/sixton/state", "/sixton/motor_command", "/sixton/reference"})
    assert sorted({m.sequence for m in msgs["/sixton/state"]}) == list(range(3001))
    assert sorted({m.state_sequence for m in msgs["/sixton/motor_command"]}) == list(range(3001))
    assert len(msgs["/sixton/reference"]) >= 3000


def test_a_recorder_that_falls_too_far_behind_says_so_and_fails_the_run(ros_domain, tmp_path):
    """Stopped for 2000 steps (twice the writers' history), the recorder must lose samples: it
    has to say which and how many, and the run must fail, never end as a quietly thin bag."""
    import re

    from bag_check import read_topics

    run, published = fly_with_recorder_stalls(ros_domain, tmp_path / "run", [(300, ("step", 2300))])
    assert run.returncode != 0
    assert "recorder" in run.stdout and "LOST" in run.stdout, run.stdout[-3000:]
    summary = run.stdout.split("LOST", 1)[1].splitlines()[0]  # "N messages: /topic n, /topic n, ..."
    reported = {topic: int(n) for topic, n in re.findall(r"(/sixton/\w+) (\d+)", summary)}
    msgs = read_topics(tmp_path / "run" / "bag", set(SEQUENCE_FIELD))
    recorded = {topic: [getattr(m, field) for m in msgs[topic]] for topic, field in SEQUENCE_FIELD.items()}
    # the bag is whole and readable, and lacks states of the stall
    assert 0 < 3001 - len(set(recorded["/sixton/state"])), len(set(recorded["/sixton/state"]))
    assert set(range(3001)) - set(recorded["/sixton/state"]) <= set(range(300, 2301))
    for topic in recorded:
        # what it lacks is exactly what the recorder reported lost, counted in samples as DDS counts
        # them (a re-sent state is a second sample of its sequence: in one CI run both copies of
        # one state were lost, one sequence missing and two samples reported). From state 100 on,
        # when the bystander has surely matched; the recorder only stalls from 300 on.
        # (How many are lost beyond the writers' 1000 depends on what DDS buffered: 880-1010.)
        sent = sum(1 for k in published[topic] if k >= 100)
        kept = sum(1 for k in recorded[topic] if k >= 100)
        assert min(published[topic]) < 100 and reported.get(topic) == sent - kept, (topic, sent, kept, reported)
