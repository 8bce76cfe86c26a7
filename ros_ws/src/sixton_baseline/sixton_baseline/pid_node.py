"""pid_node: the cascaded-PID baseline as a managed node, with the MPC node's topics, messages,
status and failsafe (both share sixton_core.controller_node_base)."""
from __future__ import annotations

import sys

from sixton_core.controller_node_base import ControllerNodeBase, describe, run
from sixton_core.vehicle import load_vehicle

from .pid import SAMPLE_TIME_S, CascadedPid, PidGains, build_pid

_D = PidGains()
# name: (default, description)
PID_PARAMETERS = {
    "angle_kp": (list(_D.angle_kp), "angle loop P gains roll, pitch, yaw [1/s]"),
    "rate_kp": (list(_D.rate_kp), "rate loop P gains [rad/s^2 per rad/s]"),
    "rate_ki": (list(_D.rate_ki), "rate loop I gains [rad/s^2 per rad]"),
    "rate_kd": (list(_D.rate_kd), "rate loop D gains [rad/s^2 per rad/s^2]"),
    "rate_limit": (list(_D.rate_limit), "rate set-point limits [rad/s]"),
    "angular_acceleration_limit": (list(_D.angular_acceleration_limit), "rate loop output limits [rad/s^2]"),
    "altitude_kp": (_D.altitude_kp, "altitude loop P gain [1/s]"),
    "climb_kp": (_D.climb_kp, "climb-rate loop P gain [1/s]"),
    "climb_ki": (_D.climb_ki, "climb-rate loop I gain [1/s^2]"),
    "climb_limit": (_D.climb_limit, "climb-rate set-point limit [m/s]"),
    "vertical_acceleration_limit": (_D.vertical_acceleration_limit, "vertical acceleration limit [m/s^2]"),
    "derivative_filter_s": (_D.derivative_filter_s, "derivative filter time constant [s]"),
    "takeoff_altitude_m": (_D.takeoff_altitude_m, "below this altitude: level set-points, integrators held [m]"),
    "thrust_margin": (_D.thrust_margin, "share of the full thrust the collective leaves to the attitude torques; "
                      "the tilt set-point is capped so that the rest carries the weight [-]"),
    "design_voltage_v": (_D.design_voltage_v, "battery voltage the tilt cap assumes when none is measured [V]"),
    "sample_time_s": (SAMPLE_TIME_S, "control period [s]"),
}


class PidNode(ControllerNodeBase):
    load_vehicle = staticmethod(load_vehicle)
    controller_name = "pid"

    def __init__(self):
        super().__init__("sixton_pid")

    def declare_law_parameters(self) -> None:
        for name, (default, text) in PID_PARAMETERS.items():
            self.declare_parameter(name, default, describe(text))

    def build_law(self, vehicle, failsafe_mv_scale: float) -> CascadedPid:
        return build_pid(vehicle, {name: self.get_parameter(name).value for name in PID_PARAMETERS},
                         failsafe_mv_scale=failsafe_mv_scale)


def main(args=None) -> int:
    return run(PidNode, args)


if __name__ == "__main__":
    sys.exit(main())
