#!/usr/bin/env python3
"""Benchmark: airborne tracking of the MPC against the PID behind the same shaper (issue #32),
flown in process (sixton_orchestration/inprocess.py).

Programs at 5 m from t = 5 s: a doublet (roll +0.4 / -0.4 / 0, pitch +0.3 / -0.3 / 0, 1.5 s
apart), tilt steps, a pi/2 yaw staircase at 0.3 rad roll, 0.5 rad steps with noisy sensors (5
mrad, 1 cm) and a 2-period command delay; and random programs from a seed (steps and doublets
per channel, 0.1-0.6 rad, 1-3 s apart; half of them noisy with the delay). Per channel: IAE
against the set-point and against the shaped reference [rad s] from 5 s, the largest overshoot
of a step [% of the step] (until the next set-point change of any channel), on the vehicle's
true attitude (the sensors' noise left out); GPAD's iterations and exact-finish row changes.

  scripts/bench_tracking.py --levers             # the diagnostic programs, each lever of the lag
  scripts/bench_tracking.py --seed 1 --judge-seed 2 --judge-seed 3
                                                 # random programs: candidates against the PID on the
                                                 # choosing seed, the choice on the judging ones
  scripts/bench_tracking.py --paper              # PAPER_SETTINGS on bench_flight's targets

Writes bench_out/tracking.json.
"""
from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
from sixton_mpc.design import FLIGHT_SETTINGS
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

from sixton_bench import harness

CHANNELS = ("roll", "pitch", "yaw")
START_S = 5.0                 # the programs start at 5 m from here; the figures count from here


def _weights(angle: float = 1.0, rate: float = 1.0) -> list[float]:
    """The flight profile's state weights with roll's and pitch's angle and rate weights scaled."""
    w = list(FLIGHT_SETTINGS.state_weights)
    w[0], w[2], w[1], w[3] = angle * w[0], angle * w[2], rate * w[1], rate * w[3]
    return w


# the setting chosen for issue #32 on seed 1's random programs is the flight profile's (judged on
# seeds 2 and 3, on --paper and on the maneuvers campaign's held-out seed): the shaper's plan as
# the stage references, read 60 ms ahead, the angle rates weighted 1.15x. The rule: the least
# roll + pitch IAE against the set-point among the settings whose IAE against the set-point
# (every channel, all programs and each) and against the shaped reference (all programs) is
# within the PID's, with roll and pitch overshoot <= 5 % on clean and on noisy programs
# the flight profile without the plan (its references held over the horizon, led along r_dot)
WITHOUT_PLAN = {"tilt_preview": False}
# the flight profile before the plan (issue #32's starting point)
BEFORE_PLAN = {"tilt_preview": False, "tilt_reference_lead_s": 0.07,
               "state_weights": [14.0, 1.3, 10.0, 0.91, 15.0, 1.5, 1.5, 0.5]}
PAPER_SETTINGS = {"flight profile": {}, "without the plan": WITHOUT_PLAN, "before the plan": BEFORE_PLAN}
def _before_weights(rate: float) -> list[float]:
    """BEFORE_PLAN's state weights with roll's and pitch's rate weights scaled."""
    w = list(BEFORE_PLAN["state_weights"])
    w[1], w[3] = rate * w[1], rate * w[3]
    return w


