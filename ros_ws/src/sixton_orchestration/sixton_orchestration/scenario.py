"""Scenario files: what a run flies (YAML, validated; every error names the field).

    name: nominal_mpc                # default: the file name
    description: ...
    controller: mpc                  # mpc | pid
    mode: lockstep                   # lockstep | realtime
    duration_s: 30.0
    setpoints:                       # applied on the simulator's clock by the reference shaper
      - {time_s: 0.0, roll: 0.2618, pitch: -0.2618, yaw: 0.7854, altitude: 5.0}
    disturbances:
      wind_up: [[0, 0], [10, 0], [20, 5]]     # [t [s], upward wind [m/s]] points
      wind_east: [[0, 0], [5, 0], [5.5, 5]]   # [t [s], wind towards east [m/s]] points (and wind_north)
      turbulence_wind20_mps: 0.0               # Dryden turbulence for this wind at 20 ft [m/s]; 0: none
      turbulence_seed: 0
      battery: [[0, 14.0]]                     # [t [s], voltage [V]] points
      altitude_noise_m: 0.0
      attitude_noise_rad: 0.0
      noise_seed: 0
      command_delay_steps: 0                   # a command acts this many periods after its state
    shaper: {mode: slew, rate_limits: [1, 1, 1, 10], acceleration_limits: [5, 5, 5, 10]}
    mpc: {constraint_horizon: 5, solver: gpad, ...}   # any mpc_node parameter
    pid: {...}                                          # any pid_node parameter
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from ament_index_python.packages import get_package_share_directory

# the shipped scenarios: installed with the package (setup.py), edited in its source scenarios/
SCENARIO_DIR = Path(get_package_share_directory("sixton_orchestration")) / "scenarios"
TOP_KEYS = {"name", "description", "controller", "mode", "duration_s", "setpoints", "disturbances", "shaper",
            "mpc", "pid"}
SETPOINT_KEYS = {"time_s", "roll", "pitch", "yaw", "altitude"}
DISTURBANCE_KEYS = {"wind_up", "wind_east", "wind_north", "turbulence_wind20_mps", "turbulence_seed", "battery",
                    "altitude_noise_m", "attitude_noise_rad", "noise_seed", "command_delay_steps"}
def _sim_default_points(name: str) -> list[list[float]]:
    """A simulator profile parameter's default (flat [t0, v0, t1, v1, ...]) as [time_s, value] points."""
    from sixton_sim.settings import SIM_PARAMETERS

    flat = next(p.default for p in SIM_PARAMETERS if p.name == name)
    return [list(flat[i:i + 2]) for i in range(0, len(flat), 2)]


def _shaper_keys() -> set[str]:
    """The shaper block's keys: the shaper's law parameters (one schema)."""
    from sixton_core.reference_shaper import SHAPER_LAW_PARAMETERS

    return {p.name for p in SHAPER_LAW_PARAMETERS}


class ScenarioError(ValueError):
    """A scenario file is unreadable or has a wrong, missing or unknown field."""


def _controller_node_schema():
    """The parameters of both controller nodes that configure the node, not the control law
    (sixton_core.controller_parameters; ControllerNodeBase declares them), with rclpy's own."""
    from sixton_core.controller_parameters import CONTROLLER_NODE_PARAMETERS, ROS_PARAMETERS
    from sixton_core.schema import Param

    return (*CONTROLLER_NODE_PARAMETERS, *(Param(name, False, "rclpy's own") for name in ROS_PARAMETERS))


CONTROLLER_NODE_KEYS = frozenset(p.name for p in _controller_node_schema())


def check_controller_block(controller: str, block: dict, where: str) -> None:
    """A scenario's ``mpc:`` or ``pid:`` block against the controller's schema (every name, type
    and range), before any process starts; ScenarioError naming the key."""
    law = {k: v for k, v in block.items() if k not in CONTROLLER_NODE_KEYS}
    try:
        if controller == "mpc":
            from sixton_mpc.parameters import settings_of

            settings_of(law)
        else:
            from sixton_baseline.pid import pid_settings_of

            pid_settings_of(law)
    except ValueError as exc:
        raise ScenarioError(f"{where}: {exc}") from None
    typed_controller_block(controller, block, where)   # the node's own keys, against its schema


def typed_controller_block(controller: str, block: dict, where: str | None = None) -> dict:
    """An ``mpc:`` or ``pid:`` block's values as the node declares them (every key against the
    node's whole schema; ScenarioError naming it): 1000 for a float parameter is 1000.0 in the
    node's parameter file (rclpy refuses an INTEGER for a DOUBLE)."""
    from sixton_core.schema import check

    if controller == "mpc":
        from sixton_mpc.parameters import PROFILE_PARAMETER, law_parameters

        law = (PROFILE_PARAMETER, *law_parameters(block.get("profile", PROFILE_PARAMETER.default)))
    else:
        from sixton_baseline.pid import PID_PARAMETERS

        law = PID_PARAMETERS
    return check(block, (*_controller_node_schema(), *law), where or controller, error=ScenarioError)


