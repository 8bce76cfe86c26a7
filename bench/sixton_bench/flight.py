#!/usr/bin/env python3
"""Benchmark: flight quality of the MPC's profiles against the PID on the shipped scenarios,
flown in process (sixton_orchestration/inprocess.py: the nodes' own objects without the
transport, deterministic).

For every paper scenario (nominal, wind, battery and the aggressive variants) and every stress
scenario (envelope_*): overshoot, 2 % settling time, IAE and disturbance-window deviation per
channel; the constraint-envelope figures; GPAD's iterations. Checks the flight profile's
targets (issue "An MPC that flies better than the PID") and says which hold.

  scripts/bench_flight.py [--scenarios nominal wind ...] [--out bench_out]
  scripts/bench_flight.py --ablation      # the causes, one flight-profile change off at a time
  scripts/bench_flight.py --anatomy       # the 0.5 rad cases' roll/pitch gap taken apart

Writes bench_out/flight.json (read by scripts/results.py) and prints tables.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from sixton_mpc.design import FLIGHT_SETTINGS
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

from sixton_bench import harness

PAPER_CASES = ("nominal", "wind", "battery", "aggressive_wind", "aggressive_battery")
CHANNELS = ("roll", "pitch", "yaw", "altitude")
OVERSHOOT_TARGET_PCT = 5.0
# settling and IAE "no worse than the PID's": equal within this relative tolerance (rounding of
# the report's 10 ms grid)
TOLERANCE = 0.02
# The causes (docs/results.md, "Causes"): each flight-profile change taken back alone
ABLATION = {
    "flight": {},
    "without terminal cost": {"terminal_cost": "none"},
    "with reference extrapolation (so without yaw and tilt previews)": {
        "reference_extrapolation": True, "yaw_preview": False, "yaw_preview_drift": False, "tilt_preview": False},
    "hover kinematics (Euler rates as states)": {"kinematics": "hover", "yaw_preview_drift": False},
    "without acceleration rows": {"acceleration_limits": [0.0, 0.0, 0.0, 0.0], "sink_acceleration_limit_mps2": 0.0,
                                  "settled_climb_acceleration_limit_mps2": 0.0},
    "without the sink's own limit (the vertical rows symmetric)": {"sink_acceleration_limit_mps2": 0.0},
    "without the settled climb (3.5 m/s^2 throughout)": {"settled_climb_acceleration_limit_mps2": 0.0},
    "without yaw reference limiter": {"yaw_reference_limits": [0.0, 0.0], "yaw_preview": False,
                                      "yaw_preview_drift": False},
    "without yaw preview": {"yaw_preview": False, "yaw_preview_drift": False},
    "without the yaw plan's drift": {"yaw_preview_drift": False},
    "without yaw lead limit": {"yaw_reference_lead_rad": 0.0},
    "without lag compensation": {"lag_compensation_steps": 0},
    "control horizon 1": {"control_horizon": 1, "move_block_steps": 1},
    "without landed phase": {"takeoff_altitude_m": 0.0},
    "without tilt reference lead": {"tilt_reference_lead_s": 0.0},
    "yawing on the gear": {"takeoff_hold_heading": False},
    "soft rows at the first stages": {"soft_stages": "first"},
    "without the observer's rotor model": {"observer_motor_lag": False},
    "without the rotor model, vertical random walk 16x (the last profile)": {
        "observer_motor_lag": False, "observer_disturbance_std": [0.5, 0.5, 0.5, 8.0]},
    "observer vertical random walk 16x": {"observer_disturbance_std": [0.5, 0.5, 0.5, 8.0]},
    "paper observer": {"observer_disturbance_std": [0.5, 0.5, 0.5, 0.5], "observer_motor_lag": False},
    "observer vertical random walk 32x": {"observer_disturbance_std": [0.5, 0.5, 0.5, 16.0]},
    "paper weights": {"state_weights": [10.0, 0.1, 10.0, 0.1, 20.0, 1.0, 10.0, 0.5], "input_rate_weight": 1.0},
    "paper profile": {"profile": "paper"},
    # not a cause but a trade-off: a heavier roll weight loses a period of the delay margin (a
    # roll limit cycle at 3 periods)
    "what-if: roll weight 14 -> 40": {"state_weights": [40.0, *FLIGHT_SETTINGS.state_weights[1:]]},
}


# The aggressive cases' 0.5 rad set-point taken apart (--anatomy): the same roll and pitch with
# the yaw turn left out, with a 1 m climb instead of 5 m, and both, for both laws. Not shipped
# scenarios; results.py says where the MPC settles slower than the PID there (without the yaw
# turn the 5 m climb holds every rotor at its upper limit while the tilt brakes)
ANATOMY = {"as shipped (0.785 rad yaw turn, 5 m climb)": {}, "without the yaw turn": {"yaw": 0.0},
           "1 m climb": {"altitude": 1.0}, "neither": {"yaw": 0.0, "altitude": 1.0}}


DELAYS = (2, 3, 4, 5, 6)        # command delay [periods] tried on the nominal flight
DELAY_MOTOR_LAG = 1.5           # with the motors 1.5x slower (the delay_sweep campaign's worst)


def longest_delay(overrides: dict | None, controller: str = "mpc") -> int:
    """The longest command delay [periods] of DELAYS up to which the nominal flight on motors
    DELAY_MOTOR_LAG x slower succeeds by the delay_sweep campaign's verdict (0: not even the first)."""
    import dataclasses

    from sixton_core.vehicle import VehicleParams, default_params_path
    from sixton_orchestration.campaign import verdict

    vehicle = VehicleParams.from_yaml(default_params_path()).perturbed(motor_lag_scale=DELAY_MOTOR_LAG)
    best = 0
    for d in DELAYS:
        sc = dataclasses.replace(scenarios.load(f"nominal_{controller}"), command_delay_steps=d, duration_s=20.0)
        if not verdict(inprocess.fly(sc, vehicle=vehicle, law_overrides=overrides))["success"]:
            break
        best = d
    return best