# each lever of the lag taken alone (the flight profile otherwise)
LEVERS = {
    "flight profile": {},
    "without the plan (lead along r_dot)": WITHOUT_PLAN,
    "before the plan": BEFORE_PLAN,
    **{f"without the plan, lead {lead:.2f} s along r_dot": {"tilt_preview": False, "tilt_reference_lead_s": lead}
       for lead in (0.0, 0.10, 0.13)},
    **{f"plan, lead {lead:.2f} s": {"tilt_reference_lead_s": lead} for lead in (0.0, 0.03, 0.09)},
    **{f"input rate weight {w:g}": {"input_rate_weight": w} for w in (0.1, 1.0)},
    **{f"observer roll/pitch random walk {s:g}": {"observer_disturbance_std": [s, s, 0.5, 10.0]}
       for s in (0.25, 2.0, 4.0)},
    **{f"lag compensation {n}": {"lag_compensation_steps": n} for n in (0, 1, 3)},
    **{f"rate weights x{k:g}": {"state_weights": _weights(rate=k)} for k in (0.87, 1.3)},
    **{f"angle weights x{k:g}": {"state_weights": _weights(angle=k)} for k in (0.7, 1.5)},
}
# the candidates the flight profile was chosen from (seed 1), the rate weights as multiples of
# BEFORE_PLAN's; the yaw limiter's acceleration as a lever of the paper cases' yaw (it is not
# within the PID's on every program of seed 1 at 1.65-1.8 rad/s^2)
CANDIDATES = {
    "flight profile": {},
    "before the plan": BEFORE_PLAN,
    **{f"plan, lead {lead:.2f} s, rate weights x{k:g}": {"tilt_reference_lead_s": lead,
                                                        "state_weights": _before_weights(k)}
       for lead in (0.04, 0.05, 0.06) for k in (1.0, 1.15, 1.3) if (lead, k) != (0.06, 1.15)},
    **{f"plan, lead 0.06 s, rate weights x1.15, yaw limiter {a:g} rad/s^2": {"yaw_reference_limits": [0.96, a]}
       for a in (1.65, 1.8)},
}

# the judging seeds fly the choice against where it started
JUDGED = {"flight profile": {}, "before the plan": BEFORE_PLAN}


def _setpoint(t: float, roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0) -> dict:
    return {"time_s": float(t), "roll": float(roll), "pitch": float(pitch), "yaw": float(yaw), "altitude": 5.0}


def _program(name: str, setpoints: list[dict], duration_s: float, noisy: bool = False, seed: int = 0):
    base = scenarios.load("nominal_mpc")
    sc = dataclasses.replace(base, name=name, setpoints=setpoints, duration_s=duration_s, wind_up=[[0.0, 0.0]],
                             battery=[[0.0, 14.0]])
    if noisy:
        sc = dataclasses.replace(sc, attitude_noise_rad=0.005, altitude_noise_m=0.01, noise_seed=seed,
                                 command_delay_steps=2)
    return sc


def diagnostic_programs() -> dict:
    sp = _setpoint
    stairs = [sp(0), sp(4, 0.3)] + [sp(4 + 3 * i, 0.3, 0.0, i * math.pi / 2) for i in range(1, 5)]
    return {"doublet": _program("doublet", [sp(0), sp(5, 0.4, 0.3), sp(6.5, -0.4, -0.3), sp(8)], 11.0),
            "steps": _program("steps", [sp(0), sp(5, 0.3), sp(8, 0.3, -0.3), sp(11, 0, -0.3), sp(14)], 17.0),
            "yaw staircase": _program("yaw_staircase", [*stairs, sp(19, 0.0, 0.0, 2 * math.pi)], 22.0),
            "0.5 rad, noisy, delay 2": _program("noisy", [sp(0), sp(5, 0.5, -0.5), sp(8)], 11.0, noisy=True,
                                                seed=3)}


