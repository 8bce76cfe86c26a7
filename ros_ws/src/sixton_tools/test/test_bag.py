"""sixton_tools alone: the bag writer and reader round trip, the rosbag2 metadata, the message
definitions written as schemas, run data decoded from a bag and reduced to one sample per step."""
import numpy as np
import pytest
import yaml
from rclpy.serialization import deserialize_message, serialize_message
from sixton_msgs.msg import ControllerStatus, MotorCommand, VehicleState
from sixton_tools.bag import BagError, BagWriter, read_bag
from sixton_tools.msgdefs import full_definition, ros_type_name
from sixton_tools.run_data import load_run, one_sample_per_step


def _state(seq: int, altitude: float) -> VehicleState:
    s = VehicleState()
    s.sequence, s.altitude, s.roll = seq, altitude, 0.001 * seq
    s.header.stamp.sec, s.header.stamp.nanosec = divmod(seq * 10_000_000, 1_000_000_000)
    s.rotor_speed_rpm = [1000.0 + seq] * 6
    return s


def _write(path, states, commands=(), statuses=()):
    with BagWriter(path, chunk_bytes=4096) as bag:
        bag.add_topic("/sixton/state", "sixton_msgs/msg/VehicleState", "- history: 1\n")
        bag.add_topic("/sixton/motor_command", "sixton_msgs/MotorCommand")
        bag.add_topic("/sixton/controller_status", "sixton_msgs/msg/ControllerStatus")
        for k, s in enumerate(states):
            bag.write("/sixton/state", serialize_message(s), 1_000 + k)
        for k, c in enumerate(commands):
            bag.write("/sixton/motor_command", serialize_message(c), 2_000 + k)
        for k, c in enumerate(statuses):
            bag.write("/sixton/controller_status", serialize_message(c), 3_000 + k)


def test_what_is_written_is_read_back_byte_for_byte_with_its_metadata(tmp_path):
    states = [_state(k, 0.1 + 0.5 * k) for k in range(200)]
    _write(tmp_path / "bag", states)
    read = list(read_bag(tmp_path / "bag"))
    assert [m.topic for m in read] == ["/sixton/state"] * 200
    assert [m.log_time_ns for m in read] == [1_000 + k for k in range(200)]
    assert all(m.type_name == "sixton_msgs/msg/VehicleState" for m in read)
    back = [deserialize_message(m.data, VehicleState) for m in read]
    assert [(b.sequence, b.altitude, list(b.rotor_speed_rpm)) for b in back] == \
        [(s.sequence, s.altitude, list(s.rotor_speed_rpm)) for s in states]
    info = yaml.safe_load((tmp_path / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["storage_identifier"] == "mcap" and info["message_count"] == 200
    counts = {t["topic_metadata"]["name"]: (t["topic_metadata"]["type"], t["message_count"])
              for t in info["topics_with_message_count"]}
    assert counts == {"/sixton/state": ("sixton_msgs/msg/VehicleState", 200),
                      "/sixton/motor_command": ("sixton_msgs/msg/MotorCommand", 0),
                      "/sixton/controller_status": ("sixton_msgs/msg/ControllerStatus", 0)}
    assert info["duration"]["nanoseconds"] == 199 and info["relative_file_paths"] == ["bag_0.mcap"]


def test_a_bag_directory_is_never_overwritten(tmp_path):
    _write(tmp_path / "bag", [_state(0, 0.1)])
    with pytest.raises(BagError, match="not empty"):
        BagWriter(tmp_path / "bag")


def test_the_schema_holds_every_nested_definition():
    text = full_definition("sixton_msgs/msg/VehicleState")
    for nested in ("MSG: std_msgs/Header", "MSG: builtin_interfaces/Time", "MSG: geometry_msgs/Point",
                   "MSG: geometry_msgs/Quaternion", "MSG: geometry_msgs/Vector3"):
        assert nested in text, nested
    top = text.split("\n====", 1)[0]   # the message's own fields come first
    assert "uint64 sequence" in top and "float64[6] rotor_speed_rpm" in top and "MSG:" not in top
    assert ros_type_name("sixton_msgs/MotorCommand") == "sixton_msgs/msg/MotorCommand"


def test_run_data_decodes_the_bag_and_keeps_one_sample_per_step(tmp_path):
    # lockstep's re-sends: state 0 three times, state 1 twice; commands answer each copy
    order = [0, 0, 0, 1, 1, 2, 3]
    states = [_state(k, 0.1 + k) for k in order]
    commands, statuses = [], []
    for k in order:
        c, st = MotorCommand(), ControllerStatus()
        c.state_sequence, c.mv = k, [1500.0 + k] * 6
        st.state_sequence, st.iterations = k, 10 + k
        st.header.stamp = states[0].header.stamp if k == 0 else _state(k, 0).header.stamp
        c.header.stamp = st.header.stamp
        commands.append(c)
        statuses.append(st)
    _write(tmp_path / "bag", states, commands, statuses)
    run = load_run(tmp_path / "bag")
    assert list(run.state["sequence"]) == order
    one = one_sample_per_step(run)
    assert list(one.state["sequence"]) == [0, 1, 2, 3]
    assert np.array_equal(one.state["altitude"], [0.1, 1.1, 2.1, 3.1])
    assert np.array_equal(one.state.t, [1e-9 * (k * 10_000_000) for k in range(4)])
    assert list(one.command["state_sequence"]) == [0, 1, 2, 3]
    assert np.array_equal(one.command["mv"][:, 0], [1500.0, 1501.0, 1502.0, 1503.0])
    assert list(one.status["iterations"]) == [10, 11, 12, 13]


def test_run_data_keeps_the_commands_the_simulator_applied_when_a_standby_commanded_too(tmp_path):
    # two controllers answer every state; the primary's commands act until state 3, the
    # standby's after (each state names the source and state of the command its step applied)
    states, commands, statuses = [], [], []
    for k in range(6):
        s = _state(k, 1.0)
        s.command_source = "" if k == 0 else ("primary" if k <= 3 else "standby")
        s.command_sequence = max(k - 1, 0)
        states.append(s)
        for source, offset in (("primary", 0.0), ("standby", 100.0)):
            c, st = MotorCommand(), ControllerStatus()
            c.source = st.source = source
            c.state_sequence = st.state_sequence = k
            c.mv = [1500.0 + offset + k] * 6
            st.iterations = int(offset) + k
            c.header.stamp = st.header.stamp = s.header.stamp
            commands.append(c)
            statuses.append(st)
    _write(tmp_path / "bag", states, commands, statuses)
    run = load_run(tmp_path / "bag")
    # states 0..4's commands were applied (the step from state 5 did not happen): 0-2 the
    # primary's, 3-4 the standby's
    assert list(run.command["state_sequence"]) == [0, 1, 2, 3, 4]
    assert list(run.command["mv"][:, 0]) == [1500.0, 1501.0, 1502.0, 1603.0, 1604.0]
    assert list(run.status["iterations"]) == [0, 1, 2, 103, 104]
