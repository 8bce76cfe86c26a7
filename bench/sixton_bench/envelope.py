#!/usr/bin/env python3
"""Envelope sweep: where each controller flies, over tilt set-point x battery voltage x climb.

Every grid point is one flight in process (sixton_orchestration/inprocess.py, the nodes' own
objects) from the ground: set-point roll = +tilt, pitch = -tilt (the eq. 7 pattern, both axes),
yaw pi/4, altitude = the climb, on a battery held at the given voltage from the start.

Success (stated here, used for every point and both controllers):
  - no ground contact after take-off (the gear touching again once h passed 0.3 m);
  - the soft tilt limit held: max(|roll|, |pitch|) <= pi/4 + 0.02 rad for the whole flight;
  - settled by the end: over the last 3 s, altitude within max(5 % of the climb,
    0.2 m) of its set-point, yaw within 0.05 rad, roll and pitch rates below 0.05 rad/s.
A controller may hold less tilt than asked where the asked tilt is beyond the soft limit or beyond
what the rotors can lift: that is the constraint handling under test, not a failure.

  scripts/bench_envelope.py [--quick] [--out bench_out]

Prints the share of the grid where the MPC succeeds and the PID does not, and the reverse;
writes bench_out/envelope.json and bench_out/envelope_*.png (a heat map per controller and the
difference, per climb size).
"""
from __future__ import annotations

import math
import sys
from multiprocessing import Pool
from pathlib import Path

import numpy as np
from sixton_orchestration import campaign, inprocess
from sixton_orchestration import scenario as scenarios

from sixton_bench import harness

TILTS_RAD = tuple(round(float(v), 2) for v in np.linspace(0.1, 1.2, 12))
VOLTAGES_V = (11.0, 12.0, 13.0, 14.0)
CLIMBS_M = (2.0, 10.0, 20.0)
DURATION_S = 20.0


def scenario_for(controller: str, tilt: float, voltage: float, climb: float) -> scenarios.Scenario:
    return scenarios.parse({
        "description": f"envelope sweep: tilt {tilt} rad, {voltage} V, climb {climb} m",
        "controller": controller, "duration_s": DURATION_S,
        "setpoints": [{"time_s": 0.0, "roll": tilt, "pitch": -tilt, "yaw": math.pi / 4, "altitude": climb}],
        "disturbances": {"battery": [[0.0, voltage]]}}, f"sweep_{controller}")


def success(data) -> dict:
    """The criteria of the module docstring for one flight: the campaigns' verdict
    (sixton_orchestration/campaign/flight.py), against the flight's own final set-point."""
    return campaign.verdict(data)


def fly_point(point) -> dict:
    controller, tilt, voltage, climb = point
    try:
        data = inprocess.fly(scenario_for(controller, tilt, voltage, climb))
        return {"controller": controller, "tilt_rad": tilt, "voltage_v": voltage, "climb_m": climb,
                **success(data)}
    except Exception as exc:  # a crashing flight is a failed point, with its reason
        return {"controller": controller, "tilt_rad": tilt, "voltage_v": voltage, "climb_m": climb,
                "success": False, "error": f"{type(exc).__name__}: {exc}"}


def plot(results: list[dict], out: Path, tilts, voltages, climbs) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    grid = {(r["controller"], r["tilt_rad"], r["voltage_v"], r["climb_m"]): r["success"] for r in results}
    for climb in climbs:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
        maps = {}
        for ctl in ("mpc", "pid"):
            maps[ctl] = np.array([[float(grid[(ctl, t, v, climb)]) for t in tilts] for v in voltages])
        panels = (("MPC (flight profile) succeeds", maps["mpc"], "Greens", 0, 1),
                  ("PID succeeds", maps["pid"], "Greens", 0, 1),
                  ("MPC - PID (+1: only the MPC, -1: only the PID)", maps["mpc"] - maps["pid"], "RdBu", -1, 1))
        for ax, (title, data, cmap, lo, hi) in zip(axes, panels, strict=True):
            ax.imshow(data, origin="lower", cmap=cmap, vmin=lo, vmax=hi, aspect="auto")
            ax.set_xticks(range(len(tilts)), [f"{t:.1f}" for t in tilts], fontsize=7)
            ax.set_yticks(range(len(voltages)), [f"{v:.1f}" for v in voltages])
            ax.set_xlabel("tilt set-point |roll| = |pitch| [rad]")
            ax.set_ylabel("battery [V]")
            ax.axvline(np.searchsorted(tilts, math.pi / 4) - 0.5, color="k", ls=":", lw=1)
            ax.set_title(title, fontsize=9)
        fig.suptitle(f"Envelope sweep, climb {climb:g} m (dotted: the soft tilt limit pi/4)")
        fig.tight_layout()
        path = out / f"envelope_climb_{climb:g}m.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        paths.append(path)
    return paths


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--quick", action="store_true", help="a 4 x 2 x 1 grid (a minute), for trying it out")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    tilts, voltages, climbs = TILTS_RAD, VOLTAGES_V, CLIMBS_M
    if args.quick:
        tilts, voltages, climbs = (0.3, 0.6, 0.9, 1.2), (11.0, 14.0), (10.0,)
    points = [(c, t, v, h) for c in ("mpc", "pid") for h in climbs for v in voltages for t in tilts]
    results = []
    with Pool(args.workers) as pool:
        for i, r in enumerate(pool.imap_unordered(fly_point, points), 1):
            results.append(r)
            print(f"\r{i}/{len(points)} flights", end="", flush=True)
    print()
    key = {(r["tilt_rad"], r["voltage_v"], r["climb_m"]): {} for r in results}
    for r in results:
        key[(r["tilt_rad"], r["voltage_v"], r["climb_m"])][r["controller"]] = r["success"]
    n = len(key)
    only_mpc = sorted(k for k, v in key.items() if v["mpc"] and not v["pid"])
    only_pid = sorted(k for k, v in key.items() if v["pid"] and not v["mpc"])
    rate = {c: sum(v[c] for v in key.values()) / n for c in ("mpc", "pid")}
    print(f"grid: {len(tilts)} tilts x {len(voltages)} voltages x {len(climbs)} climbs = {n} points")
    print(f"success: MPC {100 * rate['mpc']:.1f} %, PID {100 * rate['pid']:.1f} %")
    print(f"MPC succeeds, PID does not: {len(only_mpc)} points ({100 * len(only_mpc) / n:.1f} %)")
    print(f"PID succeeds, MPC does not: {len(only_pid)} points ({100 * len(only_pid) / n:.1f} %)"
          + (f": {only_pid}" if only_pid else " (the goal: none)"))
    for r in results:
        if "error" in r:
            print(f"  flight failed: {r['controller']} tilt {r['tilt_rad']} {r['voltage_v']} V climb "
                  f"{r['climb_m']} m: {r['error']}")
    out = Path(args.out)
    out.mkdir(exist_ok=True)
    plots = plot(results, out, tilts, voltages, climbs)
    payload = {"tilts_rad": tilts, "voltages_v": voltages, "climbs_m": climbs, "duration_s": DURATION_S,
               "success_rate": rate, "only_mpc": only_mpc, "only_pid": only_pid, "points": results,
               "plots": [str(p) for p in plots]}
    harness.write_json(out / "envelope.json", payload)
    print(f"wrote {out / 'envelope.json'} and {len(plots)} plots")
    return 0


if __name__ == "__main__":
    sys.exit(main())