def typed_shaper_block(block: dict) -> dict:
    """A checked ``shaper:`` block's values as the shaper node declares them."""
    from sixton_core.reference_shaper import SHAPER_PARAMETERS
    from sixton_core.schema import check

    return check(block, SHAPER_PARAMETERS, "shaper")


def check_shaper_block(block: dict, where: str = "shaper") -> None:
    from sixton_core.reference_shaper import ShaperConfigError, shaper_settings_of

    try:
        shaper_settings_of(block, where)
    except ShaperConfigError as exc:
        raise ScenarioError(str(exc)) from None


def _number(value, where: str, minimum: float | None = None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioError(f"{where}: expected a finite number, got {value!r}")
    if minimum is not None and value < minimum:
        raise ScenarioError(f"{where}: must be >= {minimum}, got {value!r}")
    return float(value)


def _sim_number(value, where: str, sim_name: str, low: float | None = None) -> float:
    """A number the simulator takes as its parameter ``sim_name``: within that parameter's range
    (sixton_sim.settings, one schema; ``low`` raises its lower end), ScenarioError naming ``where``."""
    from sixton_sim.settings import SIM_PARAMETERS

    lo, hi = next(p.span for p in SIM_PARAMETERS if p.name == sim_name)
    lo = lo if low is None else max(lo, low)
    number = _number(value, where, lo)
    if number > hi:
        raise ScenarioError(f"{where}: must be <= {hi:g}, got {value!r}")
    return number


def _mapping(value, where: str, allowed: set[str]) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: expected a mapping, got {type(value).__name__}")
    unknown = sorted(set(value) - allowed)
    if unknown:
        raise ScenarioError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
    return value


def _seed(disturbances: dict, key: str) -> int:
    seed = disturbances.get(key, 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ScenarioError(f"disturbances.{key}: expected an int >= 0, got {seed!r}")
    return seed


def _profile(value, where: str) -> list[list[float]]:
    if not isinstance(value, list) or not value:
        raise ScenarioError(f"{where}: expected a list of [time_s, value] points")
    points = []
    for i, point in enumerate(value):
        if not isinstance(point, list) or len(point) != 2:
            raise ScenarioError(f"{where}[{i}]: expected [time_s, value], got {point!r}")
        points.append([_number(point[0], f"{where}[{i}][0]"), _number(point[1], f"{where}[{i}][1]")])
    if any(b[0] <= a[0] for a, b in itertools.pairwise(points)):
        raise ScenarioError(f"{where}: times must increase strictly")
    return points


@dataclass
class Scenario:
    name: str
    description: str
    controller: str
    mode: str
    duration_s: float
    setpoints: list[dict]
    # the simulator's own defaults (sixton_sim/settings.py), as [time_s, value] points
    wind_up: list[list[float]] = field(default_factory=lambda: _sim_default_points("wind_up_profile"))
    wind_east: list[list[float]] = field(default_factory=lambda: _sim_default_points("wind_east_profile"))
    wind_north: list[list[float]] = field(default_factory=lambda: _sim_default_points("wind_north_profile"))
    turbulence_wind20_mps: float = 0.0
    turbulence_seed: int = 0
    battery: list[list[float]] = field(default_factory=lambda: _sim_default_points("battery_profile"))
    altitude_noise_m: float = 0.0
    attitude_noise_rad: float = 0.0
    noise_seed: int = 0
    command_delay_steps: int = 0
    shaper: dict = field(default_factory=dict)
    mpc: dict = field(default_factory=dict)
    pid: dict = field(default_factory=dict)
    source: Path | None = None

    def with_overrides(self, controller: str | None = None, mode: str | None = None,
                       duration_s: float | None = None) -> Scenario:
        import dataclasses

        out = dataclasses.replace(self)
        if controller:
            out.controller = _choice(controller, "controller", ("mpc", "pid"))
            block = out.mpc if out.controller == "mpc" else out.pid
            check_controller_block(out.controller, block, out.controller)
        if mode:
            out.mode = _choice(mode, "mode", ("lockstep", "realtime"))
        if duration_s is not None:
            out.duration_s = _sim_number(duration_s, "duration_s", "duration_s", 0.01)
        return out

    def schedule_parameter(self) -> list[float]:
        """The shaper's flat schedule [t, roll, pitch, yaw, altitude, ...]."""
        return [float(sp[k]) for sp in self.setpoints for k in ("time_s", "roll", "pitch", "yaw", "altitude")]

    def final_setpoint(self) -> dict:
        return self.setpoints[-1]


def _choice(value, where: str, options: tuple[str, ...]) -> str:
    if value not in options:
        raise ScenarioError(f"{where}: must be one of {list(options)}, got {value!r}")
    return value


def parse(data, name: str, source: Path | None = None) -> Scenario:
    """Validate a scenario mapping (see the module docstring)."""
    data = _mapping(data, "scenario", TOP_KEYS)
    for key in ("controller", "duration_s", "setpoints"):
        if key not in data:
            raise ScenarioError(f"scenario: missing required key '{key}'")
    setpoints = data["setpoints"]
    if not isinstance(setpoints, list) or not setpoints:
        raise ScenarioError("setpoints: expected a non-empty list of {time_s, roll, pitch, yaw, altitude}")
    parsed_sp = []
    for i, sp in enumerate(setpoints):
        sp = _mapping(sp, f"setpoints[{i}]", SETPOINT_KEYS)
        missing = sorted(SETPOINT_KEYS - set(sp))
        if missing:
            raise ScenarioError(f"setpoints[{i}]: missing {missing}")
        parsed_sp.append({k: _number(sp[k], f"setpoints[{i}].{k}") for k in SETPOINT_KEYS})
    times = [sp["time_s"] for sp in parsed_sp]
    if any(b <= a for a, b in itertools.pairwise(times)):
        raise ScenarioError("setpoints: time_s must increase strictly")
    dist = _mapping(data.get("disturbances"), "disturbances", DISTURBANCE_KEYS)
    shaper = _mapping(data.get("shaper"), "shaper", _shaper_keys())
    for key in ("mpc", "pid"):
        if not isinstance(data.get(key, {}) or {}, dict):
            raise ScenarioError(f"{key}: expected a mapping")
    controller = _choice(data["controller"], "controller", ("mpc", "pid"))
    other = "pid" if controller == "mpc" else "mpc"
    if data.get(other):
        raise ScenarioError(f"{other}: a block for the {other.upper()}, but the scenario flies the "
                            f"{controller.upper()} (controller: {controller}); move it to '{controller}:' or drop it")
    if data.get(controller):
        check_controller_block(controller, data[controller], controller)
    if shaper:
        check_shaper_block(shaper)
    seed, turbulence_seed = (_seed(dist, key) for key in ("noise_seed", "turbulence_seed"))
    delay = dist.get("command_delay_steps", 0)
    if isinstance(delay, bool) or not isinstance(delay, int) or not 0 <= delay <= 1000:
        raise ScenarioError(f"disturbances.command_delay_steps: expected an int in 0..1000, got {delay!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ScenarioError("description: expected a string")
    return Scenario(
        name=str(data.get("name", name)), description=description,
        controller=controller,
        mode=_choice(data.get("mode", "lockstep"), "mode", ("lockstep", "realtime")),
        duration_s=_sim_number(data["duration_s"], "duration_s", "duration_s", 0.01), setpoints=parsed_sp,
        **{key: _profile(dist[key], f"disturbances.{key}") if key in dist else _sim_default_points(f"{key}_profile")
           for key in ("wind_up", "wind_east", "wind_north")},
        turbulence_wind20_mps=_sim_number(dist.get("turbulence_wind20_mps", 0.0), "disturbances.turbulence_wind20_mps",
                                          "turbulence_wind20_mps"),
        turbulence_seed=turbulence_seed,
        battery=_profile(dist["battery"], "disturbances.battery") if "battery" in dist else
        _sim_default_points("battery_profile"),
        altitude_noise_m=_sim_number(dist.get("altitude_noise_m", 0.0), "disturbances.altitude_noise_m",
                                     "altitude_noise_m"),
        attitude_noise_rad=_sim_number(dist.get("attitude_noise_rad", 0.0), "disturbances.attitude_noise_rad",
                                       "attitude_noise_rad"),
        noise_seed=seed, command_delay_steps=delay, shaper=shaper, mpc=dict(data.get("mpc") or {}),
        pid=dict(data.get("pid") or {}),
        source=source)


def read_yaml(name_or_path: str | Path, folder: Path, what: str, error: type[ValueError]) -> tuple[Path, object]:
    """(path, data) of a YAML file given by path or by name (a file in ``folder``); an unreadable
    or invalid file is ``error`` naming it (and the shipped names)."""
    path = Path(name_or_path)
    if not path.suffix:
        path = folder / f"{name_or_path}.yaml"
    try:
        return path, yaml.safe_load(path.read_text())
    except OSError as exc:
        shipped = ", ".join(sorted(p.stem for p in folder.glob("*.yaml")))
        raise error(f"cannot read {what} {path}: {exc.strerror} (shipped: {shipped})") from None
    except yaml.YAMLError as exc:
        raise error(f"{what} {path} is not valid YAML: {exc}") from None


def load(name_or_path: str | Path) -> Scenario:
    """A scenario by file path or by name (a file in sixton_orchestration/scenarios/)."""
    path, data = read_yaml(name_or_path, SCENARIO_DIR, "scenario", ScenarioError)
    return parse(data, path.stem, path)


def available() -> list[str]:
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))
