"""rerun_bridge: live Rerun view of a running stack (the blueprint of rerun_view).

Parameters: ``mode`` = spawn (start a native viewer; needs a display), connect (to a viewer or
server at ``url``, e.g. one served by ``rerun --serve-web --bind 127.0.0.1``), or save (to
``path``, an .rrd). Logs states against references, the six MVs, the solver's iterations and
solve time, and the vehicle's pose, on the simulator's time.

Rows are buffered and sent as columns twice a second (wall time), not logged one by one: the
Rerun SDK (0.41) keeps memory per chunk it sends. Measured in the 10-minute soak, row-by-row
logging grew the bridge by 40 MB, and columns of 10 rows (0.1 s) by 72 MB; alone, 60000 steps of
26 series grew a process by 57 MB with 10-row columns, and by 1.6 MB after its first 15000 steps
with 50-row columns (row-by-row logging also cost 3x the CPU of columns).
"""
from __future__ import annotations

import sys
from collections import defaultdict

import numpy as np
import rerun as rr
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sixton_core import topics
from sixton_core.hot_loop import WAKE_PERIOD
from sixton_core.node_runner import run_node
from sixton_core.schema import Param, declare, refuse_unknown_overrides
from sixton_msgs.msg import ControllerStatus, FlightReference, MotorCommand, VehicleState

from .rerun_view import blueprint, disable_analytics, pose_columns, scalar_columns, vehicle_geometry

FLUSH_PERIOD_S = 0.5  # wall time between two batches sent to Rerun (the live view lags by up to this)
RERUN_BRIDGE_PARAMETERS = (
    Param("mode", "spawn", "spawn a viewer, connect to one, or save to a file", choices=("spawn", "connect", "save")),
    Param("url", "rerun+http://127.0.0.1:9876/proxy", "viewer/server to connect to (mode connect)"),
    Param("path", "live.rrd", "output .rrd (mode save)"),
    WAKE_PERIOD,   # read in batches by the node's HotLoop (node_runner)
)


class RerunBridge(Node):
    def __init__(self):
        super().__init__("sixton_rerun_bridge")
        declare(self, RERUN_BRIDGE_PARAMETERS)
        refuse_unknown_overrides(self)
        mode = self.get_parameter("mode").value
        self.rec = rr.RecordingStream("sixton", recording_id="sixton-live")
        if mode == "spawn":
            disable_analytics()
            self.rec.spawn(default_blueprint=blueprint())
        elif mode == "connect":
            self.rec.connect_grpc(self.get_parameter("url").value, default_blueprint=blueprint())
        elif mode == "save":
            self.rec.save(self.get_parameter("path").value, default_blueprint=blueprint())
        else:
            raise ValueError(f"parameter 'mode' must be spawn, connect or save, got {mode!r}")
        vehicle_geometry(self.rec)
        self._scalars: dict[str, list[tuple[float, float]]] = defaultdict(list)  # path -> [(t [s], value)]
        self._poses: list[tuple[float, list[float], list[float]]] = []  # (t [s], position [m], xyzw)
        q = topics.RECORD_QOS
        self.create_subscription(VehicleState, topics.STATE, self.on_state, q)
        self.create_subscription(FlightReference, topics.REFERENCE, self.on_reference, q)
        self.create_subscription(MotorCommand, topics.MOTOR_COMMAND, self.on_command, q)
        self.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS, self.on_status, q)
        # wall time: the view keeps up even while the simulator's clock stands still
        self.create_timer(FLUSH_PERIOD_S, self.flush, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _add(self, path: str, stamp, value: float) -> None:
        self._scalars[path].append((topics.stamp_seconds(stamp), float(value)))

    def on_state(self, m: VehicleState) -> None:
        for k in ("roll", "pitch", "yaw", "altitude"):
            self._add(f"/states/{k}/actual", m.header.stamp, getattr(m, k))
        q = m.orientation
        self._poses.append((topics.stamp_seconds(m.header.stamp), [m.position.x, m.position.y, m.position.z],
                            [q.x, q.y, q.z, q.w]))

    def on_reference(self, m: FlightReference) -> None:
        for k in ("roll", "pitch", "yaw", "altitude"):
            self._add(f"/states/{k}/reference", m.header.stamp, getattr(m, k))

    def on_command(self, m: MotorCommand) -> None:
        for i, v in enumerate(m.mv):
            self._add(f"/mv/mv{i + 1}", m.header.stamp, v)

    def on_status(self, m: ControllerStatus) -> None:
        self._add("/solver/iterations", m.header.stamp, m.iterations)
        self._add("/solver/solve_time_ms", m.header.stamp, 1e3 * m.solve_time)
        self._add("/solver/failsafe", m.header.stamp, float(m.failsafe_active))

    def flush(self) -> None:
        """Send what arrived since the last flush, one column per entity."""
        for path, rows in self._scalars.items():
            if rows:
                t, values = np.array(rows).T
                scalar_columns(self.rec, path, t, values)
                rows.clear()
        if self._poses:
            t, position, xyzw = (np.array(column) for column in zip(*self._poses, strict=True))
            pose_columns(self.rec, t, position, xyzw)
            self._poses.clear()


def _close(node: RerunBridge) -> None:
    node.flush()
    node.rec.flush()


def main(args=None) -> int:
    return run_node(RerunBridge, "rerun_bridge", (ValueError,), on_exit=_close,
                    init_kwargs={"args": args})


if __name__ == "__main__":
    sys.exit(main())
