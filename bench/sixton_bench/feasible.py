#!/usr/bin/env python3
"""The feasible envelope (tilt against battery voltage and climb) and flights along its edge.

Envelope: sixton_core.vehicle.feasible_tilt_rad, the largest combined tilt (cos = cos(roll)
cos(pitch)) at which the six rotors within their eq. 1 limits, through the battery map, still
lift m (g + a) + k_z v |v| with the attitude held; once holding the yaw (zero yaw torque: the
upper and lower rotors' drag torques cancel) and once giving it up (any yaw torque). Over 11.9-14 V
for steady climbs of 0, 2, 5 and 10 m/s and for an upward acceleration at hover.

Edge flights, in process (sixton_orchestration/inprocess.py), both controllers as shipped: from
the ground to 8 m, then down to 2 m at t = 11 s, 22 s in all; the altitude reference shaped to
EDGE_CLIMB_MPS and EDGE_ACCEL_MPS2 (second-order shaper), no wind, the battery held at 11.9, 12.5
and 13.2 V; the tilt set-point from t = 0, split equally over roll (+) and pitch (-), yaw 0.
Per voltage four set-points:
  - level: tilt 0, each law's own altitude tracking on this profile (for comparison);
  - inside_yaw_held: 0.05 rad inside the edge with the yaw held, at the reference's most demanding
    moment (climbing at EDGE_CLIMB_MPS while still accelerating at EDGE_ACCEL_MPS2);
  - inside: 0.05 rad inside the edge with the yaw given up, at that moment: the altitude can be
    tracked only by giving up yaw torque there;
  - outside: 0.1 rad beyond the edge with the yaw given up at hover (the flight's holds at 8 m and
    2 m, its least demanding phase): no law can hold tilt and altitude together there.
Figures per flight: ground contacts after lift-off (the vehicle first above LIFTED_M, as
sixton_tools.report.envelope_metrics), the largest altitude loss against the shaped reference
after lift-off (and when), the lowest altitude once the reference has reached the top (the hold,
the descent and the hold at the bottom: the reference asks >= EDGE_BOTTOM_M throughout), the
combined tilt reached (median after 3 s, and lowest), the largest yaw error after 3 s.
Verdict: altitude kept = no ground contact and a loss within ALTITUDE_LOSS_TOL_M; tilt held =
the tilt reached within TILT_TOL_RAD of the set-point. Level and inside must keep altitude and
hold tilt; outside must keep altitude (giving up tilt: what the rotors cannot lift).

  scripts/bench_feasible.py [--out bench_out] [--no-flights]

Writes bench_out/feasible_envelope.json and bench_out/feasible_envelope.png; prints the table.
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

from sixton_bench import harness
from sixton_bench.results_sections.flight import feasible_edge_table

VOLTAGES_V = tuple(round(float(v), 3) for v in np.linspace(11.9, 14.0, 43))
CLIMBS_MPS = (0.0, 2.0, 5.0, 10.0)
HOVER_ACCEL_MPS2 = 2.0            # the acceleration curve: at hover, accelerating upwards
KEY_VOLTAGES_V = (11.9, 12.5, 14.0)
YAW_MODES = {"held": 0.0, "given_up": None}   # yaw_torque_reserve_nm of each
EDGE_VOLTAGES_V = (11.9, 12.5, 13.2)
EDGE_CLIMB_MPS, EDGE_ACCEL_MPS2 = 2.0, 0.5
EDGE_TOP_M, EDGE_BOTTOM_M, EDGE_DESCENT_S, EDGE_DURATION_S = 8.0, 2.0, 11.0, 22.0
INSIDE_RAD, OUTSIDE_RAD = 0.05, 0.1
ALTITUDE_LOSS_TOL_M, TILT_TOL_RAD = 0.5, 0.03
TILT_WINDOW_START_S = 3.0
LIFTED_M = 0.3                    # lifted off: first this high [m] (sixton_tools.report.envelope_metrics)


def envelope(vehicle) -> dict:
    from sixton_core.vehicle import feasible_tilt_rad

    weight = vehicle.mass_kg * vehicle.gravity_mps2
    cases = [(c, 0.0) for c in CLIMBS_MPS] + [(0.0, HOVER_ACCEL_MPS2), (EDGE_CLIMB_MPS, EDGE_ACCEL_MPS2)]
    curves = [{"yaw": yaw, "climb_rate_mps": climb, "vertical_accel_mps2": accel,
               "tilt_rad": [feasible_tilt_rad(vehicle, v, climb, accel, reserve) for v in VOLTAGES_V]}
              for yaw, reserve in YAW_MODES.items() for climb, accel in cases]
    thrust = {yaw: [vehicle.max_thrust_n(v, reserve) / weight for v in VOLTAGES_V]
              for yaw, reserve in YAW_MODES.items()}
    key = {f"{v:g}": {yaw: feasible_tilt_rad(vehicle, v, 0.0, 0.0, reserve) for yaw, reserve in YAW_MODES.items()}
           for v in KEY_VOLTAGES_V}
    for v in KEY_VOLTAGES_V:
        key[f"{v:g}"].update({f"max_thrust_per_weight_{yaw}": vehicle.max_thrust_n(v, reserve) / weight
                              for yaw, reserve in YAW_MODES.items()})
    return {"voltages_v": list(VOLTAGES_V), "curves": curves, "max_thrust_per_weight": thrust, "climb_0": key}


def axis_angle(tilt_rad: float) -> float:
    """Roll = pitch magnitude [rad] whose combined tilt is tilt_rad: cos(a)^2 = cos(tilt)."""
    return math.acos(math.sqrt(math.cos(tilt_rad)))


def edge_setpoints(vehicle, voltage: float) -> list[dict]:
    from sixton_core.vehicle import feasible_tilt_rad

    held = feasible_tilt_rad(vehicle, voltage, EDGE_CLIMB_MPS, EDGE_ACCEL_MPS2, YAW_MODES["held"])
    free = feasible_tilt_rad(vehicle, voltage, EDGE_CLIMB_MPS, EDGE_ACCEL_MPS2, YAW_MODES["given_up"])
    hover = feasible_tilt_rad(vehicle, voltage, 0.0, 0.0, YAW_MODES["given_up"])
    return [{"point": "level", "edge_rad": None, "tilt_rad": 0.0, "must": "hold tilt and altitude"},
            {"point": "inside_yaw_held", "edge_rad": held, "tilt_rad": held - INSIDE_RAD,
             "must": "hold tilt and altitude"},
            {"point": "inside", "edge_rad": free, "tilt_rad": free - INSIDE_RAD, "must": "hold tilt and altitude"},
            {"point": "outside", "edge_rad": hover, "tilt_rad": hover + OUTSIDE_RAD,
             "must": "keep altitude, give up tilt"}]


def edge_scenario(controller: str, tilt_rad: float, voltage: float) -> scenarios.Scenario:
    a = axis_angle(tilt_rad)
    return scenarios.parse({
        "description": f"feasible-envelope edge: combined tilt {tilt_rad:.3f} rad, {voltage} V",
        "controller": controller, "duration_s": EDGE_DURATION_S,
        "setpoints": [{"time_s": 0.0, "roll": a, "pitch": -a, "yaw": 0.0, "altitude": EDGE_TOP_M},
                      {"time_s": EDGE_DESCENT_S, "roll": a, "pitch": -a, "yaw": 0.0, "altitude": EDGE_BOTTOM_M}],
        "disturbances": {"battery": [[0.0, voltage]], "wind_up": [[0.0, 0.0]]},
        "shaper": {"mode": "second_order", "rate_limits": [1.0, 1.0, 1.0, EDGE_CLIMB_MPS],
                   "acceleration_limits": [5.0, 5.0, 5.0, EDGE_ACCEL_MPS2]}}, f"edge_{controller}")


def edge_figures(data, tilt_sp: float) -> dict:
    from sixton_tools.report import envelope_metrics

    st, ref = data.state, data.reference["altitude"]
    h = st["altitude"]
    env = envelope_metrics(data)

    def first(mask) -> int:
        index = np.flatnonzero(mask)
        return int(index[0]) if len(index) else len(h)

    lifted, top = first(h > LIFTED_M), first(ref >= EDGE_TOP_M - 1e-6)
    loss = ref[lifted:] - h[lifted:]
    tilt = np.arccos(np.clip(np.cos(st["roll"]) * np.cos(st["pitch"]), -1.0, 1.0))
    window = st.t >= TILT_WINDOW_START_S
    yaw_error = np.abs(np.remainder(st["yaw"] - data.reference["yaw"] + math.pi, 2 * math.pi) - math.pi)
    reached = float(np.median(tilt[window]))
    worst = float(loss.max()) if len(loss) else None
    kept = bool(worst is not None and env["ground_contacts"] == 0 and worst <= ALTITUDE_LOSS_TOL_M)
    return {"ground_contacts": int(env["ground_contacts"]),
            "lowest_altitude_m": float(h[top:].min()) if top < len(h) else None,
            "altitude_loss_m": worst, "altitude_loss_at_s": float(st.t[lifted + int(np.argmax(loss))]) if len(loss)
            else None, "tilt_reached_rad": reached, "tilt_lowest_rad": float(tilt[window].min()),
            "yaw_error_max_rad": float(yaw_error[window].max()),
            "altitude_kept": kept, "tilt_held": bool(reached >= tilt_sp - TILT_TOL_RAD)}


def fly_edge(vehicle) -> list[dict]:
    rows = []
    for voltage in EDGE_VOLTAGES_V:
        for sp in edge_setpoints(vehicle, voltage):
            for controller in ("mpc", "pid"):
                data = inprocess.fly(edge_scenario(controller, sp["tilt_rad"], voltage), vehicle=vehicle)
                fig = edge_figures(data, sp["tilt_rad"])
                ok = fig["altitude_kept"] and (fig["tilt_held"] or sp["point"] == "outside")
                rows.append({"controller": controller, "voltage_v": voltage, **sp,
                             "tilt_axis_rad": axis_angle(sp["tilt_rad"]), **fig, "verdict": bool(ok)})
                print(f"\r{len(rows)} flights", end="", flush=True)
    print()
    return rows


def plot(env: dict, rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    v = np.array(env["voltages_v"])
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
    titles = {"held": "yaw held (zero yaw torque)", "given_up": "yaw given up (any yaw torque)"}
    colours = dict(zip(CLIMBS_MPS, ("C0", "C1", "C2", "C3"), strict=True))
    for ax, yaw in zip(axes, YAW_MODES, strict=True):
        for c in (c for c in env["curves"] if c["yaw"] == yaw):
            tilt = np.array([np.nan if t is None else t for t in c["tilt_rad"]])
            if (c["climb_rate_mps"], c["vertical_accel_mps2"]) == (EDGE_CLIMB_MPS, EDGE_ACCEL_MPS2):
                ax.plot(v, tilt, color="m", ls=(0, (1, 1)), label=f"edge flights' climb: {EDGE_CLIMB_MPS:g} m/s, "
                        f"accelerating {EDGE_ACCEL_MPS2:g} m/s^2 up")
            elif c["vertical_accel_mps2"]:
                ax.plot(v, tilt, color="k", ls="--", label=f"hover, accelerating {c['vertical_accel_mps2']:g} m/s^2 up")
            else:
                feasible = ~np.isnan(tilt)
                where = ("" if feasible.all() else " (nowhere)" if not feasible.any()
                         else f" (only from {v[feasible][0]:g} V)")
                ax.plot(v, tilt, color=colours[c["climb_rate_mps"]], marker="o" if feasible.sum() < 3 else None,
                        label=f"climb {c['climb_rate_mps']:g} m/s{where}")
        ax.axhline(math.pi / 4, color="grey", ls=":", lw=1.2, label="soft limit pi/4 (one axis)")
        ax.axhline(math.pi / 3, color="grey", ls="-.", lw=1.0, label="both axes at pi/4 (pi/3)")
        flown = [r for r in rows if r["controller"] == "mpc" and r["point"] != "level"
                 and (r["point"] != "inside_yaw_held") == (yaw == "given_up")]
        if flown:
            ax.scatter([r["voltage_v"] for r in flown], [r["tilt_rad"] for r in flown], marker="x", color="m",
                       zorder=5, label="edge flights' set-points")
        ax.set_xlabel("battery voltage [V]")
        ax.set_title(titles[yaw], fontsize=10)
        ax.grid(alpha=0.3)
        ax.set_xlim(v[0] - 0.05, v[-1] + 0.05)
    axes[0].set_ylabel("largest combined tilt [rad]: cos = cos(roll) cos(pitch)")
    axes[0].set_ylim(0.0, 1.15)
    for ax in axes:
        ax.legend(fontsize=6.5, loc="lower right")
    fig.suptitle("Feasible envelope: the rotors within eq. 1 limits lift m (g + a) + drag(climb) "
                 "(sixton_core.vehicle.feasible_tilt_rad)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--no-flights", action="store_true", help="the envelope only (a second)")
    args = parser.parse_args()
    from sixton_core.vehicle import load_vehicle

    vehicle = load_vehicle()
    env = envelope(vehicle)
    for v, figures in env["climb_0"].items():
        print(f"{v} V, hover: largest combined tilt {figures['held']:.3f} rad with the yaw held "
              f"({figures['max_thrust_per_weight_held']:.3f} x weight), {figures['given_up']:.3f} rad giving it up "
              f"({figures['max_thrust_per_weight_given_up']:.3f} x weight)")
    started = time.perf_counter()
    rows = [] if args.no_flights else fly_edge(vehicle)
    print(f"{len(rows)} edge flights in {time.perf_counter() - started:.0f} s")
    if rows:
        print("\n".join(feasible_edge_table(rows)))
    out = Path(args.out)
    out.mkdir(exist_ok=True)
    plot(env, rows, out / "feasible_envelope.png")
    payload = {"envelope": env,
               "edge": {"voltages_v": list(EDGE_VOLTAGES_V), "climb_mps": EDGE_CLIMB_MPS,
                        "accel_mps2": EDGE_ACCEL_MPS2, "top_m": EDGE_TOP_M, "bottom_m": EDGE_BOTTOM_M,
                        "descent_at_s": EDGE_DESCENT_S, "duration_s": EDGE_DURATION_S, "inside_rad": INSIDE_RAD,
                        "outside_rad": OUTSIDE_RAD, "altitude_loss_tol_m": ALTITUDE_LOSS_TOL_M,
                        "tilt_tol_rad": TILT_TOL_RAD, "tilt_window_start_s": TILT_WINDOW_START_S,
                        "flights": rows},
               "plot": "bench_out/feasible_envelope.png"}
    harness.write_json(out / "feasible_envelope.json", payload)
    print(f"wrote {out / 'feasible_envelope.json'} and {out / 'feasible_envelope.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
