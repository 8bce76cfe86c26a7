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

With a ``program:`` block (sixton_orchestration/programs.py: ProgramSettings is its schema; {}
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

Modes: ``inprocess`` (the nodes' objects in one process: sixton_orchestration/inprocess.py,
deterministic) and ``dds`` (the full stack as processes in a ROS domain of its own, lockstep; the
in-process path is this one without the transport: tests/test_inprocess.py). Engines: ``local``
(a process pool) and ``ray`` (a local Ray, or a cluster's address); the same campaign and seed
give the same table on both (tests/test_campaign.py).
"""
from __future__ import annotations

from .flight import (
    _LAWS,
    AIRBORNE_M,
    ASKED_ALTITUDE_M,
    ENGINES,
    MODES,
    RAY_CPUS_PER_RUN,
    TILT_TOLERANCE_RAD,
    TILT_TRANSIENT_S,
    fly_run,
    program_verdict,
    run_campaign,
    verdict,
)
from .spec import (
    CAMPAIGN_DIR,
    INTEGER_PARAMETERS,
    PARAMETERS,
    PROGRAM_OWNS,
    SEED_FIELDS,
    TOP_KEYS,
    Campaign,
    CampaignError,
    Distribution,
    ground_reading_m,
    load,
    parse,
    perturbed_vehicle,
    run_scenario,
    vehicle_scales,
)
from .statistics import (
    TIMING_COLUMNS,
    YAW_TRAVEL_MIN_SHORTEST_RAD,
    YAW_TRAVEL_WITHIN,
    maneuver_figures,
    maneuver_words,
    plot_summary,
    summarise,
    summary_document,
    table_bytes,
    wilson_interval,
    write_table,
)

__all__ = [
    "AIRBORNE_M",
    "ASKED_ALTITUDE_M",
    "CAMPAIGN_DIR",
    "ENGINES",
    "INTEGER_PARAMETERS",
    "MODES",
    "PARAMETERS",
    "PROGRAM_OWNS",
    "RAY_CPUS_PER_RUN",
    "SEED_FIELDS",
    "TILT_TOLERANCE_RAD",
    "TILT_TRANSIENT_S",
    "TIMING_COLUMNS",
    "TOP_KEYS",
    "YAW_TRAVEL_MIN_SHORTEST_RAD",
    "YAW_TRAVEL_WITHIN",
    "_LAWS",
    "Campaign",
    "CampaignError",
    "Distribution",
    "fly_run",
    "ground_reading_m",
    "load",
    "maneuver_figures",
    "maneuver_words",
    "parse",
    "perturbed_vehicle",
    "plot_summary",
    "program_verdict",
    "run_campaign",
    "run_scenario",
    "summarise",
    "summary_document",
    "table_bytes",
    "vehicle_scales",
    "verdict",
    "wilson_interval",
    "write_table",
]
