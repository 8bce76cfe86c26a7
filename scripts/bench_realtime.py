#!/usr/bin/env python3
"""Benchmark: the closed loop across processes, measured (issue #8). Prints tables, writes plots.

Real time (default 60 s per controller, MPC and PID, the recorder and the live Rerun bridge
saving an .rrd on): the simulator's period and its jitter, the latency from a state's
publication to the arrival of its command at the simulator, deadline misses (a step taken before
the command answering the previous state arrived), per-node CPU [% of one core] and RSS [MB].
Lockstep (30 s nominal, MPC and PID): wall time, the loop's speed, and where a step's time goes
(simulator step + publish, controller callback, solve, the rest: DDS and scheduling).
Soak (--soak: 10 min real time, MPC): RSS growth per node against --rss-bound-mb, and misses
against the real-time benchmark's rate (its realtime.json, if it ran before).
Failsafe (--failsafe: MPC): how soon a controller fails safe once its states stop. The simulator
(real time) is stopped (SIGSTOP) --failsafe-stops times per pair of processes, --failsafe-rounds
pairs: the wall time from the stop to the first failsafe status heard, and the state gap the
failsafe reports (the node's stale_timeout_s is 30 ms: 3 periods; tests/test_mpc_node.py asserts
it never comes before that, this says how soon after it does).
Machine floor (before the real-time runs and the soak, --floor-duration s): a bare 100 Hz loop
sleeping to absolute deadlines, nothing of ours running: how late this machine wakes a process.
On a VM the host's preemption shows here; the stack's misses cannot go below it. A sleeping
loop is rarely runnable when the host preempts its vCPU, so it under-counts what a busy stack
meets: the probe beside each run also reads the kernel's steal time per CPU (/proc/stat) at
every tick, and each run reports the host's steal on the control path's CPU(s) as a share of
their runnable time, the share of ticks with steal, and how many misses had steal within 20 ms
before or 10 ms after ("at steal").

The simulator writes its per-step wall timings (parameter timing_log_file); the controller's
compute and solve times come from the recorded ControllerStatus; CPU/RSS from psutil.

  scripts/bench_realtime.py                      # real time 60 s x 2 + lockstep 30 s x 2 (~4 min)
  scripts/bench_realtime.py --only lockstep
  scripts/bench_realtime.py --soak               # 10 min, MPC
  scripts/bench_realtime.py --failsafe           # ~2 min, MPC
  scripts/bench_realtime.py --levers --duration 40   # the levers of scheduling, one after the other
Run in the environment of scripts/env.sh. Output: bench_out/realtime/.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import threading
import time
from pathlib import Path

import numpy as np
import psutil

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sixton_core import jsonio
from sixton_orchestration.host_steal import QUIET_STEAL_PCT, host_steal, read_cpu_times, steal_over
from sixton_orchestration.runner import Orchestrator, RunError, Scheduling
from sixton_orchestration.scenario import load
from sixton_tools.run_data import load_run

NODE_LABELS = {"sim_node": "sim", "mpc_node": "controller", "pid_node": "controller",
               "reference_shaper": "shaper", "recorder": "recorder", "rerun_bridge": "rerun_bridge"}
PERIOD_S = 0.01


class ProcessSampler(threading.Thread):
    """CPU [% of one core] and RSS [MB] of every node process of this run, every period_s."""

    def __init__(self, period_s: float = 0.5):
        super().__init__(daemon=True)
        self.period_s = period_s
        self.samples: list[tuple[float, str, float, float]] = []  # (t [s], label, cpu %, rss MB)
        self._done = threading.Event()
        self._procs: dict[int, tuple[psutil.Process, str]] = {}

    def _label(self, proc: psutil.Process) -> str | None:
        try:
            cmd = " ".join(proc.cmdline())
        except psutil.Error:
            return None
        return next((label for exe, label in NODE_LABELS.items() if f"/{exe}" in cmd), None)

    def run(self) -> None:
        me, t0 = psutil.Process(), time.monotonic()
        while not self._done.wait(self.period_s):
            for child in me.children(recursive=True):
                if child.pid not in self._procs:
                    label = self._label(child)
                    if label:
                        child.cpu_percent(None)  # starts its CPU clock
                        self._procs[child.pid] = (child, label)
            for pid, (proc, label) in list(self._procs.items()):
                try:
                    self.samples.append((time.monotonic() - t0, label, proc.cpu_percent(None),
                                         proc.memory_info().rss / 2**20))
                except psutil.Error:
                    del self._procs[pid]

    def stop(self) -> None:
        self._done.set()
        self.join()

    def per_label(self) -> dict[str, np.ndarray]:
        out: dict[str, list] = {}
        for t, label, cpu, rss in self.samples:
            out.setdefault(label, []).append((t, cpu, rss))
        return {k: np.array(v) for k, v in out.items()}


def read_timing(path: Path) -> np.ndarray:
    """Rows of the simulator's timing log: sequence, wall_s, command_latency_s, compute_s."""
    return np.loadtxt(path, delimiter=",", comments="#", skiprows=2, ndmin=2)


def read_timing_origin(path: Path) -> float:
    """The time.perf_counter value [s] the timing log's wall_s counts from (its first line)."""
    first = path.read_text().splitlines()[0]
    try:
        return float(first.split("wall origin ")[1].split()[0])
    except (IndexError, ValueError):
        raise RunError(f"{path}: its first line names no wall origin (a simulator older than this "
                       "benchmark?)") from None


