"""The host's steal time, read from inside the VM: the kernel's per-CPU accounting in /proc/stat of
the time the host ran something else while a vCPU had work (the benchmarks' view of a host that
preempts its VM; scripts/bench_realtime.py, scripts/bench_standby.py)."""
from __future__ import annotations

import os

import numpy as np

PERIOD_S = 0.01   # the control period the windows around a miss are counted in [s]
# a host stealing less of the control CPU's runnable time [%] is "quiet": the real-time targets are
# then the stack's own (README, real time)
QUIET_STEAL_PCT = 1.0


def read_cpu_times(path: str = "/proc/stat") -> np.ndarray:
    """Per CPU [steal, idle] [s] since boot, the kernel's accounting (USER_HZ ticks): steal is time
    the host ran something else while this vCPU had work, the VM's preemption seen from inside.
    NaN where the file cannot be read (no /proc)."""
    rows = []
    try:
        with open(path, "rb") as f:
            f.readline()                                 # the all-CPU line
            for line in f:
                if not line.startswith(b"cpu"):
                    break
                fields = line.split()
                rows.append((int(fields[8]) if len(fields) > 8 else 0, int(fields[4])))
    except OSError:
        return np.full((os.cpu_count() or 1, 2), np.nan)
    return np.array(rows, dtype=float) / os.sysconf("SC_CLK_TCK")


def host_steal(stamps: np.ndarray, cpu_times: np.ndarray, window: tuple[float, float], cpus: list[int],
               missed: np.ndarray, before_s: float = 2 * PERIOD_S, after_s: float = PERIOD_S) -> dict:
    """The host's steal over ``window`` (t0, t1) [perf_counter s] on ``cpus`` from cpu_times
    (read_cpu_times) sampled at ``stamps``: its share of those CPUs' runnable time (steal + busy),
    the share of ticks with steal within [t - before_s, t + after_s], and how many of the stack's
    misses at times ``missed`` have steal there (the host's, or at least not only the stack's)."""
    inside = (stamps >= window[0]) & (stamps <= window[1])
    if inside.sum() < 2 or not np.isfinite(cpu_times).all():
        return {"control_steal_pct": float("nan"), "steal_tick_share_pct": float("nan"), "misses_at_steal": 0}
    t, times = stamps[inside], cpu_times[inside][:, cpus, :]
    total = times[:, :, 0].sum(axis=1)                   # cumulative steal of those CPUs [s]

    def stolen(at: np.ndarray) -> np.ndarray:
        lo = np.clip(np.searchsorted(t, at - before_s, side="right") - 1, 0, len(t) - 1)
        hi = np.clip(np.searchsorted(t, at + after_s), 0, len(t) - 1)
        return total[hi] - total[lo] > 0

    return {"control_steal_pct": steal_over(times[0], times[-1], t[-1] - t[0]),
            "steal_tick_share_pct": float(100.0 * np.mean(stolen(t))),
            "misses_at_steal": int(np.sum(stolen(np.asarray(missed, dtype=float))))}


def steal_over(before: np.ndarray, after: np.ndarray, span_s: float) -> float:
    """The steal between two read_cpu_times readings span_s apart as a share [%] of all CPUs'
    runnable time (steal + busy) in between; NaN where either reading is NaN."""
    if not (np.isfinite(before).all() and np.isfinite(after).all()) or span_s <= 0:
        return float("nan")
    steal, idle = float(np.sum(after[:, 0] - before[:, 0])), float(np.sum(after[:, 1] - before[:, 1]))
    runnable = len(before) * span_s - idle
    return 100.0 * steal / runnable if runnable > 0 else 0.0