def fly_changed(case: str, controller: str, change: dict, vehicle=None) -> dict:
    """``case`` with its (single) set-point changed by ``change`` (yaw [rad], altitude [m])."""
    import dataclasses

    name = f"{case}_{controller}"
    sc = scenarios.load(name)
    sc = dataclasses.replace(sc, setpoints=[dict(sc.setpoints[0], **change)])
    return metrics_of(inprocess.fly(sc, vehicle=vehicle), name)


def metrics_of(data, name: str) -> dict:
    from dataclasses import asdict

    from sixton_tools.report import run_metrics

    return asdict(run_metrics(data, name))


def fly(case: str, controller: str, overrides: dict | None = None, vehicle=None) -> dict:
    sc = scenarios.load(f"{case}_mpc" if scenarios.SCENARIO_DIR.joinpath(f"{case}_mpc.yaml").exists()
                        else case).with_overrides(controller=controller)
    data = inprocess.fly(sc, vehicle=vehicle, law_overrides=overrides)
    return metrics_of(data, f"{case}_{controller}")


# Where the flight profile does not (yet) meet a target, measured and stated rather than hidden:
# (case, channel, metric) -> the largest ratio to the PID's figure that the tests accept. The
# trade-offs behind the rest of the profile: the roll weight is what the delay margin allows
# (--ablation's "what-if: roll weight 14 -> 40" row), the lag compensation brakes the tilt earlier
# (the price of the command delay flown on every sampled vehicle, sixton_orchestration/campaigns/delay_sweep.yaml).
# Listed since the shaper's plan (tilt_preview, issue #32): the flight profile was chosen on
# scripts/bench_tracking.py's seed 1 programs, where the yaw limiter's faster accelerations that
# would meet these put a program's yaw IAE above the PID's (its yaw-limiter candidates); with the
# plan the 0.5 rad cases' tilt arrives as the plan says, not early along r_dot, and the yaw
# limiter, held near the heading while the rotors are busy, starts its turn later (this script's
# yaw rows; bench_tracking --paper).
KNOWN_GAPS: dict = {
    ("aggressive_wind", "yaw", "settling_time_s"): 1.05,
    ("aggressive_battery", "yaw", "settling_time_s"): 1.05,
    ("aggressive_wind", "yaw", "iae"): 1.05,
    ("aggressive_battery", "yaw", "iae"): 1.05,
}


def target_misses(case: str, flight: dict, pid: dict, paper: dict) -> list[dict]:
    """Every target the flight profile misses on ``case``: {channel, metric, value, bound, against}."""
    misses = []
    for ch in CHANNELS:
        f, p, old = flight["channels"][ch], pid["channels"][ch], paper["channels"][ch]
        if f["overshoot_pct"] > OVERSHOOT_TARGET_PCT:
            misses.append({"channel": ch, "metric": "overshoot_pct", "value": f["overshoot_pct"],
                           "bound": OVERSHOOT_TARGET_PCT, "against": "target"})
        for key in ("settling_time_s", "iae"):
            bound = p[key] * (1 + TOLERANCE) + 1e-9
            if not f[key] <= bound:
                misses.append({"channel": ch, "metric": key, "value": f[key], "bound": p[key], "against": "PID"})
        dev, dev_old = f["disturbance_deviation"], old["disturbance_deviation"]
        if not math.isnan(dev) and dev > max(dev_old * (1 + TOLERANCE), dev_old + 1e-3):
            misses.append({"channel": ch, "metric": "disturbance_deviation", "value": dev, "bound": dev_old,
                           "against": "paper profile"})
    if flight["hard_limit_violation"] > 0:
        misses.append({"channel": "rotors", "metric": "hard_limit_violation", "value": flight["hard_limit_violation"],
                       "bound": 0.0, "against": "target"})
    for m in misses:
        m["known_gap"] = KNOWN_GAPS.get((case, m["channel"], m["metric"]))
    return misses


