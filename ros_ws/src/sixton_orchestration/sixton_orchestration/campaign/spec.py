"""A campaign's specification: the file's schema and parsing, the sampled parameters of run k
from (seed, k) alone, and the scenario and vehicle each run flies (no flying here)."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from ament_index_python.packages import get_package_share_directory

from .. import programs
from .. import scenario as scenarios

# the shipped campaigns: installed with the package (setup.py), edited in its source campaigns/
CAMPAIGN_DIR = Path(get_package_share_directory("sixton_orchestration")) / "campaigns"
TOP_KEYS = {"name", "description", "scenarios", "controllers", "count", "seed", "holdout_seed", "duration_s",
            "parameters", "program", "mpc", "pid"}
PARAMETERS = {
    "vehicle.mass_scale": "mass times this [-]",
    "vehicle.inertia_scale": "every inertia times this [-]",
    "vehicle.thrust_scale": "every rotor's thrust coefficient times this [-]",
    "vehicle.torque_scale": "every rotor's drag-torque coefficient times this [-]",
    "vehicle.motor_lag_scale": "the motors' time constant times this [-]",
    "environment.wind_up_mps": "upward gust reaching this between 10 s and 20 s [m/s]",
    "environment.battery_v": "battery voltage from the start [V]",
    "sensors.attitude_noise_rad": "std of the attitude noise [rad]",
    "sensors.altitude_noise_m": "std of the altitude noise [m]",
    "loop.command_delay_steps": "command delay [periods]",
    "setpoint.tilt_rad": "roll set-point +tilt, pitch -tilt [rad]",
}
INTEGER_PARAMETERS = {"loop.command_delay_steps"}
# what a program sets itself: refused beside a program: block
PROGRAM_OWNS = ("environment.wind_up_mps", "environment.battery_v", "setpoint.tilt_rad")
SEED_FIELDS = ("seed", "holdout_seed")


class CampaignError(ValueError):
    """A campaign file is unreadable or has a wrong, missing or unknown field."""


@dataclass(frozen=True)
class Distribution:
    kind: str
    args: tuple

    def sample(self, rng: np.random.Generator, index: int):
        if self.kind == "uniform":
            return float(rng.uniform(*self.args))
        if self.kind == "normal":
            mean, std, lo, hi = self.args
            for _ in range(10000):
                v = float(rng.normal(mean, std))
                if lo <= v <= hi:
                    return v
            raise CampaignError(f"normal({mean}, {std}) truncated to [{lo}, {hi}]: no sample in 10000 draws")
        if self.kind == "choice":
            return self.args[int(rng.integers(len(self.args)))]
        return self.args[index % len(self.args)]   # grid


def _distribution(value, where: str) -> Distribution:
    if not isinstance(value, dict) or len(value) != 1:
        raise CampaignError(f"{where}: expected one of {{uniform: [lo, hi]}}, {{normal: {{mean, std, min, max}}}}, "
                            f"{{choice: [...]}}, {{grid: [...]}}; got {value!r}")
    (kind, args), = value.items()
    def number(v, w):
        return scenarios._number(v, w)

    if kind == "uniform":
        if not (isinstance(args, list) and len(args) == 2):
            raise CampaignError(f"{where}.uniform: expected [lo, hi], got {args!r}")
        lo, hi = number(args[0], f"{where}.uniform[0]"), number(args[1], f"{where}.uniform[1]")
        if not lo <= hi:
            raise CampaignError(f"{where}.uniform: need lo <= hi, got {args!r}")
        return Distribution("uniform", (lo, hi))
    if kind == "normal":
        if not isinstance(args, dict) or set(args) - {"mean", "std", "min", "max"} or not {"mean", "std"} <= set(args):
            raise CampaignError(f"{where}.normal: expected {{mean, std, min, max}} (min, max optional), got {args!r}")
        mean, std = number(args["mean"], f"{where}.normal.mean"), number(args["std"], f"{where}.normal.std")
        lo = number(args.get("min", mean - 10 * std), f"{where}.normal.min")
        hi = number(args.get("max", mean + 10 * std), f"{where}.normal.max")
        if std < 0 or not lo <= mean <= hi:
            raise CampaignError(f"{where}.normal: need std >= 0 and min <= mean <= max, got {args!r}")
        return Distribution("normal", (mean, std, lo, hi))
    if kind in ("choice", "grid"):
        if not isinstance(args, list) or not args:
            raise CampaignError(f"{where}.{kind}: expected a non-empty list, got {args!r}")
        return Distribution(kind, tuple(number(v, f"{where}.{kind}[{i}]") for i, v in enumerate(args)))
    raise CampaignError(f"{where}: unknown distribution {kind!r}; allowed: uniform, normal, choice, grid")


@dataclass
class Campaign:
    name: str
    description: str
    scenarios: list[scenarios.Scenario]
    controllers: list[str]
    count: int
    seed: int
    parameters: dict[str, Distribution]
    duration_s: float | None = None
    holdout_seed: int | None = None
    program: programs.ProgramSettings | None = None
    # each controller's node parameters over its scenarios' blocks, as a scenario's mpc: / pid:
    controller_blocks: dict = dataclasses.field(default_factory=dict)
    flown: str = "seed"                 # which of SEED_FIELDS ``seed`` is: what these runs are for

    def sample(self, index: int) -> dict:
        """Run ``index``'s parameters (and its program's columns), from (seed, index) alone."""
        rng = np.random.default_rng(np.random.SeedSequence([self.seed, index]))
        out = {}
        for name in sorted(self.parameters):            # a fixed order: the same draws every time
            value = self.parameters[name].sample(rng, index)
            out[name] = round(value) if name in INTEGER_PARAMETERS else value
        out["scenario"] = self.scenarios[index % len(self.scenarios)].name
        if self.program is not None:
            out.update(self.program_of(index).columns())
        return out

    def program_of(self, index: int) -> programs.Program:
        """Run ``index``'s set-point program, from (seed, index) alone (a stream of its own: the
        parameters' draws are those of a campaign without a program)."""
        if self.program is None:
            raise CampaignError(f"campaign {self.name} has no program: block")
        base = self.scenarios[index % len(self.scenarios)]
        rng = np.random.default_rng(np.random.SeedSequence([self.seed, index, 2]))
        return programs.generate(rng, self.program, self.duration_s or base.duration_s, ground_reading_m())

    def holdout(self) -> Campaign:
        """The same campaign on its held-out seed: other runs, drawn alike, to judge on."""
        if self.holdout_seed is None:
            raise CampaignError(f"holdout_seed: campaign {self.name} has none (add holdout_seed: N to its file)")
        return dataclasses.replace(self, seed=self.holdout_seed, flown="holdout_seed")

    def out_name(self) -> str:
        """The results directory's default name: campaign_<name>, or campaign_<name>_holdout."""
        return f"campaign_{self.name}" + ("_holdout" if self.flown == "holdout_seed" else "")