def fly(name: str, controller: str, mode: str, duration_s: float, out_dir: Path, rerun: bool,
        scheduling: Scheduling | None = None, tag: str = "", mpc: dict | None = None):
    """One orchestrated flight; in real time with the floor probe running beside it (FloorBeside).
    Returns (result, wall [s], timing rows, per-node samples, RunData, floor beside or None)."""
    scenario = load(name).with_overrides(controller=controller, mode=mode, duration_s=duration_s)
    if mpc:
        import dataclasses

        scenario = dataclasses.replace(scenario, mpc={**scenario.mpc, **mpc})
    run_dir = out_dir / f"{mode}_{controller}_{int(duration_s)}s{tag}"
    if run_dir.exists():
        import shutil

        shutil.rmtree(run_dir)
    timing = run_dir / "sim_timing.csv"
    live = {"mode": "save", "path": str(run_dir / "live.rrd")} if rerun else None
    sampler = ProcessSampler()
    beside = FloorBeside(run_dir / "floor_beside.npz") if mode == "realtime" else None
    sampler.start()
    if beside:
        beside.start()
    started = time.monotonic()
    try:
        result = Orchestrator(scenario, run_dir, progress=lambda line: print("   ", line, flush=True),
                              live_view=live, sim_params={"timing_log_file": str(timing)},
                              scheduling=scheduling).run()
    finally:
        sampler.stop()
        floor = beside.stop() if beside else None
    rows = read_timing(timing)
    if floor is not None:
        start, wakes, fifo, cpu_times = floor
        control = list(scheduling.control_cpus()) if scheduling is not None and scheduling.pin else None
        floor = floor_beside_flight(start, wakes, fifo, rows, read_timing_origin(timing), cpu_times, control)
    return result, time.monotonic() - started, rows, sampler.per_label(), load_run(result.bag_dir), floor


def machine_floor(duration_s: float) -> dict:
    """A bare loop at the simulator's rate, sleeping to absolute deadlines (as the simulator's
    timer does): period and wake-up lateness, and how often it woke a period or more late."""
    ticks = round(duration_s / PERIOD_S)
    cpu_before = read_cpu_times()
    start = time.perf_counter()
    wakes = np.empty(ticks)
    for k in range(ticks):
        delay = start + (k + 1) * PERIOD_S - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        wakes[k] = time.perf_counter()
    return {**floor_figures(start, wakes), "steal_pct": steal_over(cpu_before, read_cpu_times(), wakes[-1] - start)}


FLOOR_PROBE_FIFO_PRIORITY = 60   # above the control path's 50 / 51: the stack cannot delay the probe


def _floor_loop(stop, path: str) -> None:
    """FloorBeside's process: machine_floor's loop until ``stop`` is set, under SCHED_FIFO where
    permitted, reading the CPUs' steal and idle times (read_cpu_times) at every tick; head [fifo
    (1/0), start], wakes and cpu_times to path (.npz)."""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(FLOOR_PROBE_FIFO_PRIORITY))
        fifo = 1.0
    except (PermissionError, OSError):
        fifo = 0.0
    start = time.perf_counter()
    wakes, cpu_times = [], []
    while not stop.is_set():
        delay = start + (len(wakes) + 1) * PERIOD_S - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        wakes.append(time.perf_counter())
        cpu_times.append(read_cpu_times())       # ~20 us a tick
    with open(path, "wb") as f:                  # exactly at path (np.savez would add .npz to a name)
        np.savez(f, head=np.array([fifo, start]), wakes=np.array(wakes), cpu_times=np.array(cpu_times))


class FloorBeside:
    """The bare 100 Hz loop in its own process for the whole of a run (start() ... stop()): the
    floor of the same window, so a host stall during the run is not missed between probes
    before and after it. Under SCHED_FIFO above the control path where permitted, so that what
    delays it is the host, not the stack (else it says so: ``fifo`` False). It is one more
    process waking at 100 Hz (tens of microseconds a tick)."""

    def __init__(self, path: Path):
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        self.path = path
        self._stop = ctx.Event()
        self._process = ctx.Process(target=_floor_loop, args=(self._stop, str(path)), daemon=True)

    def start(self) -> None:
        self._process.start()

    def stop(self) -> tuple[float, np.ndarray, bool, np.ndarray]:
        """The probe's start and wake times [perf_counter s] (floor_figures reads them), whether it
        ran under SCHED_FIFO, and the CPUs' [steal, idle] times at each wake (read_cpu_times)."""
        self._stop.set()
        self._process.join(timeout=10.0)
        if self._process.exitcode != 0 or not self.path.exists():
            raise RunError(f"the floor probe beside the run failed (exit code {self._process.exitcode})")
        with np.load(self.path) as data:
            head, wakes, cpu_times = data["head"], data["wakes"], data["cpu_times"]
        return float(head[1]), wakes, bool(head[0]), cpu_times


