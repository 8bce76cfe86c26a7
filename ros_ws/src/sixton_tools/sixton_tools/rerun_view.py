"""Rerun views of Sixton runs: what the paper's figures show (roll, pitch, yaw, altitude against
their references, the six MVs with their limits, the solver's iterations and solve time) and a
3D view of the vehicle (body, arms, rotors) moving.

Offline: ``convert(bag, rrd)``. Viewing: ``open_viewer`` (native, needs a display) or ``serve``
(web viewer on 127.0.0.1 unless told otherwise, for headless machines). Analytics are switched
off before any viewer starts.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from .run_data import RunData, load_run

ANGLES = ("roll", "pitch", "yaw")
REFERENCE_COLOR = [120, 120, 120]
ACTUAL_COLORS = {"roll": [31, 119, 180], "pitch": [214, 39, 40], "yaw": [44, 160, 44], "altitude": [148, 103, 189]}
MV_COLORS = [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189], [140, 86, 75]]
TIMELINE = "sim_time"
WIND_COLORS = {"wind_east": [31, 119, 180], "wind_north": [214, 39, 40], "wind_up": [44, 160, 44]}


def blueprint() -> rrb.Blueprint:
    """Layout after the paper's figures: states left, MVs and solver right, vehicle in 3D."""
    states = rrb.Vertical(*[rrb.TimeSeriesView(origin=f"/states/{k}", name=f"{k} [{'m' if k == 'altitude' else 'rad'}]")
                            for k in (*ANGLES, "altitude")])
    solver = rrb.Vertical(
        rrb.TimeSeriesView(origin="/mv", name="MV [(RPS)^2] and hard limits"),
        rrb.TimeSeriesView(origin="/solver/iterations", name="solver iterations"),
        rrb.TimeSeriesView(origin="/solver/solve_time_ms", name="solve time [ms]"),
        rrb.TimeSeriesView(origin="/wind", name="wind, world ENU [m/s]"))
    return rrb.Blueprint(rrb.Horizontal(states, solver, rrb.Spatial3DView(origin="/world", name="vehicle")),
                         collapse_panels=True)


def scalar_columns(rec: rr.RecordingStream, path: str, t: np.ndarray, values: np.ndarray) -> None:
    """One scalar series at sim times t [s]."""
    if len(t) == 0:
        return
    rec.send_columns(path, indexes=[rr.TimeColumn(TIMELINE, duration=t)],
                     columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=float)))


def pose_columns(rec: rr.RecordingStream, t: np.ndarray, position_m: np.ndarray, xyzw: np.ndarray) -> None:
    """The vehicle's pose (n positions [m, world], n quaternions x, y, z, w) at sim times t [s]."""
    rec.send_columns("/world/vehicle", indexes=[rr.TimeColumn(TIMELINE, duration=t)],
                     columns=rr.Transform3D.columns(translation=position_m, quaternion=xyzw))


def vehicle_geometry(rec: rr.RecordingStream) -> None:
    """Static body, arms and rotors in the body frame (eq. 3 geometry from the vehicle constants)."""
    from sixton_core.vehicle import VehicleParams, default_params_path

    p = VehicleParams.from_yaml(default_params_path())
    rotors = p.rotor_position_m[::2]  # one position per coaxial pair
    rec.log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("/world/vehicle/body", rr.Boxes3D(half_sizes=[[0.12, 0.08, 0.04]], colors=[[80, 80, 80]]), static=True)
    rec.log("/world/vehicle/arms", rr.LineStrips3D([[[0, 0, 0], list(r)] for r in rotors], radii=0.01,
                                                   colors=[[40, 40, 40]]), static=True)
    up = [[r[0], r[1], 0.05] for r in rotors]
    down = [[r[0], r[1], -0.05] for r in rotors]
    rec.log("/world/vehicle/rotors", rr.Ellipsoids3D(centers=up + down, half_sizes=[[0.2, 0.2, 0.005]] * 6,
                                                     colors=[[31, 119, 180]] * 3 + [[255, 127, 14]] * 3,
                                                     fill_mode="solid"), static=True)