def random_programs(seed: int, clean: int = 3, noisy: int = 3, end_s: float = 25.0) -> dict:
    """From START_S every 1-3 s a step or a doublet (+a, then -a) on roll, pitch, yaw, or roll and
    pitch together, |a| in 0.1-0.6 rad (yaw: a turn by a), then level again."""
    rng = np.random.default_rng(seed)
    programs = {}
    for i in range(clean + noisy):
        t, now, points = START_S, {"roll": 0.0, "pitch": 0.0, "yaw": 0.0}, [_setpoint(0)]
        while t < end_s:
            axis = str(rng.choice(["roll", "pitch", "yaw", "both"]))
            moved = ("roll", "pitch") if axis == "both" else (axis,)
            doublet = str(rng.choice(["step", "doublet"])) == "doublet"
            new = dict(now)
            for c in moved:
                a = float(rng.uniform(0.1, 0.6) * rng.choice([-1, 1]))
                new[c] = now[c] + a if c == "yaw" else a
            points.append(_setpoint(t, new["roll"], new["pitch"], new["yaw"]))
            t += float(rng.uniform(1.0, 3.0))
            if doublet:
                for c in moved:
                    new[c] = 2 * now[c] - new[c] if c == "yaw" else -new[c]
                points.append(_setpoint(t, new["roll"], new["pitch"], new["yaw"]))
                t += float(rng.uniform(1.0, 3.0))
            now = new
        points.append(_setpoint(t, 0.0, 0.0, now["yaw"]))
        kind = "clean" if i < clean else "noisy"
        name = f"seed {seed} {kind} {i}"
        programs[name] = _program(name, points, t + 3.0, noisy=kind == "noisy", seed=int(rng.integers(1000)))
    return programs


def _wrap(e):
    return np.remainder(np.asarray(e) + math.pi, 2 * math.pi) - math.pi


def figures(data) -> dict:
    """The module docstring's figures of one flight."""
    from sixton_core.vehicle import euler_zyx
    from sixton_tools.report import setpoint_at

    st, t = data.state, data.state.t
    after = t >= START_S - 1e-9
    true = np.array([euler_zyx(np.array([w, x, y, z])) for x, y, z, w in st["orientation_xyzw"]])
    targets = {ch: setpoint_at(data, ch) for ch in CHANNELS}
    moved = np.zeros(len(t), dtype=bool)
    for ch in CHANNELS:
        moved[1:] |= np.abs(np.diff(targets[ch])) > 1e-9
    any_change = [*np.flatnonzero(moved & after), len(t)]
    out = {}
    for i, ch in enumerate(CHANNELS):
        y = st[ch] + _wrap(true[:, i] - st[ch])          # the true angle, on the measurement's branch
        target, reference = targets[ch], data.reference[ch]
        e_sp, e_ref = (_wrap(y - target), _wrap(y - reference)) if ch == "yaw" else (y - target, y - reference)
        overshoot = 0.0
        for a in np.flatnonzero(after[1:] & (np.abs(np.diff(target)) > 1e-9)) + 1:
            step = float(_wrap(target[a] - target[a - 1])) if ch == "yaw" else target[a] - target[a - 1]
            if abs(step) < 0.05:
                continue
            b = min(j for j in any_change if j > a)
            beyond = (e_sp[a:b] if ch == "yaw" else y[a:b] - target[a]) * np.sign(step)
            overshoot = max(overshoot, 100 * max(0.0, float(beyond.max())) / abs(step))
        rate = data.reference[f"{ch}_rate"]
        ramp = after & (np.abs(rate) > 1e-9)
        out[ch] = {"iae_setpoint": float(np.abs(e_sp[after]).sum() * 0.01),
                   "iae_shaped": float(np.abs(e_ref[after]).sum() * 0.01),
                   "iae_shaped_ramping": float(np.abs(e_ref[ramp]).sum() * 0.01),
                   "iae_shaped_after_ramps": float(np.abs(e_ref[after & ~ramp]).sum() * 0.01),
                   "overshoot_pct": overshoot}
    out["iterations_max"] = float(np.max(data.status["iterations"][after]))
    out["polish_steps_max"] = float(np.max(data.status["polish_steps"][after]))
    out["failsafe_steps"] = int(np.sum(data.status["failsafe_active"]))
    return out


def fly(program, overrides: dict | None, vehicle) -> dict:
    controller = "pid" if overrides is None else "mpc"
    return figures(inprocess.fly(program.with_overrides(controller=controller), vehicle=vehicle,
                                 law_overrides=overrides))


