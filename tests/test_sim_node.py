"""sim_node as a real process: lockstep stepping, bad-command accounting, bad parameters."""
import signal
import subprocess
import time

import numpy as np
import rclpy
from ament_index_python.packages import get_package_prefix
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sixton_msgs.msg import SimulatorStatus, VehicleState
from testenv import child_env, helper_command

SIM = f"{get_package_prefix('sixton_sim')}/lib/sixton_sim/sim_node"
HOVER_14V = ["1546", "1362"] * 3


def run_sim(*params: str, timeout=120) -> subprocess.CompletedProcess:
    ros_args = [a for p in params for a in ("-p", p)]
    return subprocess.run([SIM, "--ros-args", *ros_args], capture_output=True, text=True, timeout=timeout,
                          env=child_env())


STATE_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
STATUS_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def observe_sim(sim_params: list[str], commander_args: list[str] | None, on_state, on_status=None,
                commander_after_s: float = 0.0, on_commander_start=None) -> str:
    """Run sim_node (to its duration_s) with an optional commander (started commander_after_s
    after the simulator; on_commander_start() is called then), feeding every state and status it
    publishes to the callbacks; returns the simulator's output and asserts it exited 0."""
    commander = None

    def start_commander():
        return subprocess.Popen(helper_command("hover_commander.py", *commander_args), env=child_env(),
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    if commander_args is not None and not commander_after_s:
        commander = start_commander()
    rclpy.init()
    try:
        node = rclpy.create_node("observer")
        node.create_subscription(VehicleState, "/sixton/state", on_state, STATE_QOS)
        if on_status:
            node.create_subscription(SimulatorStatus, "/sixton/sim_status", on_status, STATUS_QOS)
        ros_args = [a for p in sim_params for a in ("-p", p)]
        sim = subprocess.Popen([SIM, "--ros-args", *ros_args], env=child_env(), stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
        started = time.monotonic()
        deadline = started + 90
        while sim.poll() is None and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
            if commander_args is not None and commander is None and time.monotonic() - started > commander_after_s:
                on_commander_start()
                commander = start_commander()
        for _ in range(20):  # what is still in flight
            rclpy.spin_once(node, timeout_sec=0.05)
        if sim.poll() is None:
            sim.kill()
        out = sim.communicate(timeout=10)[0]
    finally:
        rclpy.try_shutdown()
        if commander is not None:
            commander.send_signal(signal.SIGINT)
            commander.communicate(timeout=10)
    assert sim.returncode == 0, out
    return out


def test_lockstep_steps_once_per_answer_and_counts_bad_commands(ros_domain, tmp_path):
    states, statuses = [], []
    timing = tmp_path / "timing.csv"
    # the simulator flies once the observer and the commander read its states (else a fast lockstep
    # run can end before this observer's subscription is matched: seen once in CI, no state read)
    observe_sim(["mode:=lockstep", "duration_s:=2.0", f"timing_log_file:={timing}", "wait_for_subscribers:=2"],
                [*HOVER_14V, "--bad-every", "10"], states.append, statuses.append)
    rows = np.loadtxt(timing, delimiter=",", comments="#", skiprows=2, ndmin=2)
    # the origin of wall_s on this machine's monotonic clock, so a benchmark's floor probe in
    # another process can be set beside the steps (scripts/bench_realtime.py FloorBeside)
    header = timing.read_text().splitlines()[0]
    origin = float(header.split("wall origin ")[1].split()[0])
    assert 0 < origin < time.perf_counter() - rows[-1, 1]
    assert rows[:, 0].tolist() == list(range(200))  # one timing row per step, in order
    assert np.all(np.diff(rows[:, 1]) > 0) and np.all(rows[:, 3] > 0)
    by_seq = {s.sequence: s for s in states}
    assert max(by_seq) == 200  # 2 s of 10 ms steps
    assert all(by_seq[k].header.stamp.nanosec == (k % 100) * 10_000_000 for k in by_seq)
    final = statuses[-1]
    assert final.mode == "lockstep" and final.steps == 200
    assert final.commands_rejected >= 15 and "NaN/inf at rotor 1" in final.last_rejection_reason
    # exactly the 14 V trim from the ground: thrust equals weight, so it never lifts off
    assert by_seq[200].on_ground and abs(by_seq[200].roll) < 1e-6


def test_bad_parameters_give_a_clear_error_and_no_traceback(ros_domain, tmp_path):
    cases = [("mode:=fast", "'mode' must be 'realtime' or 'lockstep'"),
             ("battery_profile:=[0.0, 14.0, 0.0, 12.0]", "times must increase"),
             ("substep_s:=0.02", "must not exceed 'period_s'"),
             (f"vehicle_params_file:={tmp_path}/missing.yaml", "cannot read vehicle constants"),
             ("period_s:=-1.0", "period_s"),
             (f"timing_log_file:={tmp_path}/no/such/dir/timing.csv", "'timing_log_file': cannot write")]
    for param, message in cases:
        result = run_sim(param, timeout=60)
        assert result.returncode != 0, param
        assert "Traceback" not in result.stderr, result.stderr
        assert message in result.stderr, (param, result.stderr)


def fly_lockstep(mv: list[str], duration_s: float) -> dict[int, tuple]:
    """Run sim_node in lockstep against a fixed commander; the states it sent, by sequence."""
    states = {}
    # the simulator holds its first state until both readers (commander, observer) matched: the
    # faster lockstep loop otherwise runs 30+ steps before this observer is discovered
    observe_sim(["mode:=lockstep", f"duration_s:={duration_s}", "wait_for_subscribers:=2"], mv,
                lambda s: states.setdefault(s.sequence, (s.altitude, s.climb_rate, s.roll, s.pitch, s.yaw,
                                                         *s.rotor_speed_rpm)))
    return states


def test_two_lockstep_runs_give_identical_state_sequences(ros_domain):
    climb = [str(1.1 * float(v)) for v in HOVER_14V]  # 10 % above trim: lifts off and climbs
    first = fly_lockstep(climb, 1.5)
    second = fly_lockstep(climb, 1.5)
    # compare every state both runs saw, which must be nearly all of them and include the last
    common = sorted(set(first) & set(second))
    assert len(common) >= 140 and common[-1] == 150
    assert [first[k] for k in common] == [second[k] for k in common]
    assert first[150][0] > 0.2  # it really flew


def test_realtime_mode_publishes_at_100_hz_and_reports_missing_commands(ros_domain):
    stamps, statuses = [], []
    # the simulator waits until our reader matched, then flies 3 s in real time
    observe_sim(["mode:=realtime", "duration_s:=3.0", "wait_for_subscribers:=1"], None,
                lambda s: stamps.append(time.monotonic()), statuses.append)
    assert len(stamps) >= 290  # 3 s at 100 Hz, the first few may come before our reader matched
    span = stamps[-1] - stamps[0]
    assert span > 2.7  # in real time, never faster (lockstep would be); how much slower: the benchmark's
    assert any(s.command_timeout_active for s in statuses)


def test_realtime_mode_waits_for_a_matched_commander(ros_domain):
    """Discovery is per direction: the simulator must not fly before a command writer matched its
    reader (over a lossy link that took most of a 30 s flight once; tests/test_netns.py)."""
    sequences, at_commander_start = [], []
    out = observe_sim(["mode:=realtime", "duration_s:=1.0", "wait_for_subscribers:=1", "wait_for_commanders:=1"],
                      HOVER_14V, lambda s: sequences.append(s.sequence), commander_after_s=6.0,
                      on_commander_start=lambda: at_commander_start.append(max(sequences, default=-1)))
    # 6 s with our reader matched but no writer: not one step flown (state 0 at most, sent at start)
    assert len(at_commander_start) == 1 and at_commander_start[0] <= 0, (at_commander_start, out)
    assert "0/1 motor command writers matched" in out
    assert max(sequences) == 100  # then it flew its 1 s


def test_sigusr1_prints_the_nodes_stacks_and_it_runs_on(ros_domain):
    # what the orchestrator sends a node that did not stop on SIGINT in time (its log then says
    # where it hung), before SIGTERM: the node's threads' Python stacks on stderr, no stop
    sim = subprocess.Popen([SIM, "--ros-args", "-p", "duration_s:=0.0"], env=child_env(), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    try:
        time.sleep(3.0)
        assert sim.poll() is None
        sim.send_signal(signal.SIGUSR1)
        time.sleep(1.0)
        assert sim.poll() is None                       # it runs on
        sim.send_signal(signal.SIGINT)
        out = sim.communicate(timeout=20)[0]
    finally:
        if sim.poll() is None:
            sim.kill()
            sim.communicate()
    assert sim.returncode == 0, out
    assert "Current thread" in out and "node_runner.py" in out, out[-2000:]


def test_the_orchestrator_logs_the_stacks_of_a_node_still_running_after_sigint(ros_domain, tmp_path):


    from sixton_orchestration.processes import NodeSpec, ProcessGroup

    group = ProcessGroup(tmp_path / "logs", child_env())
    group.start(NodeSpec("sim", "sixton_sim", "sim_node", parameters={"duration_s": 0.0}))
    time.sleep(3.0)
    group._dump_stacks(["sim"], 5.0)    # what stop_all does for a node SIGINT did not stop in time
    codes = group.stop_all()
    log = (tmp_path / "logs" / "sim.log").read_text()
    assert codes == {"sim": 0}, log[-2000:]
    assert "still running 5 s after SIGINT" in log and "Current thread" in log, log[-2000:]
