"""The controller node base's configure: a law that cannot be built fails the transition with a
line naming why, whatever kind of error its build raises (a parameter's ValueError, the MPC's
generated step failing to build, a RuntimeError; a file error)."""
import pytest
import rclpy
from rclpy.lifecycle import TransitionCallbackReturn
from sixton_core.controller_node_base import ControllerNodeBase
from sixton_core.vehicle import VehicleParams, default_params_path


@pytest.mark.parametrize("error", [ValueError("parameter 'horizon' must be >= 1"),
                                   RuntimeError("no C compiler 'cc' to build the generated MPC step"),
                                   OSError("cannot write /nonexistent/step")])
def test_a_law_that_cannot_be_built_fails_configure_with_its_reason(error):
    said = []

    class Failing(ControllerNodeBase):
        controller_name = "failing"
        load_vehicle = staticmethod(lambda path: VehicleParams.from_yaml(path or default_params_path()))

        def declare_law_parameters(self):
            pass

        def build_law(self, vehicle, failsafe_mv_scale):
            raise error

    rclpy.init()
    try:
        node = Failing("failing_controller")
        node.get_logger().error = said.append          # what the node says, captured
        assert node.on_configure(None) == TransitionCallbackReturn.FAILURE
        assert said == [f"configure failed: {error}"]
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
