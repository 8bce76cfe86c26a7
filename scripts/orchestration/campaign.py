"""Robustness campaigns: many flights over sampled vehicles, environments, sensors and loops.

A campaign file (YAML, validated: a wrong key or distribution is an error naming it):

    name: robustness
    description: ...
    scenarios: [nominal_mpc]          # base scenarios (their set-points and disturbances)
    controllers: [mpc, pid]           # each run index is flown by every controller
    count: 1000                       # runs per controller
    seed: 1                           # the runs a setting may be chosen on
    holdout_seed: 11                  # optional (required with a program): the runs it is judged on
    duration_s: 20.0                  # optional: overrides the scenarios' durations
    parameters:                       # what each run samples; every key below is optional
      vehicle.mass_scale:           {uniform: [0.8, 1.2]}
      vehicle.inertia_scale:        {uniform: [0.7, 1.3]}
      vehicle.thrust_scale:         {uniform: [0.9, 1.1]}
      vehicle.torque_scale:         {uniform: [0.9, 1.1]}
      vehicle.motor_lag_scale:      {uniform: [0.5, 2.0]}
      environment.wind_up_mps:      {uniform: [0.0, 5.0]}       # gust from 10 s to 20 s
      environment.battery_v:        {uniform: [11.0, 14.0]}     # from the start
      sensors.attitude_noise_rad:   {normal: {mean: 0.0, std: 0.002, min: 0.0, max: 0.01}}
      sensors.altitude_noise_m:     {choice: [0.0, 0.01]}
      loop.command_delay_steps:     {grid: [0, 1, 2, 3]}
      setpoint.tilt_rad:            {uniform: [0.1, 1.0]}       # roll = +tilt, pitch = -tilt
    mpc: {precision: float}           # optional: node parameters over the scenarios' mpc: / pid: blocks

    program: {...}                    # optional: each run flies a sampled set-point program (programs.py)

With a ``program:`` block (scripts/orchestration/programs.py: ProgramSettings is its schema; {}
takes every default) each run flies its own program of set-points, battery and gust instead of
the base scenario's set-points and disturbances (so the parameters environment.* and
setpoint.tilt_rad are refused beside it), and is judged by program_verdict instead of verdict.
"Choose on one seed, judge on another": ``seed`` is the set of runs a setting may be chosen on,
``holdout_seed`` another set drawn alike (Campaign.holdout; ``sixton_orchestrator.py campaign
NAME --holdout``) on which it is judged.

Distributions: uniform [lo, hi]; normal {mean, std, min, max} (truncated by rejection); choice
[...]; grid [...] (run index modulo the grid, so a sweep is exact). Run k's parameters come from
(seed, k) alone (numpy's SeedSequence), whatever else runs. The vehicle is perturbed in the
simulator only: the controllers keep the nominal model, as a controller on a real vehicle does.

Modes: ``inprocess`` (the nodes' objects in one process: scripts/orchestration/inprocess.py,
deterministic) and ``dds`` (the full stack as processes in a ROS domain of its own, lockstep; the
in-process path is this one without the transport: tests/test_inprocess.py). Engines: ``local``
(a process pool) and ``ray`` (a local Ray, or a cluster's address); the same campaign and seed
give the same table on both (tests/test_campaign.py).
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from sixton_core import jsonio

from . import programs
from . import scenario as scenarios

CAMPAIGN_DIR = Path(__file__).resolve().parents[1] / "campaigns"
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
    """A campaign by file path or by name (a file in scripts/campaigns/)."""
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


# --- one run, and the campaign on a local process pool --------------------------------------
def verdict(data) -> dict:
    """The flight's success and the figures it rests on: no ground contact after take-off, the
    soft tilt limit held within 0.02 rad, settled in the last 3 s (altitude within max(5 %,
    0.2 m) of its final set-point, yaw within 0.05 rad, roll and pitch rates below 0.05 rad/s).
    The same criteria as scripts/bench_envelope.py."""
    from sixton_tools.report import envelope_metrics

    env = envelope_metrics(data)
    settled = _settled(data)
    no_ground = env["ground_contacts"] == 0 and not math.isnan(env["lowest_altitude_after_takeoff_m"])
    tilt_held = env["tilt_beyond_limit_rad"] <= 0.02
    return {"success": bool(no_ground and tilt_held and settled), "no_ground_contact": bool(no_ground),
            "tilt_limit_held": bool(tilt_held), "settled": settled, **env}


def _settled(data, tail_s: float = 3.0) -> bool:
    """Settled in the last ``tail_s``: altitude within max(5 %, 0.2 m) of its final set-point, yaw
    within 0.05 rad of its own, roll and pitch rates below 0.05 rad/s."""
    from sixton_core.angles import wrap_angle
    from sixton_tools.report import setpoint_at

    st = data.state
    tail = st.t >= st.t[-1] - tail_s
    h_sp, yaw_sp = setpoint_at(data, "altitude")[-1], setpoint_at(data, "yaw")[-1]
    yaw_error = np.abs(wrap_angle(st["yaw"][tail] - yaw_sp))
    return bool(np.all(np.abs(st["altitude"][tail] - h_sp) <= max(0.05 * abs(h_sp), 0.2))
                and np.all(yaw_error <= 0.05) and np.all(np.abs(st["roll_rate"][tail]) < 0.05)
                and np.all(np.abs(st["pitch_rate"][tail]) < 0.05))


# a program's verdict: the altitude the shaped reference must ask for a ground contact to count [m]
# (the sensor's reading, 0.10 m on the ground), how long a tilt transient lasts [s], the tolerance
# on the soft tilt limit [rad]
ASKED_ALTITUDE_M = 0.5
TILT_TRANSIENT_S = 1.5
TILT_TOLERANCE_RAD = 0.02
AIRBORNE_M = 0.3        # envelope_metrics's take-off: the first altitude above it


def program_verdict(data, asked_m: float = ASKED_ALTITUDE_M, transient_s: float = TILT_TRANSIENT_S) -> dict:
    """A program flight's success and its criteria (each a column; a run fails on any):

    - no_ground_contact: after the take-off (the first altitude above 0.3 m, as envelope_metrics)
      no touchdown (the simulator's on_ground becoming true) at a step where the shaped reference
      the controller flew, ``data.reference["altitude"]``, asks ``asked_m`` (0.5 m sensor
      reading, 0.4 m above the ground) or more; a touchdown on a descent the reference takes
      below that is the program's own. A flight that never takes off fails it.
    - tilt_limit_held: max(|roll|, |pitch|) within pi/4 + 0.02 rad outside transients. A transient
      is from a roll or pitch set-point change, while the shaped roll or pitch reference moves,
      and ``transient_s`` (1.5 s) past the last such step: a step of the set-point may overshoot
      the limit on its way, a held tilt may not.
    - settled: in the last 3 s, as verdict (the program's final hold is level and 4 s or longer).

    Also ground_contacts_asked (those touchdowns) and tilt_beyond_limit_steady_rad (the largest
    excess over pi/4 outside transients, 0 if none), beside envelope_metrics's figures."""
    from sixton_tools.report import TILT_LIMIT_RAD, envelope_metrics, setpoint_at

    st = data.state
    env = envelope_metrics(data)
    t = st.t
    reference = _on_state_times(data.reference, t)
    airborne = np.where(st["altitude"] > AIRBORNE_M)[0]
    if len(airborne):
        after = airborne[0]
        on_ground = np.asarray(st.values.get("on_ground", np.zeros(len(t))), dtype=bool)[after:]
        touchdown = on_ground & ~np.r_[False, on_ground[:-1]]
        contacts = int(np.sum(touchdown & (reference("altitude")[after:] >= asked_m)))
    else:
        contacts = 0
    no_ground = bool(len(airborne)) and contacts == 0
    changed = np.r_[False, (np.diff(setpoint_at(data, "roll")) != 0) | (np.diff(setpoint_at(data, "pitch")) != 0)]
    moving = (np.abs(reference("roll_rate")) > 1e-9) | (np.abs(reference("pitch_rate")) > 1e-9)
    last = np.maximum.accumulate(np.where(changed | moving, t, -np.inf))
    steady = t - last >= transient_s
    tilt = np.maximum(np.abs(st["roll"]), np.abs(st["pitch"]))
    excess = float(max(0.0, tilt[steady].max() - TILT_LIMIT_RAD)) if steady.any() else 0.0
    tilt_held = excess <= TILT_TOLERANCE_RAD
    settled = _settled(data)
    return {"success": bool(no_ground and tilt_held and settled), "no_ground_contact": no_ground,
            "tilt_limit_held": bool(tilt_held), "settled": settled, "ground_contacts_asked": contacts,
            "tilt_beyond_limit_steady_rad": excess, **env}


def _on_state_times(series, t: np.ndarray):
    """A function of a key: ``series``'s values at the state times ``t`` (the last sample at or
    before each; a recorded reference has its own stamps, the in-process one the state's)."""
    index = np.maximum(np.searchsorted(series.t, t + 1e-9, side="right") - 1, 0)
    return lambda key: np.asarray(series[key])[index]


MODES = ("inprocess", "dds")
ENGINES = ("local", "ray")
# the only columns that differ between two runs of one campaign: what the wall clock measured
TIMING_COLUMNS = ("wall_time_s", "solve_time_p99_us")


def _fly_dds(sc, params: dict, run_dir: Path, timeout_s: float):
    """The run through the full stack: the nodes as processes in a ROS domain of their own,
    lockstep, the simulator flying the perturbed vehicle; the recorded bag read back."""
    from sixton_tools.run_data import load_run, one_sample_per_step

    from .runner import Orchestrator

    sc.mode = "lockstep"
    # the orchestrator's own budget, as a multiple of the flight (it adds 60 s of bring-up)
    factor = max(0.1, (timeout_s - 60.0) / max(sc.duration_s, 1e-3))
    result = Orchestrator(sc, run_dir, respawn_controller=False, timeout_factor=factor, progress=lambda _: None,
                          sim_params=vehicle_scales(params)).run()
    return one_sample_per_step(load_run(result.bag_dir))


_LAWS: dict = {}   # this process's laws per configuration (_cached_law)


def _cached_law(sc):
    """(nominal vehicle, the scenario's control law) built once per configuration in this
    process and reset for each flight: a law's build (condensing, observer design, GPAD's
    certificate) otherwise costs about as much as its flight, and a reset law flies
    bit-identically to a new one (tests/test_campaign.py)."""
    import json

    from sixton_core.vehicle import VehicleParams, default_params_path

    from . import inprocess

    key = (sc.controller, json.dumps(inprocess.controller_parameters(sc), sort_keys=True, default=list))
    if key not in _LAWS:
        nominal = VehicleParams.from_yaml(default_params_path())
        _LAWS[key] = (nominal, inprocess.build_law(sc, nominal))
    nominal, law = _LAWS[key]
    law.reset()
    return nominal, law


def fly_run(campaign: Campaign, index: int, controller: str, vehicle=None, mode: str = "inprocess",
            run_timeout_s: float = 300.0, record_dir: Path | None = None) -> dict:
    """One run as a table row: every sampled parameter, the verdict and the metrics; a run that
    raises or overruns ``run_timeout_s`` of wall time is a row with its reason, never a lost run.
    ``record_dir``: keep the run's bag there (both modes write the recorder's bag format)."""
    import shutil
    import tempfile
    from dataclasses import asdict

    from sixton_tools.report import run_metrics

    from . import inprocess

    params = campaign.sample(index)
    row = {"run_index": index, "controller": controller, **params}
    started = time.perf_counter()
    scratch = None
    try:
        sc = run_scenario(campaign, params, controller, index)
        if mode == "dds":
            scratch = None if record_dir else Path(tempfile.mkdtemp(prefix=f"sixton_campaign_{index}_"))
            data = _fly_dds(sc, params, record_dir or scratch, run_timeout_s)
        else:
            if vehicle is None:
                nominal, law = _cached_law(sc)
            else:
                nominal, law = vehicle, inprocess.build_law(sc, vehicle)
            data = inprocess.fly(sc, vehicle=perturbed_vehicle(nominal, params), law=law,
                                 deadline_s=time.monotonic() + run_timeout_s,
                                 bag_dir=record_dir / "bag" if record_dir else None)
        m = asdict(run_metrics(data, f"{campaign.name}_{index}_{controller}"))
        row.update(program_verdict(data) if campaign.program is not None else verdict(data))
        for ch, c in m["channels"].items():
            for key in ("overshoot_pct", "settling_time_s", "iae"):
                row[f"{ch}_{key}"] = float(c[key])
        for key in ("iterations_p50", "iterations_p99", "iterations_max", "solve_time_p99_us", "failsafe_steps"):
            row[key] = float(m[key])
        row["error"] = ""
    except Exception as exc:   # recorded with its reason; the campaign goes on
        row.update({"success": False, "error": f"{type(exc).__name__}: {exc}"[:2000]})
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)
    row["wall_time_s"] = time.perf_counter() - started
    return row


def _fly_task(task):
    """One (campaign file, seed field, run index, controller, mode, timeout, record dir) task: a
    pool's or a Ray worker's unit of work; everything it needs is in the tuple."""
    path, flown, index, controller, mode, run_timeout_s, record_dir = task
    campaign = load(path)
    return fly_run(campaign.holdout() if flown == "holdout_seed" else campaign, index, controller, mode=mode,
                   run_timeout_s=run_timeout_s, record_dir=Path(record_dir) if record_dir else None)


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate."""
    if n == 0:
        return (math.nan, math.nan)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


# Ray: what one task really uses. An in-process flight is one busy core; a dds flight is four
# node processes (simulator, controller, shaper, recorder) that share about two cores in lockstep.
RAY_CPUS_PER_RUN = {"inprocess": 1, "dds": 2}


def _local_results(tasks, workers: int):
    """The local engine: a process pool; rows as they finish."""
    import multiprocessing

    # spawn, not fork: a process that has DDS threads (rclpy) forks children that can deadlock
    # (seen: a test suite's campaign hung after an rclpy test in the same process); dds runs get
    # a fresh worker each (maxtasksperchild=1): no ROS state leaks from one run to the next
    ctx = multiprocessing.get_context("spawn")
    dds = any(t[4] == "dds" for t in tasks)
    with ctx.Pool(workers, maxtasksperchild=1 if dds else None) as pool:
        yield from pool.imap_unordered(_fly_task, tasks)


def _ray_results(tasks, workers: int, address: str | None):
    """The ray engine: one Ray task per run. ``address`` None starts a local Ray with ``workers``
    CPUs (``ray.init()``); else it joins that cluster (``ray start --head`` prints the address;
    every node needs this repository at the same path, set up with scripts/setup.sh)."""
    import ray

    scripts_dir = str(Path(__file__).resolve().parents[1])
    pythonpath = os.pathsep.join(p for p in (scripts_dir, os.environ.get("PYTHONPATH", "")) if p)
    init = {"address": address} if address else {"num_cpus": workers, "include_dashboard": False}
    ray.init(**init, log_to_driver=False, configure_logging=False,
             runtime_env={"env_vars": {"PYTHONPATH": pythonpath}})
    try:
        dds = any(t[4] == "dds" for t in tasks)
        # a dds run leaves a process that has had rclpy and DDS threads: recycle it (max_calls=1)
        remote = ray.remote(num_cpus=RAY_CPUS_PER_RUN["dds" if dds else "inprocess"], max_calls=1 if dds else 0,
                            max_retries=0)(_fly_task)
        pending = [remote.remote(t) for t in tasks]
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            yield ray.get(ready[0])
    finally:
        ray.shutdown()


def run_campaign(source: str | Path, out: Path, workers: int = 2, resume: bool = False, count: int | None = None,
                 progress=print, engine: str = "local", mode: str = "inprocess", address: str | None = None,
                 run_timeout_s: float = 300.0, record: tuple[int, ...] = (), holdout: bool = False) -> Path:
    """Fly every (run index, controller) of the campaign not yet in ``out``'s table; rows are
    written as they come (a part file every 50 rows), so Ctrl-C keeps every finished run and
    ``resume`` skips them. ``record``: run indices whose bags are kept (out/bags/<index>_<ctl>).
    ``holdout``: fly the campaign's holdout_seed instead of its seed; out/flown.json says which
    was flown (a resume of the other one is refused).
    Returns the Parquet table's path: one row per run, sorted by (run_index, controller), the same
    on every engine for the same campaign and seed (but for TIMING_COLUMNS)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    if engine not in ENGINES:
        raise CampaignError(f"engine: expected one of {', '.join(ENGINES)}, got {engine!r}")
    if mode not in MODES:
        raise CampaignError(f"mode: expected one of {', '.join(MODES)}, got {mode!r}")
    if workers < 1 or run_timeout_s <= 0:
        raise CampaignError("workers must be >= 1 and the run timeout > 0 s")
    campaign = load(source)
    if holdout:
        campaign = campaign.holdout()
    path = Path(source) if Path(source).suffix else CAMPAIGN_DIR / f"{source}.yaml"
    out.mkdir(parents=True, exist_ok=True)
    parts = out / "parts"
    if parts.exists() and not resume and any(parts.iterdir()):
        raise CampaignError(f"{out} already holds results: --resume to continue them, or another --out")
    flown = {"campaign": campaign.name, "flown": campaign.flown, "seed": campaign.seed}
    marker = out / "flown.json"
    if resume and marker.is_file() and json.loads(marker.read_text()) != flown:
        raise CampaignError(f"{out} holds the runs of {json.loads(marker.read_text())}, not of {flown}: "
                            "another --out for these")
    marker.write_text(jsonio.dumps(flown))
    parts.mkdir(exist_ok=True)
    done = set()
    for part in sorted(parts.glob("*.parquet")):
        t = pq.read_table(part, columns=["run_index", "controller"]).to_pydict()
        done |= set(zip(t["run_index"], t["controller"], strict=True))
    n_runs = count or campaign.count
    if any(not 0 <= k < n_runs for k in record):
        raise CampaignError(f"record: run indices must lie in 0..{n_runs - 1}, got {list(record)}")

    def record_dir(k, c):
        return str(out / "bags" / f"{k:05d}_{c}") if k in record else ""

    tasks = [(str(path.resolve()), campaign.flown, k, c, mode, float(run_timeout_s), record_dir(k, c))
             for k in range(n_runs) for c in campaign.controllers if (k, c) not in done]
    progress(f"[campaign] {campaign.name} ({campaign.flown} {campaign.seed}): {n_runs} runs x "
             f"{len(campaign.controllers)} controllers, "
             f"{len(done)} done, {len(tasks)} to fly ({mode}) on {engine} with {workers} workers")
    buffer, written, started = [], len(list(parts.glob("*.parquet"))), time.monotonic()

    def flush():
        nonlocal buffer, written
        if buffer:
            # every row with every column (a failed run's row has no metrics; the schema is not
            # to be taken from whichever row came first)
            keys = list(dict.fromkeys(k for r in buffer for k in r))
            pq.write_table(pa.Table.from_pylist([{k: r.get(k) for k in keys} for r in buffer]),
                           parts / f"part-{written:05d}.parquet")
            written += 1
            buffer = []

    results = _ray_results(tasks, workers, address) if engine == "ray" else _local_results(tasks, workers)
    failed = 0
    try:
        for i, row in enumerate(results, 1):
            buffer.append(row)
            failed += bool(row["error"])
            if len(buffer) >= 50:
                flush()
            elapsed = time.monotonic() - started
            eta = elapsed / i * (len(tasks) - i)
            if i == len(tasks) or i % max(1, len(tasks) // 100) == 0:
                progress(f"[campaign] {i}/{len(tasks)} flights ({100 * i / len(tasks):.0f} %), {elapsed:.0f} s, "
                         f"ETA {eta:.0f} s" + (f", {failed} with errors" if failed else ""))
    finally:
        flush()
        results.close()
    return write_table(parts, out / "results.parquet")


def table_bytes(results: Path, drop: tuple[str, ...] = TIMING_COLUMNS) -> bytes:
    """The table without ``drop``, as Arrow IPC bytes: two tables are bit-identical (NaN and
    all) when these are equal."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pq.read_table(results)
    table = table.drop([c for c in drop if c in table.column_names]).replace_schema_metadata(None)
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, table.schema) as writer:
        writer.write_table(table)
    return sink.getvalue().to_pybytes()


def write_table(parts: Path, result: Path) -> Path:
    """The part files as one table, rows sorted by (run_index, controller), columns in a fixed
    order (the sampled parameters, then the metrics by name)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = [r for part in sorted(parts.glob("*.parquet")) for r in pq.read_table(part).to_pylist()]
    rows.sort(key=lambda r: (r["run_index"], r["controller"]))
    head = ["run_index", "controller", "scenario"]
    names = sorted({k for r in rows for k in r} - set(head))
    table = pa.Table.from_pylist([{k: r.get(k) for k in head + names} for r in rows])
    pq.write_table(table, result)
    return result


def summarise(results: Path) -> dict:
    """Per controller: runs, successes, the rate with its 95 % Wilson interval, failed runs, and
    the solver's worst step: the runs with a step that iterated (GPAD past its exact finish) and
    the most iterations of a step. (A run that raised counts in ``runs`` as a failure here and in
    ``crashed_runs``.) A program campaign's table adds ``maneuvers`` (maneuver_figures)."""
    import pyarrow.parquet as pq

    t = pq.read_table(results).to_pydict()
    out = {}
    for controller in sorted(set(t["controller"])):
        rows = [i for i, c in enumerate(t["controller"]) if c == controller]
        ok = sum(bool(t["success"][i]) for i in rows)
        lo, hi = wilson_interval(ok, len(rows))
        errors = sum(1 for i in rows if t["error"][i])
        flown = [i for i in rows if t.get("iterations_max") and not t["error"][i]]
        its = [float(t["iterations_max"][i]) for i in flown]
        out[controller] = {"runs": len(rows), "successes": ok, "success_rate": ok / len(rows),
                           "wilson95": [lo, hi], "crashed_runs": errors,
                           "iterating_runs": sum(1 for v in its if v > 0),
                           "iterating_successful_runs": sum(1 for i in flown
                                                            if t["iterations_max"][i] > 0 and t["success"][i]),
                           "iterations_max": max(its) if its else 0.0}
        if "program.events" in t:
            out[controller]["maneuvers"] = maneuver_figures(t, rows)
    return out


YAW_TRAVEL_MIN_SHORTEST_RAD = 0.5     # runs whose set-points ask less yaw than this: no travel ratio
YAW_TRAVEL_WITHIN = 0.05              # "the short way": travel within 5 % of the shortest path


def maneuver_figures(t: dict, rows: list[int]) -> dict:
    """A program campaign's figures over ``rows`` of table ``t`` (columns as lists): runs that
    raised are ``errors``, apart; every other figure is over the flown runs (those that did not
    raise): success with its 95 % Wilson interval, failures per criterion of program_verdict (a
    run can fail on several), the median IAE per channel against the set-points [rad s, m s]
    (run_metrics: yaw's error wrapped), hard-limit steps, and the yaw travel against the
    shortest path (the columns yaw_travel_rad and yaw_shortest_rad when the table has them, None
    when not): over the runs whose shortest path exceeds 0.5 rad, the median of travelled /
    shortest and the share within 5 % of it."""
    flown = [i for i in rows if not t["error"][i]]

    def column(name):
        return [t[name][i] for i in flown] if name in t else []

    def median(values):
        values = [float(v) for v in values if v is not None and math.isfinite(float(v))]
        return float(np.median(values)) if values else None

    ok = sum(bool(v) for v in column("success"))
    lo, hi = wilson_interval(ok, len(flown))
    failures = {name: sum(1 for v in column(key) if v is not None and not v)
                for name, key in (("ground_contact", "no_ground_contact"), ("tilt_limit_exceeded", "tilt_limit_held"),
                                  ("not_settled", "settled"))}
    hard = [float(v) for v in column("hard_limit_steps") if v is not None]
    yaw = None
    if "yaw_travel_rad" in t and "yaw_shortest_rad" in t:
        def travel(only_seam: bool) -> dict:
            # the seam programs: runs whose yaw set-points cross +-pi the short way (program.seam_crossings)
            seam = column("program.seam_crossings") or [0] * len(flown)
            ratios = [float(a) / float(b) for a, b, n in zip(column("yaw_travel_rad"), column("yaw_shortest_rad"),
                                                              seam, strict=True)
                      if a is not None and b is not None and float(b) > YAW_TRAVEL_MIN_SHORTEST_RAD
                      and (not only_seam or (n or 0) > 0)]
            return {"runs": len(ratios), "ratio_median": median(ratios),
                    "within_5pct_share": (sum(r <= 1 + YAW_TRAVEL_WITHIN for r in ratios) / len(ratios))
                    if ratios else None}
        yaw = {**travel(False), "seam": travel(True)}
    return {"flown_runs": len(flown), "errors": len(rows) - len(flown), "successes": ok,
            "success_rate": ok / len(flown) if flown else None, "wilson95": [lo, hi], "failures": failures,
            "median_iae": {ch: median(column(f"{ch}_iae")) for ch in ("roll", "pitch", "yaw", "altitude")},
            "hard_limit_steps_median": median(hard),
            "runs_with_hard_limit_steps": sum(1 for v in hard if v > 0), "yaw_travel": yaw}


def maneuver_words(m: dict) -> str:
    """maneuver_figures in one line (the command line's summary)."""
    def num(v, fmt="{:.2f}", scale=1.0):
        return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(scale * v)

    lo, hi = m["wilson95"]
    f, yaw = m["failures"], m["yaw_travel"]
    return (f"{m['successes']}/{m['flown_runs']} flown runs = {num(m['success_rate'], '{:.1f}', 100)} % "
            f"[{num(lo, '{:.1f}', 100)}, {num(hi, '{:.1f}', 100)}] ({m['errors']} raised, apart); "
            f"ground contact {f['ground_contact']}, tilt {f['tilt_limit_exceeded']}, not settled {f['not_settled']}; "
            "median IAE " + " ".join(f"{ch} {num(v)}" for ch, v in m["median_iae"].items())
            + f"; hard-limit steps median {num(m['hard_limit_steps_median'], '{:.0f}')}; yaw travel / shortest "
            + ("- (no yaw_travel_rad column)" if yaw is None else
               f"median {num(yaw['ratio_median'])}, within 5 % {num(yaw['within_5pct_share'], '{:.0f}', 100)} % "
               f"of {yaw['runs']} runs (seam programs: median {num(yaw['seam']['ratio_median'])} of "
               f"{yaw['seam']['runs']})"))


def summary_document(campaign: Campaign, results: Path) -> dict:
    """summary.json: which seed was flown (``flown``: seed or holdout_seed) and its value, and
    the per-controller summary (summarise)."""
    return jsonio.finite_json({"campaign": campaign.name, "flown": campaign.flown, "seed": campaign.seed,
                               "controllers": summarise(results)})


def plot_summary(results: Path, out: Path) -> list[Path]:
    """Success rate against each sampled parameter (binned), one curve per controller."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pyarrow.parquet as pq

    t = pq.read_table(results).to_pydict()
    described = {**PARAMETERS, **programs.PROGRAM_COLUMNS}
    names = [k for k in PARAMETERS if k in t] + [k for k in programs.PROGRAM_COLUMNS if k in t and len(set(t[k])) > 1]
    if not names:
        return []
    cols = min(3, len(names))
    rows = math.ceil(len(names) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.6 * rows), squeeze=False)
    for ax, name in zip(axes.ravel(), names, strict=False):
        values = np.array(t[name], dtype=float)
        edges = np.unique(np.quantile(values, np.linspace(0, 1, 9)))
        for controller in sorted(set(t["controller"])):
            sel = np.array([c == controller for c in t["controller"]])
            ok = np.array(t["success"], dtype=bool)[sel]
            v = values[sel]
            if len(np.unique(values)) <= 10:   # a few distinct values (choice, grid): one point each
                xs = np.unique(v)
                rate = [ok[v == x].mean() for x in xs]
            else:
                idx = np.clip(np.digitize(v, edges[1:-1]), 0, len(edges) - 2)
                xs = (edges[:-1] + edges[1:]) / 2
                rate = [ok[idx == b].mean() if np.any(idx == b) else np.nan for b in range(len(xs))]
            ax.plot(xs, rate, "o-", label=controller)
        ax.set_xlabel(f"{name} ({described[name]})", fontsize=7)
        ax.set_ylabel("success rate")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes.ravel()[len(names):]:
        ax.axis("off")
    fig.tight_layout()
    path = out / "success_by_parameter.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return [path]