def floor_beside_flight(start: float, wakes: np.ndarray, fifo: bool, timing: np.ndarray, origin_s: float,
                        cpu_times: np.ndarray | None = None, control_cpus: list[int] | None = None) -> dict:
    """The floor probe's figures over the flight's measured window (its first answered step to its
    last: the nodes' start-up and shutdown, which the stack's figures leave out, are left out
    here too), the stack's misses set beside the probe's stalls, and with cpu_times (one row per
    wake) the host's steal on control_cpus (default: all) beside the misses (host_steal)."""
    wall = timing[:, 1] + origin_s
    first_answer = int(np.argmax(np.isfinite(timing[:, 2])))
    window = (wall[first_answer], wall[-1])
    due, woke = _ticks_due(start, wakes, window)
    stalls = woke[woke - due > PERIOD_S]
    out = {**floor_figures(start, wakes, window), "fifo": fifo,
           **stack_misses_at_floor_stalls(timing, origin_s, stalls)}
    if cpu_times is not None:
        cpus = control_cpus if control_cpus is not None else list(range(cpu_times.shape[1]))
        out.update(host_steal(wakes, cpu_times, window, cpus, missed_times(timing, origin_s)), control_cpus=cpus)
    return out


def missed_times(timing: np.ndarray, origin_s: float) -> np.ndarray:
    """The wall times [perf_counter s] of the stack's deadline misses: the simulator's steps
    without a fresh command, from its first answered step on."""
    wall, latency = timing[:, 1] + origin_s, timing[:, 2]
    first_answer = int(np.argmax(np.isfinite(latency)))
    return wall[first_answer:][~np.isfinite(latency[first_answer:])]


def stack_misses_at_floor_stalls(timing: np.ndarray, origin_s: float, stall_times: np.ndarray,
                                 window_s: float = 2 * PERIOD_S) -> dict:
    """How many of the stack's deadline misses (steps without a fresh command) fall within
    window_s of a stall of the floor probe beside it: misses the host explains."""
    missed = missed_times(timing, origin_s)
    near = [bool(stall_times.size) and float(np.min(np.abs(stall_times - t))) <= window_s for t in missed]
    return {"stack_misses": int(missed.size), "stack_misses_at_floor_stalls": int(sum(near))}


def _ticks_due(start: float, wakes: np.ndarray, window: tuple[float, float] | None):
    """(due, wake) times [perf_counter s] of a loop's ticks, those due within ``window`` only."""
    due = start + PERIOD_S * np.arange(1, len(wakes) + 1)
    if window is None:
        return due, wakes
    inside = (due >= window[0]) & (due <= window[1])
    return due[inside], wakes[inside]


def floor_figures(start: float, wakes: np.ndarray, window: tuple[float, float] | None = None) -> dict:
    """machine_floor's figures from a loop's start and wake times [perf_counter s]; with
    ``window`` (t0, t1) [perf_counter s], of the ticks due within it only."""
    due, wakes = _ticks_due(start, wakes, window)
    ticks = len(wakes)
    if ticks < 2:
        raise RunError(f"the floor probe has {ticks} ticks in the window {window}: it did not run beside the flight")
    late = wakes - due
    period = np.diff(wakes)
    return {"controller": "bare loop", "steps": ticks, "period_p50_ms": pct(period, 50) * 1e3,
            "period_p99_ms": pct(period, 99) * 1e3, "period_max_ms": float(np.max(period)) * 1e3,
            "jitter_p99_ms": pct(np.abs(period - PERIOD_S), 99) * 1e3, "late_p99_ms": pct(late, 99) * 1e3,
            "late_over_2ms": int(np.sum(late > 0.002)), "deadline_misses": int(np.sum(late > PERIOD_S)),
            "miss_rate_pct": float(100.0 * np.sum(late > PERIOD_S) / ticks)}


def probe_floor(duration_s: float) -> dict:
    """machine_floor, announced and printed."""
    print(f"[bench] machine floor: a bare 100 Hz loop for {duration_s:.0f} s", flush=True)
    floor = machine_floor(duration_s)
    print(f"machine floor, bare 100 Hz loop, {floor['steps']} ticks: period p50 {floor['period_p50_ms']:.2f} / "
          f"p99 {floor['period_p99_ms']:.2f} / max {floor['period_max_ms']:.1f} ms; woke > 2 ms late "
          f"{floor['late_over_2ms']} times, a period (10 ms) or more late {floor['deadline_misses']} times "
          f"({floor['miss_rate_pct']:.2f} %)", flush=True)
    return floor


def pct(values, q) -> float:
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return float(np.percentile(values, q)) if values.size else float("nan")


def realtime_rows(controller: str, timing: np.ndarray, procs: dict, skip_s: float = 2.0) -> dict:
    wall, latency = timing[:, 1], timing[:, 2]
    steady = wall > wall[0] + skip_s  # the first seconds: take-off from the ground, caches warming
    period = np.diff(wall)[steady[1:]]
    first_answer = np.argmax(np.isfinite(latency))
    misses = int(np.sum(~np.isfinite(latency[first_answer:])))
    row = {"controller": controller, "steps": len(wall),
           "period_p50_ms": pct(period, 50) * 1e3, "period_p99_ms": pct(period, 99) * 1e3,
           "period_max_ms": float(np.max(period)) * 1e3,
           "jitter_p99_ms": pct(np.abs(period - PERIOD_S), 99) * 1e3,
           "latency_p50_ms": pct(latency[steady], 50) * 1e3, "latency_p99_ms": pct(latency[steady], 99) * 1e3,
           "latency_max_ms": float(np.nanmax(latency[steady])) * 1e3, "deadline_misses": misses,
           "miss_rate_pct": 100.0 * misses / max(len(wall) - first_answer, 1)}
    for label, samples in procs.items():
        cpu = samples[samples[:, 0] > skip_s, 1] if len(samples) > 4 else samples[:, 1]
        row[f"cpu_{label}"] = float(np.mean(cpu)) if len(cpu) else float("nan")
        row[f"rss_{label}"] = float(np.max(samples[:, 2]))
    return row