def _cells(f: dict) -> str:
    return " | ".join(f"{f[ch]['iae_setpoint']:6.3f} {f[ch]['iae_shaped']:6.3f} {f[ch]['overshoot_pct']:5.1f}%"
                      for ch in CHANNELS) + f" | its {f['iterations_max']:.0f} polish {f['polish_steps_max']:.0f}"


def run_levers(vehicle) -> dict:
    results = {}
    for name, program in diagnostic_programs().items():
        print(f"\n{name}: roll | pitch | yaw: IAE vs set-point, vs shaped reference [rad s], overshoot")
        rows = {"PID": fly(program, None, vehicle)}
        print(f"{'PID':52s} {_cells(rows['PID'])}", flush=True)
        for label, overrides in LEVERS.items():
            rows[label] = fly(program, overrides, vehicle)
            print(f"{label:52s} {_cells(rows[label])}", flush=True)
        results[name] = rows
    return results


def summary(per_program: dict, label: str) -> dict:
    """Per channel the MPC's IAE over the PID's (summed over the programs; the worst program), the
    same against the shaped reference, the largest overshoot on clean and on noisy programs."""
    out = {}
    for ch in CHANNELS:
        def total(who, key, ch=ch):
            return sum(p[who][ch][key] for p in per_program.values())

        out[ch] = {"setpoint_ratio": total(label, "iae_setpoint") / total("PID", "iae_setpoint"),
                   "setpoint_ratio_worst": max(p[label][ch]["iae_setpoint"] / p["PID"][ch]["iae_setpoint"]
                                               for p in per_program.values()),
                   "shaped_ratio": total(label, "iae_shaped") / total("PID", "iae_shaped"),
                   **{f"overshoot_{kind}_pct": max(p[label][ch]["overshoot_pct"] for n, p in per_program.items()
                                                   if kind in n) for kind in ("clean", "noisy")}}
    for key in ("iterations_max", "polish_steps_max", "failsafe_steps"):
        out[key] = max(p[label][key] for p in per_program.values())
    return out


def run_seed(seed: int, vehicle, candidates: dict) -> dict:
    per = {}
    for name, program in random_programs(seed).items():
        per[name] = {"PID": fly(program, None, vehicle)}
        per[name].update({label: fly(program, overrides, vehicle) for label, overrides in candidates.items()})
    print(f"\nseed {seed}: roll | pitch | yaw: MPC / PID IAE against the set-point (all programs, worst one), against "
          "the shaped reference, overshoot clean / noisy")
    table = {label: summary(per, label) for label in ["PID", *candidates]}
    for label, s in table.items():
        print(f"{label:40s} " + " | ".join(
            f"{s[ch]['setpoint_ratio']:.3f} {s[ch]['setpoint_ratio_worst']:.3f} {s[ch]['shaped_ratio']:.3f} "
            f"{s[ch]['overshoot_clean_pct']:4.1f}/{s[ch]['overshoot_noisy_pct']:4.1f}%" for ch in CHANNELS)
              + f" | its {s['iterations_max']:.0f} polish {s['polish_steps_max']:.0f}")
    return {"programs": {n: p.setpoints for n, p in random_programs(seed).items()}, "per_program": per,
            "summary": table}


