"""The real-time benchmark's floor probe beside a run (scripts/bench_realtime.py): the probe
process reports its ticks and stalls, and the stack's misses are set beside its stalls on the
same monotonic clock."""
import subprocess
import sys
import time

import numpy as np
import pytest
from sixton_bench import realtime_common as bench_realtime


def timing_rows(latencies_s, period_s=0.01):
    """Simulator timing rows (sequence, wall_s, latency_s, compute_s): one step per period."""
    n = len(latencies_s)
    return np.column_stack([np.arange(n), period_s * np.arange(n), latencies_s, np.full(n, 1e-4)])


def test_misses_are_set_beside_the_probes_stalls_on_the_shared_clock():
    latency = np.full(1000, 0.002)
    latency[:3] = np.nan            # before the first answer: not misses
    latency[[100, 500, 900]] = np.nan
    origin = 1000.0                 # wall_s counts from here on the monotonic clock
    # the probe stalled 15 ms after step 100 and 200 ms after step 900; nothing near step 500
    stalls = np.array([origin + 1.015, origin + 9.2])
    out = bench_realtime.stack_misses_at_floor_stalls(timing_rows(latency), origin, stalls)
    assert out == {"stack_misses": 3, "stack_misses_at_floor_stalls": 1}
    # the same stalls on another clock origin explain nothing
    assert bench_realtime.stack_misses_at_floor_stalls(timing_rows(latency), 0.0, stalls)[
        "stack_misses_at_floor_stalls"] == 0
    assert bench_realtime.stack_misses_at_floor_stalls(timing_rows(latency), origin, np.zeros(0))[
        "stack_misses_at_floor_stalls"] == 0


def test_the_probe_beside_a_run_counts_its_ticks_in_its_own_process(tmp_path):
    probe = bench_realtime.FloorBeside(tmp_path / "floor.npy")
    started = time.perf_counter()
    probe.start()
    time.sleep(1.0)
    start, wakes, fifo, cpu_times = probe.stop()
    stopped = time.perf_counter()
    # every period of its life is a tick (late ones too); the process start takes part of the second
    assert 20 <= len(wakes) <= (stopped - started) / bench_realtime.PERIOD_S + 1
    assert started <= start and np.all(np.diff(wakes) > 0) and wakes[-1] <= stopped
    out = bench_realtime.floor_figures(start, wakes)
    # under SCHED_FIFO exactly where this machine permits it
    permitted = subprocess.run([sys.executable, "-c", "import os; os.sched_setscheduler(0, os.SCHED_FIFO, "
                                f"os.sched_param({bench_realtime.FLOOR_PROBE_FIFO_PRIORITY}))"]).returncode == 0
    assert fifo == permitted
    assert out["steps"] == len(wakes) and out["period_p50_ms"] == pytest.approx(10.0, abs=2.0)
    # the CPUs' steal and idle times at every wake, never decreasing
    assert cpu_times.shape == (len(wakes), len(bench_realtime.read_cpu_times()), 2)
    assert np.isfinite(cpu_times).all() and np.all(np.diff(cpu_times, axis=0) >= 0)


def test_the_floor_beside_a_flight_counts_only_the_flights_window():
    # a probe 30 s long whose ticks stalled (30 ms late) in its first second, when the nodes start
    start = 500.0
    due = start + 0.01 * np.arange(1, 3001)
    wakes = due + 1e-4
    wakes[50:53] = due[52] + 0.030
    origin = start + 2.0                     # the flight's steps start 2 s into the probe
    latency = np.full(2000, 0.002)
    latency[1000] = np.nan                   # one miss, 12 s into the probe: the probe stalled there too
    wakes[1199] = due[1199] + 0.015
    out = bench_realtime.floor_beside_flight(start, wakes, True, timing_rows(latency), origin)
    assert out["deadline_misses"] == 1 and out["steps"] == 2000 and out["fifo"]
    assert out["stack_misses"] == 1 and out["stack_misses_at_floor_stalls"] == 1
    whole = bench_realtime.floor_figures(start, wakes)
    assert whole["deadline_misses"] == 4      # what the start-up's stall would have added


def test_a_run_is_judged_against_the_floor_beside_it():
    row = {"deadline_misses": 2, "miss_rate_pct": 0.05, "latency_p99_ms": 1.5, "latency_max_ms": 4.0}
    assert bench_realtime.judge(dict(row), 0.0).startswith("WORSE")   # a quiet floor: misses are the stack's
    assert bench_realtime.judge(dict(row), 0.05) == "met"
    # a host that steals is named in the verdict, which stays a miss
    stolen = {**row, "control_steal_pct": 40.0, "misses_at_steal": 2}
    assert bench_realtime.judge(dict(stolen), 0.0) == ("WORSE THAN THE TARGETS (misses above the floor's; the host "
                                                       "stole 40.0 % of the control CPU's runnable time, 2 of the 2 "
                                                       "misses at steal)")
    assert bench_realtime.judge(dict(stolen), 0.05) == "met"


def test_the_hosts_steal_is_set_beside_the_misses_on_the_control_cpu():
    # two CPUs sampled every 10 ms for 10 s; the host steals 30 ms on CPU 1 at 4.0 s and 20 ms on
    # CPU 0 at 7.0 s; CPU 1 is busy half the time, CPU 0 idle but for the steal
    stamps = 100.0 + 0.01 * np.arange(1000)
    times = np.zeros((1000, 2, 2))
    times[:, 0, 1] = 0.01 * np.arange(1000)              # CPU 0: idle the whole time...
    times[700:, 0, 1] -= 0.02                            # ...but for the 20 ms stolen
    times[700:, 0, 0] = 0.02
    times[:, 1, 1] = 0.005 * np.arange(1000)             # CPU 1: idle half of each tick
    times[400:, 1, 0] = 0.03
    missed = np.array([104.005, 107.0, 109.0])           # at CPU 1's steal, at CPU 0's, at neither
    on_1 = bench_realtime.host_steal(stamps, times, (100.0, 110.0), [1], missed)
    assert on_1["misses_at_steal"] == 1
    assert on_1["control_steal_pct"] == pytest.approx(100 * 0.03 / (9.99 - 0.005 * 999), rel=1e-6)
    assert 0 < on_1["steal_tick_share_pct"] < 1             # 3-4 ticks of 1000 see that steal
    both = bench_realtime.host_steal(stamps, times, (100.0, 110.0), [0, 1], missed)
    assert both["misses_at_steal"] == 2
    # outside the window nothing is counted; without readable CPU times, no figure
    assert bench_realtime.host_steal(stamps, times, (100.0, 103.0), [1], missed)["misses_at_steal"] == 0
    blind = bench_realtime.host_steal(stamps, np.full_like(times, np.nan), (100.0, 110.0), [1], missed)
    assert np.isnan(blind["control_steal_pct"]) and blind["misses_at_steal"] == 0


def test_steal_over_a_run_is_a_share_of_the_cpus_runnable_time():
    from sixton_orchestration.host_steal import steal_over

    before = np.array([[1.0, 100.0], [2.0, 200.0]])          # [steal, idle] [s] per CPU
    after = np.array([[1.5, 108.0], [2.5, 206.0]])           # 10 s later: 1 s stolen, 14 s idle
    assert steal_over(before, after, 10.0) == pytest.approx(100 * 1.0 / (20.0 - 14.0))
    assert np.isnan(steal_over(np.full_like(before, np.nan), after, 10.0))
    assert steal_over(before, before, 10.0) == 0.0
