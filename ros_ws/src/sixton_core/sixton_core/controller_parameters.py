"""The parameters both controller nodes have (ControllerNodeBase declares them; scenario blocks
and the in-process loop tell them from the law's parameters by this table): the one schema
(sixton_core.schema). No ROS here."""
from .constants import FAILSAFE_MV_SCALE
from .schema import Param

CONTROLLER_NODE_PARAMETERS = (
    Param("vehicle_params_file", "", "YAML of physical constants; empty: sixton_core's config/sixton_vehicle.yaml"),
    Param("stale_timeout_s", 0.03, "state age (stamp vs clock) or wall-time gap that triggers the failsafe; "
          "0 disables [s]", (0.0, 60.0)),
    Param("failsafe_mv_scale", FAILSAFE_MV_SCALE, "failsafe command as a fraction of the 14 V hover trim [-]",
          (0.0, 1.5)),
    Param("autostart", False, "configure and activate at start-up"),
    Param("queue_depth", 10, "depth of the state and reference queues: deeper for replays that must not drop "
          "any [messages]", (1, 100000)),
    Param("wait_for_command_readers", 0, "answer no state until the command writer has matched this many readers "
          "(the simulator and the recorder: a writer matched mid-flight can lose the samples written while it "
          "matches); 0: at once [-]", (0, 1000)),
    Param("wait_for_status_readers", 0, "and the status writer this many (the recorder) [-]", (0, 1000)),
    Param("sync_reference", False, "answer a state only with the reference stamped for it (deterministic "
          "lockstep); false: use the latest reference"),
)

# rclpy's own parameters, which every node has (a scenario block may set them)
ROS_PARAMETERS = ("use_sim_time", "start_type_description_service")