def run_paper(vehicle) -> dict:
    """bench_flight's targets with each of PAPER_SETTINGS on the paper scenarios (against the PID
    and the paper profile); the stress scenarios' checks (tests/test_flight_quality.py); the
    longest command delay flown on 1.5x slower motors (bench_flight.longest_delay)."""
    from sixton_bench import flight as bench_flight

    out = {}
    for case in bench_flight.PAPER_CASES:
        pid = bench_flight.fly(case, "pid", vehicle=vehicle)
        paper = bench_flight.fly(case, "mpc", {"profile": "paper"}, vehicle=vehicle)
        flights = {label: bench_flight.fly(case, "mpc", o, vehicle=vehicle) for label, o in PAPER_SETTINGS.items()}
        out[case] = {label: {"figures": f, "misses": bench_flight.target_misses(case, f, pid, paper)}
                     for label, f in flights.items()}
        out[case]["PID"] = {"figures": pid}
        print(f"\n{case}")
        for label, m in (*flights.items(), ("PID", pid)):
            misses = bench_flight.compare(m, pid, paper, case) if label != "PID" else []
            print(f"  {label:40s} " + " | ".join(
                f"{ch} {m['channels'][ch]['overshoot_pct']:.1f}% {m['channels'][ch]['settling_time_s']:.2f}s "
                f"{m['channels'][ch]['iae']:.3f}" for ch in ("roll", "pitch", "yaw", "altitude"))
                  + f" | its max {m['iterations_max']:.0f} polish max {m['polish_steps_max']:.0f}"
                  + (f" | targets: {'all met' if not misses else '; '.join(misses)}" if label != "PID" else ""),
                  flush=True)
    stress = sorted({n.removesuffix("_mpc") for n in scenarios.available() if n.startswith("envelope_")
                     and n.endswith("_mpc")})
    for case in stress:
        out[case] = {}
        for label, overrides in PAPER_SETTINGS.items():
            m = bench_flight.fly(case, "mpc", overrides, vehicle=vehicle)
            env = m["envelope"]
            held = (env["ground_contacts"] == 0 and env["lowest_altitude_after_takeoff_m"] > 0.1
                    and env["tilt_beyond_limit_rad"] <= 0.02 and m["hard_limit_violation"] == 0
                    and m["channels"]["altitude"]["steady_state_error"] < 0.05)
            out[case][label] = {"figures": m, "stress_checks_hold": held}
            print(f"{case} {label}: stress checks {'hold' if held else 'BREAK'} (its max {m['iterations_max']:.0f}, "
                  f"polish max {m['polish_steps_max']:.0f})", flush=True)
    delays = {label: bench_flight.longest_delay(o or None) for label, o in PAPER_SETTINGS.items()}
    delays["PID"] = bench_flight.longest_delay(None, "pid")
    print(f"longest command delay flown (nominal, motors {bench_flight.DELAY_MOTOR_LAG}x slower): {delays}")
    out["longest_delay_periods"] = delays
    return out


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--levers", action="store_true", help="the diagnostic programs, lever by lever")
    parser.add_argument("--seed", type=int, action="append", default=[],
                        help="random programs of this seed: every candidate (the choosing seed)")
    parser.add_argument("--judge-seed", type=int, action="append", default=[],
                        help="random programs of this seed: the flight profile and where it started (judging)")
    parser.add_argument("--paper", action="store_true", help="PAPER_SETTINGS on bench_flight's targets")
    args = parser.parse_args()
    from sixton_core.vehicle import VehicleParams, default_params_path

    vehicle = VehicleParams.from_yaml(default_params_path())
    payload = {"flight_profile": {name: getattr(FLIGHT_SETTINGS, name) for name in
                                  ("tilt_preview", "tilt_reference_lead_s", "state_weights", "yaw_reference_limits")}}
    if args.levers:
        payload["levers"] = run_levers(vehicle)
    for seed in args.seed:
        payload[f"seed_{seed}"] = {"role": "choose", **run_seed(seed, vehicle, CANDIDATES)}
    for seed in args.judge_seed:
        payload[f"seed_{seed}"] = {"role": "judge", **run_seed(seed, vehicle, JUDGED)}
    if args.paper:
        payload["paper"] = run_paper(vehicle)
    out = Path(args.out)
    out.mkdir(exist_ok=True)
    harness.write_json(out / "tracking.json", payload)
    print(f"\nwrote {out / 'tracking.json'}")
    return 0


if __name__ == "__main__":
    np.seterr(all="ignore")
    sys.exit(main())
