"""Flying a campaign: one run as a table row (its verdict and metrics), the local and Ray
engines, and run_campaign, which writes the rows as they come."""
from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path

import numpy as np
from sixton_core import jsonio

from .spec import CAMPAIGN_DIR, Campaign, CampaignError, load, perturbed_vehicle, run_scenario, vehicle_scales
from .statistics import write_table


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


def _fly_dds(sc, params: dict, run_dir: Path, timeout_s: float):
    """The run through the full stack: the nodes as processes in a ROS domain of their own,
    lockstep, the simulator flying the perturbed vehicle; the recorded bag read back."""
    from sixton_tools.run_data import load_run, one_sample_per_step

    from ..runner import Orchestrator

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

    from .. import inprocess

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

    from .. import inprocess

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

    pythonpath = os.environ.get("PYTHONPATH", "")   # the install's (scripts/env.sh): this package's too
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