def compare(flight: dict, pid: dict, paper: dict, case: str = "") -> list[str]:
    """The misses of target_misses as text; empty when every target holds."""
    return [f"{m['channel']} {m['metric']} {m['value']:.3f} > {m['against']} {m['bound']:.3f}"
            + (f" (known gap, accepted up to {m['known_gap']:.2f}x)" if m["known_gap"] else "")
            for m in target_misses(case, flight, pid, paper)]


def row(m: dict) -> str:
    cells = []
    for ch in CHANNELS:
        c = m["channels"][ch]
        cells.append(f"{c['overshoot_pct']:5.1f}% {c['settling_time_s']:5.2f}s {c['iae']:6.3f}")
    e = m["envelope"]
    return (f"{m['run']:28s} " + " | ".join(cells)
            + f" | its {m['iterations_p50']:.0f}/{m['iterations_p99']:.0f}/{m['iterations_max']:.0f}"
            + f" | tilt+ {e['tilt_beyond_limit_rad']:.3f} hmin {e['lowest_altitude_after_takeoff_m']:.2f}"
            + f" ground {e['ground_contacts']}"
            + f" | dist dev h {m['channels']['altitude']['disturbance_deviation']:.4f}")


HEADER = (f"{'run':28s} " + " | ".join(f"{ch + ' ov/settle/IAE':^22s}" for ch in CHANNELS)
          + " | its p50/p99/max | envelope")


def write_flight(payload: dict, out: Path) -> Path:
    """``payload`` as <out>/flight.json: standard JSON, a figure a run has not (nan: never
    settled, no disturbance window, no certified bound) as null; returns the path."""
    path = Path(out) / "flight.json"
    harness.write_json(path, payload)
    return path


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--scenarios", nargs="*", help="case names (default: the paper cases and every envelope_*)")
    parser.add_argument("--ablation", action="store_true", help="also fly each cause's ablation (nominal)")
    parser.add_argument("--anatomy", action="store_true", help="also take the aggressive roll/pitch gap apart")
    args = parser.parse_args()
    from sixton_core.vehicle import VehicleParams, default_params_path

    vehicle = VehicleParams.from_yaml(default_params_path())
    stress = sorted({n.removesuffix("_mpc").removesuffix("_pid") for n in scenarios.available()
                     if n.startswith("envelope_")})
    cases = args.scenarios or [*PAPER_CASES, *stress]
    results, verdicts = {}, {}
    print(HEADER)
    for case in cases:
        flight = fly(case, "mpc", vehicle=vehicle)
        paper = fly(case, "mpc", {"profile": "paper"}, vehicle=vehicle)
        pid = fly(case, "pid", vehicle=vehicle)
        paper["run"] = f"{case}_mpc_paper"
        results[case] = {"mpc_flight": flight, "mpc_paper": paper, "pid": pid}
        for m in (flight, paper, pid):
            print(row(m), flush=True)
        if case in PAPER_CASES:
            verdicts[case] = compare(flight, pid, paper, case)
            print(f"  flight profile targets: {'all met' if not verdicts[case] else '; '.join(verdicts[case])}")
    ablation = {}
    if args.ablation:
        for case in ("nominal", "aggressive_wind"):
            print(f"\nCauses ({case}; one flight-profile change taken back at a time)")
            print(HEADER)
            for label, overrides in ABLATION.items():
                m = fly(case, "mpc", overrides, vehicle=vehicle)
                m["run"] = label
                if case == "nominal":   # the delay margin flown: one figure per change
                    m["longest_delay_periods"] = longest_delay(overrides)
                ablation.setdefault(case, {})[label] = m
                print(row(m), flush=True)
    anatomy = {}
    if args.anatomy:
        print("\nThe aggressive_wind roll/pitch gap taken apart (set-point changed as labelled)")
        print(HEADER)
        for label, change in ANATOMY.items():
            anatomy[label] = {c: fly_changed("aggressive_wind", c, change, vehicle) for c in ("mpc", "pid")}
            for c, m in anatomy[label].items():
                m["run"] = f"{label[:20]} {c}"
                print(row(m), flush=True)
    out = Path(args.out)
    out.mkdir(exist_ok=True)
    if ablation:
        ablation_delay = {"pid": longest_delay(None, "pid"), "motor_lag_scale": DELAY_MOTOR_LAG,
                          "delays_tried": list(DELAYS)}
        print(f"longest command delay flown (nominal, motors {DELAY_MOTOR_LAG}x slower): "
              + ", ".join(f"{label} {m['longest_delay_periods']}" for label, m in ablation["nominal"].items())
              + f"; PID {ablation_delay['pid']} periods")
    else:
        ablation_delay = None
    payload = {"cases": results, "targets_missed": verdicts, "ablation": ablation, "ablation_delay": ablation_delay,
               "gap_anatomy": anatomy,
               "overshoot_target_pct": OVERSHOOT_TARGET_PCT, "tolerance": TOLERANCE}
    print(f"\nwrote {write_flight(payload, out)}")
    return 0


if __name__ == "__main__":
    np.seterr(all="ignore")
    sys.exit(main())
