"""Robustness campaigns: many flights over sampled vehicles, environments, sensors and loops.

A campaign file (YAML, validated: a wrong key or distribution is an error naming it):

    name: robustness
    description: ...
    scenarios: [nominal_mpc]          # base scenarios (their set-points and disturbances)
    controllers: [mpc, pid]           # each run index is flown by every controller
    count: 1000                       # runs per controller
    seed: 1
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
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import scenario as scenarios

CAMPAIGN_DIR = Path(__file__).resolve().parents[1] / "campaigns"
TOP_KEYS = {"name", "description", "scenarios", "controllers", "count", "seed", "duration_s", "parameters"}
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

    def sample(self, index: int) -> dict:
        """Run ``index``'s parameters, from (seed, index) alone."""
        rng = np.random.default_rng(np.random.SeedSequence([self.seed, index]))
        out = {}
        for name in sorted(self.parameters):            # a fixed order: the same draws every time
            value = self.parameters[name].sample(rng, index)
            out[name] = round(value) if name in INTEGER_PARAMETERS else value
        out["scenario"] = self.scenarios[index % len(self.scenarios)].name
        return out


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
    return Campaign(name=str(data.get("name", name)), description=str(data.get("description", "")), scenarios=bases,
                    controllers=controllers, count=count, seed=seed,
                    parameters={k: _distribution(v, f"parameters.{k}") for k, v in params.items()},
                    duration_s=None if duration is None else scenarios._number(duration, "duration_s", 0.01))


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
    return sc


# --- one run, and the campaign on a local process pool --------------------------------------
def verdict(data) -> dict:
    """The flight's success and the figures it rests on: no ground contact after take-off, the
    soft tilt limit held within 0.02 rad, settled in the last 3 s (altitude within max(5 %,
    0.2 m) of its final set-point, yaw within 0.05 rad, roll and pitch rates below 0.05 rad/s).
    The same criteria as scripts/bench_envelope.py."""
    from sixton_core.angles import wrap_angle
    from sixton_tools.report import envelope_metrics, setpoint_at

    st = data.state
    env = envelope_metrics(data)
    tail = st.t >= st.t[-1] - 3.0
    h_sp, yaw_sp = setpoint_at(data, "altitude")[-1], setpoint_at(data, "yaw")[-1]
    yaw_error = np.abs(wrap_angle(st["yaw"][tail] - yaw_sp))
    settled = bool(np.all(np.abs(st["altitude"][tail] - h_sp) <= max(0.05 * abs(h_sp), 0.2))
                   and np.all(yaw_error <= 0.05) and np.all(np.abs(st["roll_rate"][tail]) < 0.05)
                   and np.all(np.abs(st["pitch_rate"][tail]) < 0.05))
    no_ground = env["ground_contacts"] == 0 and not math.isnan(env["lowest_altitude_after_takeoff_m"])
    tilt_held = env["tilt_beyond_limit_rad"] <= 0.02
    return {"success": bool(no_ground and tilt_held and settled), "no_ground_contact": bool(no_ground),
            "tilt_limit_held": bool(tilt_held), "settled": settled, **env}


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


def fly_run(campaign: Campaign, index: int, controller: str, vehicle=None, mode: str = "inprocess",
            run_timeout_s: float = 300.0, record_dir: Path | None = None) -> dict:
    """One run as a table row: every sampled parameter, the verdict and the metrics; a run that
    raises or overruns ``run_timeout_s`` of wall time is a row with its reason, never a lost run.
    ``record_dir``: keep the run's bag there (both modes write the recorder's bag format)."""
    import shutil
    import tempfile
    from dataclasses import asdict

    from sixton_sim.vehicle import VehicleParams, default_params_path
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
            nominal = vehicle or VehicleParams.from_yaml(default_params_path())
            law = inprocess.build_law(sc, nominal)
            data = inprocess.fly(sc, vehicle=perturbed_vehicle(nominal, params), law=law,
                                 deadline_s=time.monotonic() + run_timeout_s,
                                 bag_dir=record_dir / "bag" if record_dir else None)
        m = asdict(run_metrics(data, f"{campaign.name}_{index}_{controller}"))
        row.update(verdict(data))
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
    """One (campaign file, run index, controller, mode, timeout, record dir) task: a pool's or
    a Ray worker's unit of work; everything it needs is in the tuple."""
    path, index, controller, mode, run_timeout_s, record_dir = task
    return fly_run(load(path), index, controller, mode=mode, run_timeout_s=run_timeout_s,
                   record_dir=Path(record_dir) if record_dir else None)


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
    dds = any(t[3] == "dds" for t in tasks)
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
        dds = any(t[3] == "dds" for t in tasks)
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
                 run_timeout_s: float = 300.0, record: tuple[int, ...] = ()) -> Path:
    """Fly every (run index, controller) of the campaign not yet in ``out``'s table; rows are
    written as they come (a part file every 50 rows), so Ctrl-C keeps every finished run and
    ``resume`` skips them. ``record``: run indices whose bags are kept (out/bags/<index>_<ctl>).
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
    path = Path(source) if Path(source).suffix else CAMPAIGN_DIR / f"{source}.yaml"
    out.mkdir(parents=True, exist_ok=True)
    parts = out / "parts"
    if parts.exists() and not resume and any(parts.iterdir()):
        raise CampaignError(f"{out} already holds results: --resume to continue them, or another --out")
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

    tasks = [(str(path.resolve()), k, c, mode, float(run_timeout_s), record_dir(k, c))
             for k in range(n_runs) for c in campaign.controllers if (k, c) not in done]
    progress(f"[campaign] {campaign.name}: {n_runs} runs x {len(campaign.controllers)} controllers, "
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
    the most iterations of a step."""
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
    return out


def plot_summary(results: Path, out: Path) -> list[Path]:
    """Success rate against each sampled parameter (binned), one curve per controller."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pyarrow.parquet as pq

    t = pq.read_table(results).to_pydict()
    names = [k for k in PARAMETERS if k in t]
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
        ax.set_xlabel(f"{name} ({PARAMETERS[name]})", fontsize=7)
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