def ground_reading_m() -> float:
    """The altitude the sensor reads on the ground [m] (the nominal vehicle file's
    sensors.altitude_offset_m): where a program's altitudes count from."""
    global _GROUND_M
    if _GROUND_M is None:
        from sixton_core.vehicle import VehicleParams, default_params_path

        _GROUND_M = float(VehicleParams.from_yaml(default_params_path()).altitude_offset_m)
    return _GROUND_M


_GROUND_M = None


def parse(data, name: str) -> Campaign:
    data = scenarios._mapping(data, "campaign", TOP_KEYS)
    for key in ("scenarios", "controllers", "count", "seed"):
        if key not in data:
            raise CampaignError(f"campaign: missing required key '{key}'")
    if not isinstance(data["scenarios"], list) or not data["scenarios"]:
        raise CampaignError("scenarios: expected a non-empty list of scenario names")
    try:
        bases = [scenarios.load(s) for s in data["scenarios"]]
    except scenarios.ScenarioError as exc:
        raise CampaignError(f"scenarios: {exc}") from None
    controllers = data["controllers"]
    if not isinstance(controllers, list) or not controllers or any(c not in ("mpc", "pid") for c in controllers):
        raise CampaignError(f"controllers: expected a list of mpc and/or pid, got {controllers!r}")
    count, seed = data["count"], data["seed"]
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise CampaignError(f"count: expected an int >= 1, got {count!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise CampaignError(f"seed: expected an int >= 0, got {seed!r}")
    params = scenarios._mapping(data.get("parameters"), "parameters", set(PARAMETERS))
    duration = data.get("duration_s")
    duration = None if duration is None else scenarios._number(duration, "duration_s", 0.01)
    program = None
    if "program" in data:
        try:
            program = programs.parse_settings(data["program"] or {})
            for base in bases:
                programs.check_duration(program, duration or base.duration_s,
                                        "duration_s" if duration else f"scenarios: {base.name}'s duration_s")
        except programs.ProgramError as exc:
            raise CampaignError(str(exc)) from None
        clash = sorted(set(params) & set(PROGRAM_OWNS))
        if clash:
            raise CampaignError(f"parameters: {clash} beside a program: block (the program sets the battery, the "
                                "gust and the set-points itself)")
    holdout = data.get("holdout_seed")
    if holdout is None and program is not None:
        raise CampaignError("holdout_seed: required for a campaign with a program: block (choose on seed, judge "
                            "on holdout_seed)")
    if holdout is not None and (isinstance(holdout, bool) or not isinstance(holdout, int) or holdout < 0):
        raise CampaignError(f"holdout_seed: expected an int >= 0, got {holdout!r}")
    if holdout is not None and holdout == seed:
        raise CampaignError(f"holdout_seed: must differ from seed ({seed}): the held-out runs are other runs")
    blocks = {}
    for controller in ("mpc", "pid"):
        block = data.get(controller)
        if block is None:
            continue
        if not isinstance(block, dict):
            raise CampaignError(f"{controller}: expected a mapping of {controller}_node parameters, got {block!r}")
        try:
            scenarios.check_controller_block(controller, block, controller)
        except scenarios.ScenarioError as exc:
            raise CampaignError(str(exc)) from None
        blocks[controller] = dict(block)
    return Campaign(name=str(data.get("name", name)), description=str(data.get("description", "")), scenarios=bases,
                    controllers=controllers, count=count, seed=seed,
                    parameters={k: _distribution(v, f"parameters.{k}") for k, v in params.items()},
                    duration_s=duration, holdout_seed=holdout, program=program, controller_blocks=blocks)


def load(name_or_path: str | Path) -> Campaign:
    """A campaign by file path or by name (a file in sixton_orchestration/campaigns/)."""
    path, data = scenarios.read_yaml(name_or_path, CAMPAIGN_DIR, "campaign", CampaignError)
    try:
        return parse(data, path.stem)
    except scenarios.ScenarioError as exc:
        raise CampaignError(str(exc)) from None


def vehicle_scales(params: dict) -> dict:
    """The run's perturbation factors, as the simulator's parameters name them
    (sixton_sim.settings.PERTURBATIONS: vehicle.mass_scale -> mass_scale)."""
    from sixton_sim.settings import PERTURBATIONS

    return {name: float(params.get(f"vehicle.{name}", 1.0)) for name in PERTURBATIONS}


def perturbed_vehicle(vehicle, params: dict):
    """The simulator's vehicle for one run (the controllers keep the nominal one)."""
    return vehicle.perturbed(**vehicle_scales(params))


def run_scenario(campaign: Campaign, params: dict, controller: str, index: int) -> scenarios.Scenario:
    """The base scenario with the run's environment, sensors, loop and set-point applied."""
    base = next(s for s in campaign.scenarios if s.name == params["scenario"])
    sc = dataclasses.replace(base.with_overrides(controller=controller))
    if controller in campaign.controller_blocks:
        setattr(sc, controller, {**getattr(sc, controller), **campaign.controller_blocks[controller]})
    if campaign.duration_s is not None:
        sc.duration_s = campaign.duration_s
    if "environment.wind_up_mps" in params:
        sc.wind_up = [[0.0, 0.0], [10.0, 0.0], [20.0, float(params["environment.wind_up_mps"])]]
    if "environment.battery_v" in params:
        sc.battery = [[0.0, float(params["environment.battery_v"])]]
    sc.attitude_noise_rad = float(params.get("sensors.attitude_noise_rad", sc.attitude_noise_rad))
    sc.altitude_noise_m = float(params.get("sensors.altitude_noise_m", sc.altitude_noise_m))
    sc.command_delay_steps = int(params.get("loop.command_delay_steps", sc.command_delay_steps))
    # 31 bits: the simulator node's noise_seed range (a ROS integer parameter, [0, 2**31 - 1])
    sc.noise_seed = int(np.random.SeedSequence([campaign.seed, index, 1]).generate_state(1)[0]) & 0x7FFFFFFF
    if "setpoint.tilt_rad" in params:
        tilt = float(params["setpoint.tilt_rad"])
        sc.setpoints = [{**sp, "roll": tilt, "pitch": -tilt} for sp in sc.setpoints]
    if campaign.program is not None:
        program = campaign.program_of(index)
        sc.setpoints = [dict(sp) for sp in program.setpoints]
        sc.battery = [list(p) for p in program.battery]
        sc.wind_up = [list(p) for p in program.wind_up]
    return sc