def print_table(title: str, rows: list[dict], columns: list[tuple[str, str, str]]) -> None:
    print(f"\n{title}")
    header = " | ".join(f"{label:>{max(len(label), 9)}}" for _, label, _ in columns)
    print(header)
    print("-" * len(header))
    for row in rows:
        cells = []
        for key, label, fmt in columns:
            value = row.get(key, float("nan"))
            cells.append(f"{format(value, fmt):>{max(len(label), 9)}}")
        print(" | ".join(cells))


def plot_realtime(results: dict, out_dir: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    for controller, (timing, procs) in results.items():
        wall, latency = timing[:, 1], timing[:, 2]
        axes[0, 0].hist(latency[np.isfinite(latency)] * 1e3, bins=100, histtype="step", label=controller)
        axes[0, 1].plot(wall[1:], np.diff(wall) * 1e3, ".", ms=2, label=controller)
        for label, samples in procs.items():
            axes[1, 0].plot(samples[:, 0], samples[:, 1], label=f"{controller}: {label}")
            axes[1, 1].plot(samples[:, 0], samples[:, 2], label=f"{controller}: {label}")
    axes[0, 0].set(xlabel="state published -> command at the simulator [ms]", ylabel="steps", yscale="log",
                   title="end-to-end latency")
    axes[0, 1].set(xlabel="wall time [s]", ylabel="period [ms]", title="simulator period (10 ms nominal)")
    axes[1, 0].set(xlabel="wall time [s]", ylabel="CPU [% of one core]", title="CPU per node")
    axes[1, 1].set(xlabel="wall time [s]", ylabel="RSS [MB]", title="memory per node")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    path = out_dir / "realtime.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def bench_realtime(args, out_dir: Path) -> None:
    floor = probe_floor(args.floor_duration)
    rows, plots = [], {}
    for controller in args.controllers:
        print(f"[bench] real time, nominal, {controller}, {args.duration:.0f} s (recorder + Rerun on)", flush=True)
        _, _, timing, procs, _, beside = fly(f"nominal_{controller}", controller, "realtime", args.duration,
                                             out_dir, rerun=True)
        rows.append({**realtime_rows(controller, timing, procs), **beside_columns(beside)})
        plots[controller] = (timing, procs)
    print_table("Real time, 100 Hz (targets: 0 deadline misses, latency p99 < 2 ms, controller CPU < 25 %)", rows, [
        ("controller", "ctl", "s"), ("steps", "steps", "d"), ("period_p50_ms", "T p50 ms", ".2f"),
        ("period_p99_ms", "T p99 ms", ".2f"), ("period_max_ms", "T max ms", ".1f"),
        ("jitter_p99_ms", "jit p99 ms", ".2f"), ("latency_p50_ms", "lat p50 ms", ".2f"),
        ("latency_p99_ms", "lat p99 ms", ".2f"), ("latency_max_ms", "lat max ms", ".1f"),
        ("deadline_misses", "misses", "d"), ("miss_rate_pct", "miss %", ".2f"),
        ("floor_beside_misses", "floor miss", "d"), ("misses_at_floor_stalls", "at stalls", "d"),
        ("control_steal_pct", "steal %", ".1f"), ("misses_at_steal", "at steal", "d")])
    print(f"  (the bare loop, for comparison: a period or more late {floor['deadline_misses']} of {floor['steps']} "
          f"ticks, {floor['miss_rate_pct']:.2f} %; "
          f"period p99 {floor['period_p99_ms']:.2f} ms)")
    (out_dir / "realtime.json").write_text(jsonio.dumps({"floor": floor, "runs": rows}, indent=1))
    print_table("CPU [% of one core, mean] and RSS [MB, max] per node", rows, [
        ("controller", "ctl", "s"), ("cpu_sim", "sim %", ".1f"), ("cpu_controller", "ctl %", ".1f"),
        ("cpu_shaper", "shaper %", ".1f"), ("cpu_recorder", "rec %", ".1f"), ("cpu_rerun_bridge", "rerun %", ".1f"),
        ("rss_sim", "sim MB", ".0f"), ("rss_controller", "ctl MB", ".0f"), ("rss_shaper", "shaper MB", ".0f"),
        ("rss_recorder", "rec MB", ".0f"), ("rss_rerun_bridge", "rerun MB", ".0f")])
    print(f"plot: {plot_realtime(plots, out_dir)}")


# The levers of issue #20, each flown with the recorder on (the Rerun bridge as named), the MPC
# law as the node's default unless named: (label, scheduling, Rerun bridge, MPC parameters)
LEVERS = [
    ("equal priorities: every node at nice 0", Scheduling(off_path_niceness=0), True, {}),
    ("recorder, shaper and Rerun bridge at nice 10 (the default)", Scheduling(), True, {}),
    ("+ simulator and controller under SCHED_FIFO (priority 51 / 50)", Scheduling(fifo_priority=50), True, {}),
    ("+ simulator and controller pinned to the last CPU, the rest to the others",
     Scheduling(fifo_priority=50, pin=True), True, {}),
    ("SCHED_FIFO, not pinned, without the Rerun bridge", Scheduling(fifo_priority=50), False, {}),
    ("SCHED_FIFO, recorder and Rerun bridge reading every 50 ms",
     Scheduling(fifo_priority=50, logging_wake_period_s=0.05), True, {}),
    ("every lever: SCHED_FIFO, pinned, logging reading every 50 ms",
     Scheduling(fifo_priority=50, pin=True, logging_wake_period_s=0.05), True, {}),
]


def latency_split(timing: np.ndarray, data, skip_s: float = 2.0) -> dict:
    """The end-to-end latency split at the controller: its compute time (state arrival to command
    publication, from ControllerStatus) and the rest (two DDS legs and the wake-ups around them)."""
    wall, latency = timing[:, 1], timing[:, 2]
    steady = (wall > wall[0] + skip_s) & np.isfinite(latency)
    compute = dict(zip(np.asarray(data.status["state_sequence"]).astype(int).tolist(),
                       np.asarray(data.status["compute_time"], dtype=float).tolist(), strict=True))
    seq = timing[steady, 0].astype(int)
    c = np.array([compute.get(int(q), np.nan) for q in seq])
    rest = latency[steady] - c
    return {"compute_p50_ms": pct(c, 50) * 1e3, "compute_p99_ms": pct(c, 99) * 1e3,
            "transport_wake_p50_ms": pct(rest, 50) * 1e3, "transport_wake_p99_ms": pct(rest, 99) * 1e3}


def judge(row: dict, floor_rate_pct: float) -> str:
    """The issue's targets on one run beside the floor of the same run: no misses where the bare
    loop has none (else no higher a rate than its), latency p99 < 2 ms and max < 5 ms. Sets
    row["misses_met"], row["latency_met"]; returns the verdict as printed, which names the host's
    steal where it was not quiet (QUIET_STEAL_PCT)."""
    row["misses_met"] = bool(row["deadline_misses"] == 0 if floor_rate_pct == 0
                             else row["miss_rate_pct"] <= floor_rate_pct)
    row["latency_met"] = bool(row["latency_p99_ms"] < 2.0 and row["latency_max_ms"] < 5.0)
    if row["misses_met"] and row["latency_met"]:
        return "met"
    if row["misses_met"]:
        return "WORSE THAN THE TARGETS"
    steal = row.get("control_steal_pct", float("nan"))
    host = (f"; the host stole {steal:.1f} % of the control CPU's runnable time, {row['misses_at_steal']} of the "
            f"{row['deadline_misses']} misses at steal" if steal >= QUIET_STEAL_PCT else "")
    return f"WORSE THAN THE TARGETS (misses above the floor's{host})"


def worse_floor(before: dict, after: dict) -> dict:
    """Of the floor probes around a run, the one with the higher miss rate: what the run is judged
    against."""
    return before if before["miss_rate_pct"] >= after["miss_rate_pct"] else after


def beside_columns(beside: dict) -> dict:
    """A run's columns from the floor probed beside it (FloorBeside, stack_misses_at_floor_stalls)."""
    if not beside["fifo"]:
        print("  (the floor probe beside this run could not take SCHED_FIFO: a stack under SCHED_FIFO can "
              "delay it, so its misses are an upper bound on the host's)", flush=True)
    if beside.get("control_steal_pct", 0) > 0:
        print(f"  host steal on the control CPU(s) {beside['control_cpus']}: {beside['control_steal_pct']:.1f} % "
              f"of their runnable time, at {beside['steal_tick_share_pct']:.0f} % of the ticks; "
              f"{beside['misses_at_steal']} of {beside['stack_misses']} misses with steal within 20 ms before "
              "or 10 ms after", flush=True)
    return {"floor_beside": beside, "floor_beside_misses": beside["deadline_misses"],
            "floor_beside_rate_pct": beside["miss_rate_pct"],
            "misses_at_floor_stalls": beside["stack_misses_at_floor_stalls"],
            "control_steal_pct": beside.get("control_steal_pct", float("nan")),
            "misses_at_steal": beside.get("misses_at_steal", 0)}


LEVER_COLUMNS = [("deadline_misses", "misses", "d"), ("miss_rate_pct", "miss %", ".2f"),
                 ("floor_beside_misses", "floor miss", "d"), ("misses_at_floor_stalls", "at stalls", "d"),
                 ("control_steal_pct", "steal %", ".1f"), ("misses_at_steal", "at steal", "d"),
                 ("latency_p50_ms", "lat p50 ms", ".2f"), ("latency_p99_ms", "lat p99 ms", ".2f"),
                 ("latency_max_ms", "lat max ms", ".1f"), ("compute_p99_ms", "ctl p99 ms", ".2f"),
                 ("transport_wake_p99_ms", "rest p99 ms", ".2f"), ("period_p99_ms", "T p99 ms", ".2f")]


def bench_levers(args, out_dir: Path) -> int:
    """Each lever of LEVERS in one run, the machine floor probed before and after; the stack is
    judged against the floor of the same run (targets: 0 misses where the floor has 0, else no
    more than the floor's rate; latency p99 < 2 ms, max < 5 ms)."""
    before = probe_floor(args.floor_duration)
    rows = []
    for k, (name, scheduling, rerun, mpc) in enumerate(LEVERS):
        print(f"[bench] lever {k}: {name} (MPC, real time, {args.duration:.0f} s)", flush=True)
        try:
            _, _, timing, procs, data, beside = fly("nominal_mpc", "mpc", "realtime", args.duration, out_dir,
                                                    rerun=rerun, scheduling=scheduling, tag=f"_lever{k}", mpc=mpc)
        except RunError as exc:
            print(f"  lever {k} could not run: {exc}", flush=True)
            rows.append({"lever": name, "error": str(exc)})
            continue
        row = {"lever": name, "scheduling": vars(scheduling), "rerun_bridge": rerun, "mpc": mpc,
               **realtime_rows("mpc", timing, procs), **latency_split(timing, data), **beside_columns(beside)}
        rows.append(row)
    after = probe_floor(args.floor_duration)
    # each row against the floor probed beside it (the same window), never a quieter one
    verdicts = ["error" if "error" in row else judge(row, row["floor_beside_rate_pct"]) for row in rows]
    print_table("Real-time levers, MPC, 100 Hz, recorder on (targets: misses as the floor's, latency p99 < 2 ms, "
                "max < 5 ms)", [r for r in rows if "error" not in r], LEVER_COLUMNS)
    for k, (row, verdict) in enumerate(zip(rows, verdicts, strict=True)):
        print(f"  lever {k}: {row['lever']}: {verdict}")
    print(f"  floor (bare loop) before: {before['deadline_misses']} of {before['steps']} ticks late by a period; "
          f"after: {after['deadline_misses']} of {after['steps']}")
    (out_dir / "levers.json").write_text(jsonio.dumps({"floor_before": before, "floor_after": after,
                                                       "duration_s": args.duration, "levers": rows}, indent=1))
    return 0


def bench_lockstep(args, out_dir: Path) -> None:
    rows = []
    for controller in args.controllers:
        print(f"[bench] lockstep, nominal, {controller}, 30 s", flush=True)
        _, total_s, timing, _, run, _ = fly(f"nominal_{controller}", controller, "lockstep", 30.0, out_dir,
                                         rerun=False)
        # the first state waits for the whole bring-up (controller activation): not a step's time
        wall, latency, compute = timing[1:, 1], timing[1:, 2], timing[1:, 3]
        loop_s = wall[-1] - wall[0]
        steps = len(wall)
        ctl_compute = run.status["compute_time"][~run.status["failsafe_active"]]
        solve = run.status["solve_time"][~run.status["failsafe_active"]]
        rows.append({"controller": controller, "total_s": total_s, "speed_total": 30.0 / total_s,
                     "loop_s": loop_s, "speed_loop": 30.0 / loop_s, "step_ms": loop_s / steps * 1e3,
                     "sim_ms": pct(compute, 50) * 1e3, "round_trip_ms": pct(latency, 50) * 1e3,
                     "ctl_ms": pct(ctl_compute, 50) * 1e3, "solve_ms": pct(solve, 50) * 1e3,
                     "transport_ms": (pct(latency, 50) - pct(ctl_compute, 50)) * 1e3,
                     "startup_stop_s": total_s - loop_s})
    print_table("Lockstep, 30 s nominal (target: >= 10x real time). Per step, medians [ms]: sim = step + publish; "
                "round trip = state published -> its command at the sim; ctl = controller callback (incl. solve); "
                "DDS+sched = round trip - ctl", rows, [
                    ("controller", "ctl", "s"), ("total_s", "wall s", ".1f"), ("speed_total", "x (all)", ".1f"),
                    ("loop_s", "loop s", ".1f"), ("speed_loop", "x (loop)", ".1f"),
                    ("startup_stop_s", "start+stop s", ".1f"), ("step_ms", "step ms", ".2f"),
                    ("sim_ms", "sim ms", ".2f"), ("round_trip_ms", "trip ms", ".2f"), ("ctl_ms", "ctl ms", ".2f"),
                    ("solve_ms", "solve ms", ".3f"), ("transport_ms", "DDS+sched", ".2f")])
    (out_dir / "lockstep.json").write_text(jsonio.dumps({"duration_s": 30.0, "runs": rows}, indent=1))


def soak_scheduling(args) -> tuple[Scheduling, dict]:
    """The soak's scheduling and MPC parameters from the command line (the levers to hold)."""
    scheduling = Scheduling(fifo_priority=args.fifo_priority, pin=args.pin_cpus,
                            logging_wake_period_s=args.logging_wake_period)
    return scheduling, {}


def bench_soak(args, out_dir: Path) -> int:
    """One long real-time flight (recorder and Rerun on) with the levers given, the floor probed
    before and after: the levers' columns and the targets' verdict, and each node's RSS growth."""
    duration = args.soak_duration
    scheduling, mpc = soak_scheduling(args)
    before = probe_floor(args.floor_duration)
    print(f"[bench] soak: real time, nominal, mpc, {duration:.0f} s (recorder + Rerun on; {vars(scheduling)}, "
          f"MPC {mpc or 'as the node defaults'})", flush=True)
    _, _, timing, procs, data, beside = fly("nominal_mpc", "mpc", "realtime", duration, out_dir, rerun=True,
                                            scheduling=scheduling, mpc=mpc)
    after = probe_floor(args.floor_duration)
    row = {**realtime_rows("mpc", timing, procs), **latency_split(timing, data), **beside_columns(beside)}
    floor = worse_floor(before, after)
    verdict = judge(row, row["floor_beside_rate_pct"])
    print_table(f"Soak, {duration:.0f} s, MPC, 100 Hz, recorder and Rerun on", [row], LEVER_COLUMNS)
    print(f"  targets (misses as the floor's, latency p99 < 2 ms, max < 5 ms): {verdict}")
    print(f"  floor (bare loop) before: {before['deadline_misses']} of {before['steps']} ticks late by a period; "
          f"after: {after['deadline_misses']} of {after['steps']}")
    failed = False
    growths = {}
    print(f"\nSoak, {duration:.0f} s: RSS growth per node = median RSS of the last minute - median of the "
          f"second minute (bound {args.rss_bound_mb:.0f} MB)")
    for label, samples in sorted(procs.items()):
        t, rss = samples[:, 0], samples[:, 2]
        early, late = rss[(t > 60) & (t < 120)], rss[t > t[-1] - 60]
        growth = float(np.median(late) - np.median(early)) if early.size and late.size else float("nan")
        ok = growth <= args.rss_bound_mb
        growths[label] = growth
        failed |= not ok
        print(f"  {label:13s} RSS {np.median(early):7.1f} -> {np.median(late):7.1f} MB  growth {growth:+6.1f} MB  "
              f"{'ok' if ok else 'OVER BOUND'}")
    floor_rate = floor["miss_rate_pct"]
    benchmark = out_dir / "realtime.json"
    if benchmark.exists():
        recorded = json.loads(benchmark.read_text())
        runs = {r["controller"]: r for r in recorded["runs"]}
        if "mpc" in runs and None in (runs["mpc"].get("miss_rate_pct"), recorded["floor"].get("miss_rate_pct")):
            print(f"  ({benchmark} holds no miss rate (null) to compare misses with)")
        elif "mpc" in runs:
            # the benchmark's figure, plus how much the machine's own floor moved between the two
            then = recorded["floor"]["miss_rate_pct"]
            allowed = runs["mpc"]["miss_rate_pct"] + abs(floor_rate - then)
            ok = row["miss_rate_pct"] <= allowed
            failed |= not ok
            print(f"  against the real-time benchmark ({benchmark}): "
                  f"its MPC missed {runs['mpc']['miss_rate_pct']:.2f} % "
                  f"(floor then {then:.2f} %), allowed here {allowed:.2f} %: "
                  f"{'ok' if ok else 'MORE MISSES THAN THE BENCHMARK'}")
    else:
        print(f"  (no {benchmark}: run the real-time benchmark first to compare misses with its figure)")
    (out_dir / "soak.json").write_text(jsonio.dumps({
        "floor": floor, "floor_before": before, "floor_after": after, "scheduling": vars(scheduling), "mpc": mpc,
        "run": row, "targets": verdict, "rss_growth_mb": growths, "rss_bound_mb": args.rss_bound_mb,
        "failed": failed}, indent=1))
    print(f"plot: {plot_realtime({'mpc': (timing, procs)}, out_dir)}")
    return 1 if failed else 0


def _failsafe_summary(rows: list[dict]) -> dict:
    """bench_failsafe's figures over its stops: how many were answered, the delay until the
    failsafe was heard [ms] and the gap the controller reported [ms]."""
    delays = [r["delay_ms"] for r in rows]
    gaps = [r["reported_gap_ms"] for r in rows]
    return {"stops": len(rows), "heard": int(np.sum(np.isfinite(delays))),
            "delay_p50_ms": pct(delays, 50), "delay_p90_ms": pct(delays, 90),
            "delay_max_ms": float(np.nanmax(delays)) if np.isfinite(delays).any() else float("nan"),
            "reported_gap_p50_ms": pct(gaps, 50), "reported_gap_max_ms": float(np.nanmax(gaps)),
            "within_40_ms": int(np.sum(np.asarray(delays) <= 40.0)), "stale_timeout_ms": 30.0}


def _failsafe_harness(statuses: list):
    """A fresh node per pair of processes (a reader matched to an earlier pair's writers heard the
    new controller's first failsafe ~0.7 s late, while it reported 30 ms): it sends the reference
    at 10 Hz and appends (monotonic time, ControllerStatus) to ``statuses``."""
    import rclpy
    from sixton_core import topics
    from sixton_core.paper import EQ7_REFERENCE
    from sixton_msgs.msg import ControllerStatus, FlightReference

    node = rclpy.create_node("failsafe_bench")
    ref_pub = node.create_publisher(FlightReference, topics.REFERENCE, topics.STREAM_QOS)
    node.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS,
                             lambda m: statuses.append((time.monotonic(), m)), topics.STREAM_QOS)

    def send_reference():
        msg = FlightReference()
        topics.fill_reference(msg, EQ7_REFERENCE)
        ref_pub.publish(msg)

    node.create_timer(0.1, send_reference)
    return node


