"""Static report of one or more runs: PNG figures in the paper's style (states against dashed
references, the six MVs; MPC beside the baseline when both ran) and a metrics table (rise and
settling time, overshoot, steady-state error per channel, soft and hard limit violations, solver
iterations and solve-time percentiles beside the cap and GPAD's certified bound), as Markdown and
JSON."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from sixton_core import jsonio
from sixton_core.angles import unwrap, unwrap_near, wrap_angle
from sixton_core.control_result import iteration_bound_text

from .run_data import RunData, load_run

CHANNELS = (("roll", "rad"), ("pitch", "rad"), ("yaw", "rad"), ("altitude", "m"))


@dataclass
class ChannelMetrics:
    target: float
    rise_time_s: float          # 10 % -> 90 % of the step from the initial value (nan if never)
    settling_time_s: float      # last entry into +-2 % (of the step, at least 0.01) band (nan if never)
    overshoot_pct: float        # beyond the target, % of the step
    steady_state_error: float   # mean |error| over the last 2 s [rad or m]
    iae: float = math.nan       # integral of |set-point - value| over the run [rad s or m s]
    disturbance_deviation: float = math.nan  # largest |set-point - value| while wind or battery change [rad or m]


@dataclass
class RunMetrics:
    run: str
    controller: str
    solver: str
    duration_s: float
    channels: dict
    soft_limit_violation: dict  # worst |phi|, |theta| beyond pi/4 [rad], h below 0 [m]
    hard_limit_violation: float  # worst MV beyond its eq. 1 bound [(RPS)^2], 0 if none
    iterations_p50: float
    iterations_p99: float
    iterations_max: float
    polish_steps_p99: float     # working-row changes of GPAD's exact finish per step (nan: older bags)
    polish_steps_max: float
    solve_time_p50_us: float
    solve_time_p99_us: float
    solve_time_max_us: float
    failsafe_steps: int
    iteration_limit: int        # the solver's cap (0: no solver)
    iteration_bound: int        # GPAD's certified bound over the operating envelope (0: none)
    certified_steps_pct: float  # steps inside that envelope [%] (nan without a bound)
    envelope: dict = None       # constraint-envelope figures (envelope_metrics)


def channel_metrics(t: np.ndarray, y: np.ndarray, target: float) -> ChannelMetrics:
    y0 = y[0]
    step = target - y0
    if abs(step) < 1e-9:
        return ChannelMetrics(target, 0.0, 0.0, 0.0, float(np.mean(np.abs(y[t >= t[-1] - 2.0] - target))))
    progress = (y - y0) / step
    try:
        t10 = t[np.argmax(progress >= 0.1)] if np.any(progress >= 0.1) else math.nan
        t90 = t[np.argmax(progress >= 0.9)] if np.any(progress >= 0.9) else math.nan
    except ValueError:
        t10 = t90 = math.nan
    band = max(0.02 * abs(step), 0.01)
    outside = np.abs(y - target) > band
    if not outside[-1]:
        last_out = np.where(outside)[0]
        settling = float(t[last_out[-1] + 1] - t[0]) if len(last_out) else 0.0
    else:
        settling = math.nan
    overshoot = max(0.0, float(np.max(progress) - 1.0)) * 100.0
    sse = float(np.mean(np.abs(y[t >= t[-1] - 2.0] - target)))
    return ChannelMetrics(target, float(t90 - t10), settling, overshoot, sse)


TILT_LIMIT_RAD = math.pi / 4  # eq. 2a-b


def setpoint_at(data: RunData, key: str) -> np.ndarray:
    """The raw set-point in force at each state time (the last one published at or before it)."""
    sp, t = data.setpoint, data.state.t
    if not len(sp):
        return np.full(len(t), data.reference[key][-1])
    index = np.searchsorted(sp.t, t + 1e-9, side="right") - 1
    return sp[key][np.maximum(index, 0)]


def disturbance_window(data: RunData, after_s: float = 5.0) -> np.ndarray:
    """Mask of the states from the first change of wind or battery to after_s past the last one."""
    st = data.state
    changing = np.zeros(len(st.t), dtype=bool)
    for key in ("wind_up", "battery_voltage"):
        if key in st.values:
            changing[1:] |= np.abs(np.diff(st[key])) > 1e-12
    if not changing.any():
        return changing
    index = np.where(changing)[0]
    return (st.t >= st.t[index[0]] - 1e-9) & (st.t <= st.t[index[-1]] + after_s)


def true_heading(data: RunData) -> np.ndarray:
    """The heading [rad, (-pi, pi]] of the recorded orientation quaternion (x, y, z, w; world
    ENU, ZYX Euler yaw), or the measured yaw where the run has no orientation."""
    q = data.state.values.get("orientation_xyzw")
    if q is None or not len(q) or not np.all(np.isfinite(q)):
        return data.state["yaw"]
    x, y, z, w = (np.asarray(q, dtype=float)[:, i] for i in range(4))
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def yaw_travel(data: RunData) -> tuple[float, float]:
    """(travelled, shortest) [rad]: the heading's flown travel (each step's change taken the short
    way round) and the shortest path through the set-point sequence from the initial heading
    (each set-point change the short way round). The heading is the true one (the recorded
    orientation quaternion) where the run has it: the measured yaw's noise would add its own
    travel every step."""
    yaw = true_heading(data)
    if not len(yaw):
        return 0.0, 0.0
    targets = data.setpoint["yaw"] if len(data.setpoint) else data.reference["yaw"][-1:]
    program = np.concatenate([yaw[:1], targets])
    return (float(np.sum(np.abs(wrap_angle(np.diff(yaw))))),
            float(np.sum(np.abs(wrap_angle(np.diff(program))))))


def envelope_metrics(data: RunData, limit_rad: float = TILT_LIMIT_RAD) -> dict:
    """Figures of the constraint envelope: tilt beyond the soft limit (largest excess [rad], time
    beyond it [s], time beyond limit + 0.02 rad [s]), the lowest altitude after take-off [m],
    ground contacts after take-off, steps with a rotor command at a hard limit, the tilt-channel
    IAE against the set-points clipped to the limit [rad s], and the yaw travel beside the
    shortest path through the set-points [rad] (yaw_travel)."""
    st = data.state
    dt = float(np.median(np.diff(st.t))) if len(st.t) > 1 else 0.01
    tilt = np.maximum(np.abs(st["roll"]), np.abs(st["pitch"]))
    airborne = np.where(st["altitude"] > 0.3)[0]
    after = airborne[0] if len(airborne) else len(st.t)
    on_ground = np.asarray(st.values.get("on_ground", np.zeros(len(st.t))), dtype=bool)
    touch = int(np.sum(on_ground[after:] & ~np.r_[False, on_ground[after:-1]])) if after < len(st.t) else 0
    from sixton_core.vehicle import VehicleParams, default_params_path

    lo, hi = VehicleParams.from_yaml(default_params_path()).mv_limits()
    mv = data.command["mv"]
    at_limit = np.any((mv <= lo + 1e-6 * (hi - lo)) | (mv >= hi - 1e-6 * (hi - lo)), axis=1) if len(mv) else []
    travelled, shortest = yaw_travel(data)
    return {"tilt_beyond_limit_rad": float(max(0.0, tilt.max() - limit_rad)),
            "time_beyond_limit_s": float(np.sum(tilt > limit_rad) * dt),
            "time_beyond_limit_tolerance_s": float(np.sum(tilt > limit_rad + 0.02) * dt),
            "lowest_altitude_after_takeoff_m": float(st["altitude"][after:].min()) if after < len(st.t) else math.nan,
            "ground_contacts": touch,
            "hard_limit_steps": int(np.sum(at_limit)),
            "tilt_iae_clipped": float(sum(np.sum(np.abs(np.clip(setpoint_at(data, k), -limit_rad, limit_rad)
                                                         - st[k])) * dt for k in ("roll", "pitch"))),
            "yaw_travel_rad": travelled, "yaw_shortest_rad": shortest}


def run_metrics(data: RunData, name: str) -> RunMetrics:
    from sixton_core.vehicle import VehicleParams, default_params_path

    st = data.state
    targets = {k: (data.setpoint[k][-1] if len(data.setpoint) else data.reference[k][-1]) for k, _ in CHANNELS}
    channels = {}
    for k, _ in CHANNELS:
        y, target = st[k], targets[k]
        if k == "yaw":
            # on the circle: the trace unwrapped, its target on the branch nearest the final heading
            y = unwrap(y)
            target = unwrap_near(target, y[-1])
        channels[k] = asdict(channel_metrics(st.t, y, target))
    window = disturbance_window(data)
    dt = float(np.median(np.diff(st.t))) if len(st.t) > 1 else 0.01
    for k, _ in CHANNELS:
        error = setpoint_at(data, k) - st[k]
        error = np.abs(wrap_angle(error) if k == "yaw" else error)
        channels[k]["iae"] = float(np.sum(error) * dt)
        channels[k]["disturbance_deviation"] = float(error[window].max()) if window.any() else math.nan
    lo, hi = VehicleParams.from_yaml(default_params_path()).mv_limits()
    mv = data.command["mv"]
    hard = float(max(0.0, np.max(mv - hi), np.max(lo - mv))) if len(mv) else 0.0
    soft = {"tilt_beyond_pi_4_rad": float(max(0.0, np.max(np.abs(st["roll"])) - math.pi / 4,
                                              np.max(np.abs(st["pitch"])) - math.pi / 4)),
            "altitude_below_0_m": float(max(0.0, -np.min(st["altitude"])))}
    its = data.status["iterations"] if len(data.status) else np.zeros(1)
    polish = data.status["polish_steps"] if len(data.status) else np.zeros(1)
    us = 1e6 * (data.status["solve_time"] if len(data.status) else np.zeros(1))
    return RunMetrics(run=name, controller=data.controller, solver=data.solver, duration_s=float(st.t[-1] - st.t[0]),
                      channels=channels, soft_limit_violation=soft, hard_limit_violation=hard,
                      iterations_p50=float(np.percentile(its, 50)), iterations_p99=float(np.percentile(its, 99)),
                      iterations_max=float(np.max(its)), polish_steps_p99=float(np.percentile(polish, 99)),
                      polish_steps_max=float(np.max(polish)), solve_time_p50_us=float(np.percentile(us, 50)),
                      solve_time_p99_us=float(np.percentile(us, 99)), solve_time_max_us=float(np.max(us)),
                      failsafe_steps=int(np.sum(data.status["failsafe_active"])) if len(data.status) else 0,
                      envelope=envelope_metrics(data), **certification(data))


def certification(data: RunData) -> dict:
    """The cap, the certified iteration bound, and how much of the run the bound covered."""
    def last(key: str) -> int:
        values = data.status[key] if len(data.status) else np.zeros(0)
        return int(values[-1]) if len(values) and np.isfinite(values[-1]) else 0  # nan: an older bag

    bound = last("iteration_bound")
    inside = data.status["within_certified_envelope"] if len(data.status) else np.zeros(0, dtype=bool)
    pct = 100.0 * float(np.mean(inside)) if bound and len(inside) else math.nan
    return {"iteration_limit": last("iteration_limit"), "iteration_bound": bound, "certified_steps_pct": pct}


def _figure(runs: list[tuple[str, RunData]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from sixton_core.vehicle import VehicleParams, default_params_path

    lo, hi = VehicleParams.from_yaml(default_params_path()).mv_limits()
    fig, axes = plt.subplots(5, len(runs), figsize=(6 * len(runs), 12), sharex=True, squeeze=False)
    for col, (name, d) in enumerate(runs):
        for row, (k, unit) in enumerate(CHANNELS):
            ax = axes[row][col]
            ax.plot(d.state.t, d.state[k], "b-", lw=1.2, label=k)
            if len(d.reference):
                ax.plot(d.reference.t, d.reference[k], "k--", lw=0.9, label="reference")
            ax.set_ylabel(f"{k} [{unit}]")
            ax.grid(alpha=0.3)
        ax = axes[4][col]
        for i in range(6):
            ax.plot(d.command.t, d.command["mv"][:, i], lw=0.8, label=f"MV{i + 1}")
        for v in (lo[0], hi[0], lo[1], hi[1]):
            ax.axhline(v, color="k", lw=0.5, ls=":")
        ax.set_ylabel("MV [(RPS)^2]")
        ax.set_xlabel("time [s]")
        ax.legend(ncol=3, fontsize=7)
        axes[0][col].set_title(f"{name} ({d.controller})")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _table(metrics: list[RunMetrics]) -> str:
    lines = ["| run | controller | channel | rise [s] | settling [s] | overshoot [%] | ss error | IAE | "
             "disturbance deviation |",
             "|---|---|---|---|---|---|---|---|---|"]
    for m in metrics:
        for k, c in m.channels.items():
            lines.append(f"| {m.run} | {m.controller} | {k} | {c['rise_time_s']:.2f} | {c['settling_time_s']:.2f} | "
                         f"{c['overshoot_pct']:.1f} | {c['steady_state_error']:.4f} | {c['iae']:.3f} | "
                         f"{c['disturbance_deviation']:.4f} |")
    lines += ["", "| run | hard limit violation [(RPS)^2] | tilt beyond pi/4 [rad] | h below 0 [m] | "
                  "iterations p50/p99/max | exact-finish row changes p99/max | cap / certified bound | "
                  "steps in certified envelope [%] | "
                  "solve time p50/p99/max [us] | failsafe steps |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for m in metrics:
        s = m.soft_limit_violation
        bound = f"{m.iteration_limit} / {iteration_bound_text(m.iteration_bound)}"
        inside = "-" if math.isnan(m.certified_steps_pct) else f"{m.certified_steps_pct:.1f}"
        lines.append(f"| {m.run} | {m.hard_limit_violation:.3g} | {s['tilt_beyond_pi_4_rad']:.3g} | "
                     f"{s['altitude_below_0_m']:.3g} | {m.iterations_p50:.0f}/{m.iterations_p99:.0f}/"
                     f"{m.iterations_max:.0f} | {m.polish_steps_p99:.0f}/{m.polish_steps_max:.0f} | {bound} | "
                     f"{inside} | {m.solve_time_p50_us:.0f}/"
                     f"{m.solve_time_p99_us:.0f}/{m.solve_time_max_us:.0f} | {m.failsafe_steps} |")
    lines += ["", "| run | largest tilt beyond pi/4 [rad] | time beyond [s] | beyond + 0.02 rad [s] | "
                  "lowest h after take-off [m] | ground contacts | steps at a hard limit | "
                  "yaw travel / shortest path [rad] |",
              "|---|---|---|---|---|---|---|---|"]
    for m in metrics:
        e = m.envelope
        lines.append(f"| {m.run} | {e['tilt_beyond_limit_rad']:.3f} | {e['time_beyond_limit_s']:.2f} | "
                     f"{e['time_beyond_limit_tolerance_s']:.2f} | {e['lowest_altitude_after_takeoff_m']:.2f} | "
                     f"{e['ground_contacts']} | {e['hard_limit_steps']} | "
                     f"{e['yaw_travel_rad']:.2f} / {e['yaw_shortest_rad']:.2f} |")
    return "\n".join(lines) + "\n"


def metrics_json(metrics: list[RunMetrics]) -> str:
    """metrics.json's text: standard JSON, a figure the run has not (nan) as null."""
    return jsonio.dumps([asdict(m) for m in metrics], indent=2)


def write_report(run_dirs: list[Path], out: Path | None = None) -> Path:
    """Figures and metrics of the runs into ``out`` (default: <first run>/report); returns it."""
    runs = [(Path(r).name, load_run(r)) for r in run_dirs]
    out = Path(out) if out else Path(run_dirs[0]) / "report"
    out.mkdir(parents=True, exist_ok=True)
    metrics = [run_metrics(d, name) for name, d in runs]
    _figure(runs, out / "states_and_mvs.png")
    (out / "metrics.md").write_text(_table(metrics))
    (out / "metrics.json").write_text(metrics_json(metrics))
    return out
