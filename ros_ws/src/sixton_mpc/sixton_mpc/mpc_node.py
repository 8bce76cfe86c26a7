"""mpc_node: the paper's MPC as a managed ROS 2 node (parameters -> MpcController; the ROS glue
and failsafe rules are in controller_node_base, the parameter schema in parameters.py)."""
from __future__ import annotations

import sys

from sixton_core.controller_node_base import ControllerNodeBase, run
from sixton_core.schema import declare
from sixton_core.vehicle import load_vehicle

from .controller import MpcController
from .formulation import MpcConfigError
from .parameters import LAW_NAMES, PROFILE_PARAMETER, build_controller, law_parameters


class MpcNode(ControllerNodeBase):
    load_vehicle = staticmethod(load_vehicle)
    controller_name = "mpc"

    def __init__(self):
        super().__init__("sixton_mpc")

    def declare_law_parameters(self) -> None:
        # the profile first: it gives every other parameter its default
        declare(self, [PROFILE_PARAMETER])
        profile = self.get_parameter(PROFILE_PARAMETER.name).value
        try:
            schema = law_parameters(profile)
        except MpcConfigError as exc:
            self._profile_error = exc
            schema = law_parameters()
        else:
            self._profile_error = None
        declare(self, schema)

    def build_law(self, vehicle, failsafe_mv_scale: float) -> MpcController:
        if self._profile_error is not None:
            raise self._profile_error
        params = {name: self.get_parameter(name).value for name in LAW_NAMES}
        params["profile"] = self.get_parameter("profile").value
        return build_controller(vehicle, params, failsafe_mv_scale=failsafe_mv_scale)


def main(args=None) -> int:
    return run(MpcNode, args)


if __name__ == "__main__":
    sys.exit(main())