def bench_failsafe(args, out_dir: Path) -> int:
    import re
    import signal
    import subprocess

    import rclpy
    from ament_index_python.packages import get_package_prefix, get_package_share_directory

    floor = probe_floor(args.floor_duration)
    sim_exe = f"{get_package_prefix('sixton_sim')}/lib/sixton_sim/sim_node"
    mpc_exe = f"{get_package_prefix('sixton_mpc')}/lib/sixton_mpc/mpc_node"
    mpc_yaml = f"{get_package_share_directory('sixton_mpc')}/config/mpc.yaml"
    statuses: list = []

    def spin(seconds: float, until=lambda: False) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end and not until():
            rclpy.spin_once(node, timeout_sec=0.002)

    rows = []
    rclpy.init()
    try:
        for round_ in range(args.failsafe_rounds):
            node = _failsafe_harness(statuses)
            statuses.clear()
            sim = subprocess.Popen([sim_exe, "--ros-args", "-p", "mode:=realtime"], stdout=subprocess.DEVNULL,
                                   stderr=subprocess.STDOUT)
            mpc = subprocess.Popen([mpc_exe, "--ros-args", "--params-file", mpc_yaml, "-p", "autostart:=true"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
            try:
                for stop in range(args.failsafe_stops):
                    # flying normally for half a second first
                    spin(30.0, until=lambda: len(statuses) > 50 and not any(
                        m.failsafe_active for t, m in statuses if t > time.monotonic() - 0.5))
                    statuses.clear()
                    sim.send_signal(signal.SIGSTOP)
                    stopped = time.monotonic()
                    spin(2.0, until=lambda: any(m.failsafe_active for _, m in statuses))
                    first = next(((t, m) for t, m in statuses if m.failsafe_active), None)
                    sim.send_signal(signal.SIGCONT)
                    row = {"round": round_, "stop": stop, "delay_ms": float("nan"), "reported_gap_ms": float("nan")}
                    if first is not None:
                        found = re.search(r"(\d+\.\d+) s", first[1].failsafe_reason)
                        row.update(delay_ms=(first[0] - stopped) * 1e3, reason=first[1].failsafe_reason,
                                   reported_gap_ms=float(found.group(1)) * 1e3 if found else float("nan"))
                    rows.append(row)
                    print(f"  round {round_} stop {stop}: failsafe heard {row['delay_ms']:.1f} ms after the stop, "
                          f"reporting {row['reported_gap_ms']:.0f} ms", flush=True)
                    spin(1.0)
            finally:
                for proc in (mpc, sim):
                    proc.send_signal(signal.SIGCONT)
                    proc.terminate()
                    proc.wait(timeout=10)
                node.destroy_node()
    finally:
        rclpy.try_shutdown()
    summary = _failsafe_summary(rows)
    (out_dir / "failsafe.json").write_text(jsonio.dumps({"floor": floor, "summary": summary, "rows": rows}, indent=1))
    print(f"failsafe: {summary['heard']} of {summary['stops']} stops answered with a failsafe; heard after "
          f"p50 {summary['delay_p50_ms']:.1f} / p90 {summary['delay_p90_ms']:.1f} / max {summary['delay_max_ms']:.1f} "
          f"ms, {summary['within_40_ms']} within 40 ms; wrote {out_dir / 'failsafe.json'}")
    return 0 if summary["heard"] == summary["stops"] else 1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--only", choices=["realtime", "lockstep"], help="one part only")
    parser.add_argument("--duration", type=float, default=60.0, help="real-time flight per controller [s]")
    parser.add_argument("--controllers", nargs="+", default=["mpc", "pid"], choices=["mpc", "pid"])
    parser.add_argument("--soak", action="store_true", help="the 10-minute soak instead")
    parser.add_argument("--soak-duration", type=float, default=600.0, help="soak flight [s]")
    parser.add_argument("--failsafe", action="store_true", help="the failsafe latency instead")
    parser.add_argument("--levers", action="store_true",
                        help="the scheduling levers (niceness, SCHED_FIFO, CPU pinning, Rerun off, "
                             "batched logging) instead, MPC")
    parser.add_argument("--fifo-priority", type=int, default=0,
                        help="soak: simulator (P + 1) and controller (P) under SCHED_FIFO; 0: off")
    parser.add_argument("--pin-cpus", action="store_true", help="soak: the control path on the last CPU")
    parser.add_argument("--logging-wake-period", type=float, default=0.0,
                        help="soak: the recorder and the Rerun bridge read in batches every this many s; 0: off")
    parser.add_argument("--failsafe-rounds", type=int, default=4, help="simulator/controller pairs started")
    parser.add_argument("--failsafe-stops", type=int, default=5, help="simulator stops per pair")
    parser.add_argument("--floor-duration", type=float, default=30.0, help="the bare-loop probe [s]")
    parser.add_argument("--rss-bound-mb", type=float, default=20.0, help="allowed RSS growth per node [MB]")
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent.parent / "bench_out" / "realtime")
    args = parser.parse_args()
    if args.duration < 10 or args.soak_duration < 180:
        parser.error("--duration must be >= 10 s and --soak-duration >= 180 s (the soak compares minutes)")
    args.out.mkdir(parents=True, exist_ok=True)
    try:
        if args.soak:
            return bench_soak(args, args.out)
        if args.failsafe:
            return bench_failsafe(args, args.out)
        if args.levers:
            return bench_levers(args, args.out)
        if args.only in (None, "realtime"):
            bench_realtime(args, args.out)
        if args.only in (None, "lockstep"):
            bench_lockstep(args, args.out)
    except RunError as exc:
        print(f"bench_realtime: the run failed: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("bench_realtime: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
