"""pid_node: the cascaded-PID baseline as a managed node, with the MPC node's topics, messages,
status and failsafe (both share sixton_core.controller_node_base)."""
from __future__ import annotations

import sys

from sixton_core.controller_node_base import ControllerNodeBase, run
from sixton_core.schema import declare
from sixton_core.vehicle import load_vehicle

from .pid import PID_PARAMETERS, CascadedPid, build_pid


class PidNode(ControllerNodeBase):
    load_vehicle = staticmethod(load_vehicle)
    controller_name = "pid"

    def __init__(self):
        super().__init__("sixton_pid")

    def declare_law_parameters(self) -> None:
        declare(self, PID_PARAMETERS)

    def build_law(self, vehicle, failsafe_mv_scale: float) -> CascadedPid:
        return build_pid(vehicle, {p.name: self.get_parameter(p.name).value for p in PID_PARAMETERS},
                         failsafe_mv_scale=failsafe_mv_scale)


def main(args=None) -> int:
    return run(PidNode, args)


if __name__ == "__main__":
    sys.exit(main())
