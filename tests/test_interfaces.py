"""The messages are the contract: their comments say what the model does.

- MotorCommand.msg's rotor geometry (signs of x and y per rotor) against sixton_sim's model;
- the solver status codes the controllers report are ControllerStatus.msg's constants."""
import re

import numpy as np
from testenv import REPO

MSG_DIR = REPO / "ros_ws" / "src" / "sixton_msgs" / "msg"


def test_motor_command_rotor_geometry_matches_the_model():
    from sixton_core.vehicle import VehicleParams, default_params_path

    text = (MSG_DIR / "MotorCommand.msg").read_text()
    pattern = r"rotor (\d) \(upper\) and (\d) \(lower\): arm \w, at x = ([+-])\S+.*?, y = ([+-]?)(\S+?)[ ,;.(]"
    lines = re.findall(pattern, text)
    assert len(lines) == 3, lines
    positions = VehicleParams.from_yaml(default_params_path()).rotor_position_m
    for upper, lower, x_sign, y_sign, y_value in lines:
        for rotor in (int(upper), int(lower)):
            x, y = positions[rotor - 1, :2]
            assert np.sign(x) == (1 if x_sign == "+" else -1), (rotor, x)
            expected_y = 0 if y_value.startswith("0") else (1 if y_sign == "+" else -1)
            assert np.sign(y) == expected_y, (rotor, y)
    # eq. 3's upper rotors are 1, 3, 5
    from sixton_core.vehicle import UPPER

    assert list(np.where(UPPER)[0] + 1) == [1, 3, 5]


def test_solver_status_codes_are_the_message_constants():
    from sixton_core import control_result
    from sixton_msgs.msg import ControllerStatus

    for name in ("SOLVER_NONE", "SOLVER_SOLVED", "SOLVER_MAX_ITERATIONS", "SOLVER_INFEASIBLE", "SOLVER_INVALID_INPUT"):
        assert getattr(control_result, name) == getattr(ControllerStatus, name), name


def test_a_flight_reference_with_and_without_its_plan_reads_back_with_rosbags():
    """rclpy's serializer (what the in-process recorder writes) and rosbags (an independent
    reader) agree on FlightReference with the shaper's plan and without one: empty double
    sequences back to back, or at a message's end, serialize differently in the two."""
    import numpy as np
    from bag_check import typestore
    from rclpy.serialization import serialize_message
    from sixton_core.messages import fill_flight_reference, fill_reference_plan, reference_plan
    from sixton_msgs.msg import FlightReference

    store = typestore()
    values = np.arange(12.0).reshape(3, 4)
    for plan in ((values, -values), (np.empty((0, 4)), np.empty((0, 4)))):
        msg = fill_reference_plan(fill_flight_reference(FlightReference(), 10, [0.1, 0.2, 0.3, 4.0],
                                                        [0.0, 0.0, 0.0, 1.0]), *plan, 0.01)
        back = store.deserialize_cdr(serialize_message(msg), "sixton_msgs/msg/FlightReference")
        assert back.altitude == 4.0 and back.plan_period_s == (0.01 if len(plan[0]) else 0.0)
        assert np.array_equal(np.asarray(back.plan), np.asarray(msg.plan))
        got = reference_plan(msg)
        if len(plan[0]):
            assert np.array_equal(got[0], values) and np.array_equal(got[1], -values)
        else:
            assert got is None
