"""mpc_node: the paper's MPC as a managed ROS 2 node (parameters -> MpcController; the ROS glue
and failsafe rules are in controller_node_base, the parameter schema in parameters.py)."""
from __future__ import annotations

import sys

from sixton_core.controller_node_base import ControllerNodeBase, describe, run
from sixton_core.vehicle import load_vehicle

from .controller import MpcController
from .design import PROFILES
from .formulation import MpcConfigError
from .parameters import LAW_FIELDS, build_controller, defaults


class MpcNode(ControllerNodeBase):
    load_vehicle = staticmethod(load_vehicle)
    controller_name = "mpc"

    def __init__(self):
        super().__init__("sixton_mpc")

    def declare_law_parameters(self) -> None:
        # the profile first: it gives every other parameter its default
        profile = self.declare_parameter("profile", "flight", describe(
            f"set of defaults for every law parameter: {' | '.join(sorted(PROFILES))}")).value
        try:
            values = defaults(profile)
        except MpcConfigError as exc:
            self._profile_error = exc
            values = defaults("flight")
        else:
            self._profile_error = None
        for name, (text, span, integer) in LAW_FIELDS.items():
            lo, hi = span if span else (None, None)
            self.declare_parameter(name, values[name], describe(text, lo, hi, integer))

    def build_law(self, vehicle, failsafe_mv_scale: float) -> MpcController:
        if self._profile_error is not None:
            raise self._profile_error
        params = {name: self.get_parameter(name).value for name in LAW_FIELDS}
        params["profile"] = self.get_parameter("profile").value
        return build_controller(vehicle, params, failsafe_mv_scale=failsafe_mv_scale)


def main(args=None) -> int:
    return run(MpcNode, args)


if __name__ == "__main__":
    sys.exit(main())