def log_run(data: RunData, rec: rr.RecordingStream, mv_limits: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """Everything the blueprint shows, as columns (fast for whole runs)."""
    for k in (*ANGLES, "altitude"):
        rec.log(f"/states/{k}/actual", rr.SeriesLines(colors=[ACTUAL_COLORS[k]], names=[k], widths=[2.0]),
                static=True)
        rec.log(f"/states/{k}/reference", rr.SeriesLines(colors=[REFERENCE_COLOR], names=[f"{k} reference"],
                                                         widths=[1.0]), static=True)
        scalar_columns(rec, f"/states/{k}/actual", data.state.t, data.state[k])
        if len(data.reference):
            scalar_columns(rec, f"/states/{k}/reference", data.reference.t, data.reference[k])
    mv = data.command["mv"]
    for i in range(6):
        rec.log(f"/mv/mv{i + 1}", rr.SeriesLines(colors=[MV_COLORS[i]], names=[f"MV{i + 1}"]), static=True)
        scalar_columns(rec, f"/mv/mv{i + 1}", data.command.t, mv[:, i])
    if mv_limits is not None and len(data.command):
        t = data.command.t[[0, -1]]
        for name, values in (("min", mv_limits[0]), ("max", mv_limits[1])):
            for kind, idx in (("upper", 0), ("lower", 1)):
                path = f"/mv/limits/{kind}_{name}"
                rec.log(path, rr.SeriesLines(colors=[[0, 0, 0]], names=[f"{kind} rotors {name}"], widths=[0.5]),
                        static=True)
                scalar_columns(rec, path, t, [values[idx]] * 2)
    for key, color in WIND_COLORS.items():   # the air's velocity the simulator applied (its truth)
        if key in data.state.values:
            rec.log(f"/wind/{key}", rr.SeriesLines(colors=[color], names=[key.replace("_", " ")]), static=True)
            scalar_columns(rec, f"/wind/{key}", data.state.t, data.state[key])
    if len(data.status):
        scalar_columns(rec, "/solver/iterations", data.status.t, data.status["iterations"])
        scalar_columns(rec, "/solver/solve_time_ms", data.status.t, 1e3 * data.status["solve_time"])
        scalar_columns(rec, "/solver/failsafe", data.status.t, data.status["failsafe_active"].astype(float))
    # the vehicle's pose at 25 Hz is plenty for the eye
    step = max(1, len(data.state) // max(1, int((data.state.t[-1] - data.state.t[0]) * 25) or 1))
    idx = np.arange(0, len(data.state), step)
    pose_columns(rec, data.state.t[idx], data.state["position"][idx], data.state["orientation_xyzw"][idx])
    rec.send_columns("/world/trail", indexes=[rr.TimeColumn(TIMELINE, duration=data.state.t[idx])],
                     columns=rr.Points3D.columns(positions=data.state["position"][idx]))


def convert(bag: str | Path, rrd: str | Path, recover: bool = False) -> Path:
    """Write an .rrd of a recorded run (run dir, bag dir or .mcap)."""
    from sixton_core.vehicle import VehicleParams, default_params_path

    data = load_run(bag, recover=recover)
    rrd = Path(rrd)
    rec = rr.RecordingStream("sixton", recording_id=f"sixton-{Path(bag).resolve().name}")
    rec.save(rrd, default_blueprint=blueprint())
    vehicle_geometry(rec)
    log_run(data, rec, VehicleParams.from_yaml(default_params_path()).mv_limits())
    rec.flush()
    rec.disconnect()
    return rrd


def rerun_binary() -> str:
    exe = shutil.which("rerun") or str(Path(sys.executable).parent / "rerun")
    return exe


def disable_analytics() -> None:
    subprocess.run([rerun_binary(), "analytics", "disable"], capture_output=True, timeout=30, check=False)


def open_viewer(rrd: Path) -> None:
    """The native viewer on a display, else say how to view the file."""
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        print(f"[rerun] no display here: view it elsewhere with `rerun {rrd}`, or serve it with --rerun serve",
              file=sys.stderr)
        return
    disable_analytics()
    subprocess.Popen([rerun_binary(), str(rrd)], start_new_session=True)


def serve_command(rrd: Path, bind: str = "127.0.0.1", port: int = 9090, grpc_port: int = 9876) -> list[str]:
    return [rerun_binary(), "--serve-web", "--bind", bind, "--web-viewer-port", str(port), "--port", str(grpc_port),
            str(rrd)]


def serve(rrd: Path, bind: str = "127.0.0.1", port: int = 9090) -> None:
    """Serve the web viewer (blocking until Ctrl-C); binds to 127.0.0.1 unless told otherwise."""
    disable_analytics()
    print(f"[rerun] web viewer on http://{bind}:{port} (Ctrl-C stops it)", file=sys.stderr)
    try:
        subprocess.run(serve_command(rrd, bind, port), check=False)
    except KeyboardInterrupt:
        pass
