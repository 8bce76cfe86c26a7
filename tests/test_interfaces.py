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
    from sixton_mpc import controller
    from sixton_msgs.msg import ControllerStatus

    for name in ("SOLVER_NONE", "SOLVER_SOLVED", "SOLVER_MAX_ITERATIONS", "SOLVER_INFEASIBLE", "SOLVER_INVALID_INPUT"):
        assert getattr(controller, name) == getattr(ControllerStatus, name), name
