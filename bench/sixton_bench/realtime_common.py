"""What the real-time benchmarks share (realtime, levers, lockstep, soak, failsafe): flying a
scenario through the DDS stack with the timing log, the machine's floor beside it (a bare 100 Hz
loop and the host's steal), the per-node CPU and RSS sampler, and the tables' rows."""
from __future__ import annotations

import argparse
import os
import sys
import threading
import time
from pathlib import Path

import numpy as np
import psutil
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


def realtime_parser(doc: str) -> argparse.ArgumentParser:
    """The real-time benchmarks' one command line (realtime, levers, lockstep, soak, failsafe):
    ``doc``'s first paragraph its description, the whole its epilog."""
    from sixton_bench.harness import OUT

    parser = argparse.ArgumentParser(description=doc.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=doc)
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
    parser.add_argument("--out", type=Path, default=OUT / "realtime")
    return parser


def parsed(parser: argparse.ArgumentParser) -> argparse.Namespace:
    """The arguments, their ranges checked (a parser error naming the option)."""
    args = parser.parse_args()
    if args.duration < 10 or args.soak_duration < 180:
        parser.error("--duration must be >= 10 s and --soak-duration >= 180 s (the soak compares minutes)")
    args.out.mkdir(parents=True, exist_ok=True)
    return args


def guarded(bench, args) -> int:
    """bench(args, args.out)'s exit code; a failed run 1 and an interrupt 130, each said."""
    try:
        return bench(args, args.out) or 0
    except RunError as exc:
        print(f"bench_realtime: the run failed: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("bench_realtime: interrupted", file=sys.stderr)
        return 130


def main_of(bench, doc: str) -> int:
    """A real-time benchmark module's command: the shared options, then ``bench``."""
    return guarded(bench, parsed(realtime_parser(doc)))
