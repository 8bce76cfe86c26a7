#!/usr/bin/env python3
"""docs/results.md from the benchmarks' JSON (bench_out/*.json): no figure is copied by hand.
The JSON is committed (plots and run directories are not, but for bench_out/feasible_envelope.png,
which the page shows), so a fresh clone rebuilds this page
and a reviewer reads the raw figures; a benchmark re-run overwrites its own file.

  scripts/bench_flight.py --ablation && scripts/bench_envelope.py && scripts/bench_margins.py
  scripts/bench_feasible.py
  scripts/results.py [--bench bench_out] [--out docs/results.md]

Also rewrites README's one table between <!-- results:headline --> and <!-- /results:headline -->
(headline_block); the tables README once carried are the page's "At a glance". A section whose
JSON is missing says which benchmark writes it.
"""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path

from orchestration.host_steal import QUIET_STEAL_PCT

REPO = Path(__file__).resolve().parents[1]
CHANNELS = ("roll", "pitch", "yaw", "altitude")


def _load(bench: Path, name: str):
    path = bench / name
    return json.loads(path.read_text()) if path.is_file() else None


def _missing(v) -> bool:
    """No figure: null in the JSON (the benchmarks write a figure they have not as null), or NaN
    in a file written before they did."""
    return v is None or (isinstance(v, float) and math.isnan(v))


def _num(v, fmt="{:.2f}") -> str:
    return "-" if _missing(v) else fmt.format(v)


def _present(values) -> list:
    """The figures of ``values`` that are there (neither null nor NaN)."""
    return [v for v in values if not _missing(v)]


def _least(values, fmt="{:.2f}", none="-") -> str:
    """The smallest of the figures that are there, or ``none`` where none is (a loop-at-a-time
    gain margin is null where its loop has no phase crossing: unbounded, "inf")."""
    present = _present(values)
    return fmt.format(min(present)) if present else none


def channel_table(rows: list[tuple[str, dict]]) -> list[str]:
    out = [
        "| run | "
        + " | ".join(f"{c} overshoot [%] / settling [s] / IAE" for c in CHANNELS)
        + " | GPAD iterations p50/p99/max; exact-finish row changes max |",
        "|---|" + "---|" * (len(CHANNELS) + 1),
    ]
    for label, m in rows:
        cells = [
            f"{_num(m['channels'][c]['overshoot_pct'], '{:.1f}')} / "
            f"{_num(m['channels'][c]['settling_time_s'])} / {_num(m['channels'][c]['iae'], '{:.3f}')}"
            for c in CHANNELS
        ]
        polish = m.get("polish_steps_max", math.nan)   # nan: a JSON written before the column existed
        its = (f"{m['iterations_p50']:.0f}/{m['iterations_p99']:.0f}/{m['iterations_max']:.0f}; "
               f"{_num(polish, '{:.0f}')}" if m["solver"] else "-")
        out.append(f"| {label} | " + " | ".join(cells) + f" | {its} |")
    return out


def flight_section(flight) -> list[str]:
    if flight is None:
        return ["## Flight quality", "", "(no bench_out/flight.json: run scripts/bench_flight.py --ablation)", ""]
    lines = [
        "## Flight quality: MPC profiles against the PID (scripts/bench_flight.py)",
        "",
        "In process, the nodes' own objects (scripts/orchestration/inprocess.py); 30 s flights. Overshoot "
        "and 2 % settling of the first transient, IAE over the run against the set-point.",
        "",
    ]
    for case, runs in flight["cases"].items():
        lines += [f"### {case}", ""]
        lines += channel_table(
            [("MPC flight", runs["mpc_flight"]), ("MPC paper", runs["mpc_paper"]), ("PID", runs["pid"])]
        )
        dev = {k: runs[k]["channels"]["altitude"]["disturbance_deviation"] for k in ("mpc_flight", "mpc_paper", "pid")}
        if not _missing(dev["pid"]):
            lines += [
                "",
                "Largest altitude deviation while the wind or the battery changes [m]: "
                f"MPC flight {_num(dev['mpc_flight'], '{:.4f}')}, MPC paper {_num(dev['mpc_paper'], '{:.4f}')}, "
                f"PID {_num(dev['pid'], '{:.4f}')}.",
            ]
        e = {k: runs[k]["envelope"] for k in ("mpc_flight", "mpc_paper", "pid")}
        lines += [
            "",
            "| run | largest tilt beyond pi/4 [rad] | time beyond + 0.02 rad [s] | lowest h after take-off [m] "
            "| ground contacts | steps at a hard limit |",
            "|---|---|---|---|---|---|",
        ]
        for k, label in (("mpc_flight", "MPC flight"), ("mpc_paper", "MPC paper"), ("pid", "PID")):
            lines.append(
                f"| {label} | {e[k]['tilt_beyond_limit_rad']:.3f} | {e[k]['time_beyond_limit_tolerance_s']:.2f} | "
                f"{_num(e[k]['lowest_altitude_after_takeoff_m'])} | {e[k]['ground_contacts']} | "
                f"{e[k]['hard_limit_steps']} |"
            )
        missed = flight["targets_missed"].get(case)
        if missed is not None:
            lines += [
                "",
                "Flight-profile targets: " + ("all met." if not missed else "missed: " + "; ".join(missed) + "."),
            ]
        lines.append("")
    if flight.get("ablation"):
        lines += ["### Causes: one flight-profile change taken back at a time", ""]
        for case, rows in flight["ablation"].items():
            lines += [f"{case}:", "", *channel_table(list(rows.items())), ""]
    if flight.get("gap_anatomy"):
        slower = []
        for label, laws in flight["gap_anatomy"].items():
            for ch in ("roll", "pitch"):
                mpc, pid = (laws[law]["channels"][ch]["settling_time_s"] for law in ("mpc", "pid"))
                if not _missing(mpc) and not _missing(pid) and mpc > pid:   # compared where both settled
                    slower.append(f"{label} ({ch} {mpc:.2f} s against {pid:.2f} s)")
        lines += ["### The 0.5 rad set-point taken apart (`--anatomy`)", "",
                  "aggressive_wind's set-point with the yaw turn left out and/or a 1 m climb instead of 5 m; "
                  "2 % settling [s] / IAE of roll and pitch, both laws. These set-points are not shipped "
                  "scenarios and the targets are not checked on them: "
                  + ("the MPC settles slower than the PID in " + "; ".join(slower) + "." if slower
                     else "the MPC settles no slower than the PID in any of them."), "",
                  "| set-point | MPC roll | PID roll | MPC pitch | PID pitch |", "|---|---|---|---|---|"]
        for label, laws in flight["gap_anatomy"].items():
            cells = [f"{_num(laws[c]['channels'][ch]['settling_time_s'])} / {laws[c]['channels'][ch]['iae']:.3f}"
                     for ch in ("roll", "pitch") for c in ("mpc", "pid")]
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def envelope_section(env) -> list[str]:
    if env is None:
        return ["## Envelope sweep", "", "(no bench_out/envelope.json: run scripts/bench_envelope.py)", ""]
    n = len(env["tilts_rad"]) * len(env["voltages_v"]) * len(env["climbs_m"])
    lines = [
        "## Envelope sweep (scripts/bench_envelope.py)",
        "",
        f"{len(env['tilts_rad'])} tilt set-points ({env['tilts_rad'][0]}..{env['tilts_rad'][-1]} rad, "
        f"roll = +tilt, pitch = -tilt) x {len(env['voltages_v'])} battery voltages "
        f"({env['voltages_v'][0]}..{env['voltages_v'][-1]} V) "
        f"x climbs {env['climbs_m']} m = {n} flights per controller, from the ground; success as the script "
        "defines it (no ground contact after take-off, |roll|, |pitch| <= pi/4 + 0.02 rad, settled in the last 3 s).",
        "",
        "| | MPC (flight) | PID |",
        "|---|---|---|",
        f"| success | {100 * env['success_rate']['mpc']:.1f} % | {100 * env['success_rate']['pid']:.1f} % |",
        f"| succeeds where the other does not | {len(env['only_mpc'])} points ({100 * len(env['only_mpc']) / n:.1f} %) "
        f"| {len(env['only_pid'])} points ({100 * len(env['only_pid']) / n:.1f} %) |",
        "",
        "Plots: " + ", ".join(f"`{Path(p).name}`" for p in env["plots"]) + " (bench_out/).",
        "",
    ]
    return lines


def feasible_edge_table(rows: list[dict]) -> list[str]:
    """The edge flights of scripts/bench_feasible.py as a markdown table (the bench prints it too)."""
    out = ["| law | battery [V] | point | edge [rad] | set-point [rad] (per axis) | ground contacts "
           "| lowest h after the climb [m] | altitude loss [m] (at [s]) | tilt reached median / lowest [rad] "
           "| yaw error max [rad] | must | verdict |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        loss = f"{_num(r['altitude_loss_m'])} ({_num(r['altitude_loss_at_s'], '{:.1f}')})"
        out.append(f"| {r['controller'].upper()} | {r['voltage_v']:g} | {r['point']} | {_num(r['edge_rad'], '{:.3f}')} "
                   f"| {r['tilt_rad']:.3f} ({r['tilt_axis_rad']:.3f}) | {r['ground_contacts']} "
                   f"| {_num(r['lowest_altitude_m'])} | {loss} "
                   f"| {r['tilt_reached_rad']:.3f} / {r['tilt_lowest_rad']:.3f} | {r['yaw_error_max_rad']:.3f} "
                   f"| {r['must']} | {'pass' if r['verdict'] else '**fail**'} |")
    return out


def feasible_section(fe) -> list[str]:
    """The feasible envelope and the flights along its edge (scripts/bench_feasible.py)."""
    lines = ["## Feasible envelope and its edge (scripts/bench_feasible.py)", ""]
    if fe is None:
        return [*lines, "(no bench_out/feasible_envelope.json: run scripts/bench_feasible.py)", ""]
    env, edge = fe["envelope"], fe["edge"]
    lines += ["The largest combined tilt (cos = cos(roll) cos(pitch)) at which the six rotors within their eq. 1 "
              "limits, through the battery map, still lift m (g + a) plus the vertical drag of the climb with the "
              "attitude held (`sixton_core.vehicle.feasible_tilt_rad`, an exact LP over the rotors' squared speeds): "
              "holding the yaw (zero yaw torque: the upper and lower rotors' drag torques cancel) or giving it up "
              "(any yaw torque). Steady flight, the simulator's drag, no wind, the motors settled.", "",
              f"![feasible envelope](../{fe['plot']})", "",
              "| battery [V] | max thrust / weight, yaw held | yaw given up | largest tilt at hover [rad], yaw held "
              "| yaw given up |", "|---|---|---|---|---|"]
    for v, k in env["climb_0"].items():
        lines.append(f"| {v} | {k['max_thrust_per_weight_held']:.3f} | {k['max_thrust_per_weight_given_up']:.3f} | "
                     f"{_num(k['held'], '{:.3f}')} | {_num(k['given_up'], '{:.3f}')} |")
    flights = edge["flights"]
    if not flights:
        return [*lines, "", "(no edge flights in bench_out/feasible_envelope.json: run scripts/bench_feasible.py "
                "without --no-flights)", ""]
    passed = {c: sum(r["verdict"] for r in flights if r["controller"] == c) for c in ("mpc", "pid")}
    count = {c: sum(r["controller"] == c for r in flights) for c in ("mpc", "pid")}
    e = edge
    lines += ["", " ".join([
        f"Edge flights, in process, both laws as shipped: from the ground to {e['top_m']:g} m, down to "
        f"{e['bottom_m']:g} m at {e['descent_at_s']:g} s ({e['duration_s']:g} s in all), the altitude reference "
        f"shaped to {e['climb_mps']:g} m/s and {e['accel_mps2']:g} m/s^2, the battery held; the tilt set-point "
        "from the start, split equally over roll (+) and pitch (-), yaw 0.",
        "Points: level (each law's own altitude tracking on this profile); inside_yaw_held and inside: "
        f"{e['inside_rad']:g} rad inside the edge with the yaw held / given up, at the reference's most demanding "
        f"moment (climbing at {e['climb_mps']:g} m/s while accelerating at {e['accel_mps2']:g} m/s^2); outside: "
        f"{e['outside_rad']:g} rad beyond the edge with the yaw given up at hover (the flight's holds).",
        "Ground contacts and the largest altitude loss against the shaped reference after lift-off (h > 0.3 m); "
        f"the lowest altitude h once the reference has reached {e['top_m']:g} m (it asks >= {e['bottom_m']:g} m from "
        f"then on); the combined tilt reached (median and lowest after {e['tilt_window_start_s']:g} s).",
        f"Altitude kept: no ground contact and a loss within {e['altitude_loss_tol_m']:g} m; tilt held: reached "
        f"within {e['tilt_tol_rad']:g} rad of the set-point. Inside (and level) must keep altitude and hold tilt; "
        "outside must keep altitude, giving up tilt.",
        f"Passed: MPC {passed['mpc']} of {count['mpc']}, PID {passed['pid']} of {count['pid']}."]), "",
        *feasible_edge_table(flights), ""]
    return lines


def tracking_section(tr) -> list[str]:
    """Airborne tracking against the PID behind the same shaper, the lag's causes lever by lever,
    the choosing and the judging seeds (scripts/bench_tracking.py)."""
    lines = ["## Airborne tracking (scripts/bench_tracking.py)", ""]
    if tr is None:
        return [*lines, "(no bench_out/tracking.json: run scripts/bench_tracking.py --levers --seed 1 "
                "--judge-seed 2 --judge-seed 3 --paper)", ""]
    profile = tr.get("flight_profile", {})
    lines += ["Programs at 5 m, in process, both laws behind the same shaper; IAE [rad s] from 5 s against the "
              "set-point the user gave and against the shaped reference, on the true attitude; overshoot of a step "
              "[% of the step]. Flight profile: " + ", ".join(f"`{k}` {v}" for k, v in profile.items()) + ".", ""]
    levers = tr.get("levers")
    if levers:
        lines += ["### The lag's causes, lever by lever (the diagnostic programs)", "",
                  "Against the shaped reference split into while it ramps and after its ramps: a lag that is "
                  "all in the ramps is the reference held over the horizon (the QP does not see the ramp go on), "
                  "not the observer or the loop's bandwidth.", ""]
        for program, rows in levers.items():
            lines += [f"**{program}** (roll / pitch)", "",
                      "| law | IAE vs set-point | vs shaped | while ramping | after ramps | overshoot [%] |",
                      "|---|---|---|---|---|---|"]
            for label, f in rows.items():
                cells = [" / ".join(_num(f[ch][key], "{:.3f}") for ch in ("roll", "pitch"))
                         for key in ("iae_setpoint", "iae_shaped", "iae_shaped_ramping", "iae_shaped_after_ramps")]
                cells.append(" / ".join(_num(f[ch]["overshoot_pct"], "{:.1f}") for ch in ("roll", "pitch")))
                lines.append(f"| {label} | " + " | ".join(cells) + " |")
            lines.append("")
    seeds = sorted((k for k in tr if k.startswith("seed_")), key=lambda k: int(k.split("_")[1]))
    if seeds:
        lines += ["### Random programs: the choosing seed and the judging seeds", "",
                  "MPC IAE over the PID's (all programs summed; the worst program), against the shaped reference "
                  "(all programs), and the largest overshoot on clean / noisy programs. The flight profile was "
                  "chosen on the choosing seed by bench_tracking.py's stated rule; the judging seeds were not "
                  "looked at for the choice.", "",
                  "| seed | law | roll vs set-point (worst) | pitch (worst) | yaw (worst) | roll / pitch vs shaped "
                  "| roll / pitch overshoot clean, noisy [%] |", "|---|---|---|---|---|---|---|"]
        for key in seeds:
            seed = tr[key]
            for label, s in seed["summary"].items():
                if label == "PID":
                    continue
                worse = any(s[ch]["setpoint_ratio"] > 1 for ch in ("roll", "pitch", "yaw"))
                cells = [f"{s[ch]['setpoint_ratio']:.3f} ({s[ch]['setpoint_ratio_worst']:.3f})"
                         for ch in ("roll", "pitch", "yaw")]
                lines.append(f"| {key.split('_')[1]} ({seed.get('role', '?')}) | {label}"
                             f"{' (worse than the PID)' if worse and label == 'flight profile' else ''} | "
                             + " | ".join(cells)
                             + f" | {s['roll']['shaped_ratio']:.3f} / {s['pitch']['shaped_ratio']:.3f} | "
                             f"{s['roll']['overshoot_clean_pct']:.1f}, {s['roll']['overshoot_noisy_pct']:.1f} / "
                             f"{s['pitch']['overshoot_clean_pct']:.1f}, {s['pitch']['overshoot_noisy_pct']:.1f} |")
        lines.append("")
    paper = tr.get("paper")
    if paper:
        lines += ["### On the paper's scenarios (bench_flight.py's targets)", "",
                  "| case | law | misses |", "|---|---|---|"]
        for case, rows in paper.items():
            if case == "longest_delay_periods":
                continue
            for label, row in rows.items():
                if label == "PID":
                    continue
                if "misses" in row:
                    text = "; ".join(f"{m['channel']} {m['metric']} {m['value']:.3f} > {m['against']} "
                                     f"{m['bound']:.3f}" for m in row["misses"]) or "all met"
                else:
                    text = "stress checks " + ("hold" if row.get("stress_checks_hold") else "BREAK")
                lines.append(f"| {case} | {label} | {text} |")
        delays = paper.get("longest_delay_periods")
        if delays:
            lines += ["", "Longest command delay flown (nominal, slower motors, bench_flight.longest_delay) "
                      "[periods]: " + ", ".join(f"{k} {v}" for k, v in delays.items()) + "."]
        lines.append("")
    return lines


def margins_section(mar) -> list[str]:
    if mar is None:
        return ["## Margins", "", "(no bench_out/margins.json: run scripts/bench_margins.py)", ""]
    lines = [
        "## Stability margins of the unconstrained laws (scripts/bench_margins.py)",
        "",
        "Linear model of eq. 3, loop broken at the plant input (six rotors), one sample of computation delay; "
        "python-control disk margins (balanced) for the multivariable loop, loop at a time per rotor beside it; "
        "the last column: the same loop with the rotors' first-order lag (the simulator's 20 ms) in front of eq. 3.",
        "",
        "| law | disk margin | disk gain margin | disk phase margin [deg] | loop-at-a-time GM (min) | "
        "loop-at-a-time PM (min) [deg] | extra delay kept stable [periods] | the same with the motors' lag "
        "[periods] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, m in mar["analytic"].items():
        lat = m["loop_at_a_time"]
        lines.append(
            f"| {name} | {_num(m['disk_margin'], '{:.3f}')} | {_num(m['disk_gain_margin'])} | "
            f"{_num(m['disk_phase_margin_deg'], '{:.1f}')} | "
            f"{_least([c['gain_margin'] for c in lat], '{:.2f}', 'inf')} | "
            f"{_least([c['phase_margin_deg'] for c in lat], '{:.1f}')} | "
            f"{m['delay_margin_extra_steps']} | {m['delay_margin_extra_steps_with_motor_lag']} |"
        )
    lines += ["", "The mode that loses stability first, one period beyond each margin: " + "; ".join(
        f"{name} {m['first_unstable_mode_hz']:.1f} Hz ({m['first_unstable_mode_hz_with_motor_lag']:.1f} Hz with "
        "the motors' lag)" for name, m in mar["analytic"].items()) + "."]
    lines += ["", "Delay check in the nonlinear simulation (nominal scenario, the command acting d periods late):", ""]
    for controller, c in mar["nonlinear_delay_check"].items():
        name = "mpc_flight" if controller == "mpc" else "pid"
        lines.append(
            f"- {controller}: first failing delay {c['first_failing_delay_steps']} periods; the linear analysis "
            f"is stable up to {1 + mar['analytic'][name]['delay_margin_extra_steps']} periods of delay "
            f"({1 + mar['analytic'][name]['delay_margin_extra_steps_with_motor_lag']} with the motors' lag)."
        )
        flown = [f for f in c["flights"] if f["success"] and "altitude_tail_ptp_m" in f]
        if flown:
            f = flown[-1]
            beyond = f["delay_steps"] > 1 + mar["analytic"][name]["delay_margin_extra_steps_with_motor_lag"]
            lines.append(
                f"  At {f['delay_steps']} periods, the last that flies, the last 3 s hold an altitude oscillation "
                f"of {1e3 * f['altitude_tail_ptp_m']:.1f} mm peak to peak at "
                f"{_num(f['altitude_tail_hz'], '{:.1f}')} Hz "
                f"(roll {f['roll_tail_ptp_rad']:.4f} rad)" + (
                    ": the linear loop with the motors' lag is unstable there; in the nonlinear flight that mode "
                    "is this small oscillation, inside the verdict's settling bands." if beyond else "."))
    lines += ["", "Plots: `margins_bode.png`, `margins_nyquist.png` (bench_out/).", ""]
    return lines


def c_level_section(sol) -> list[str]:
    """GPAD against DAQP's C core in one C program (bench_solvers.py, "C level")."""
    c_level = (sol or {}).get("c_level")
    if not c_level:
        return ["## GPAD against DAQP in C", "", "(no C-level figures in bench_out/solvers.json: run "
                "scripts/bench_solvers.py)", ""]
    first = next(iter(c_level.values()))
    lines = ["## GPAD against DAQP in C (scripts/bench_solvers.py, C level)", "",
             f"GPAD and DAQP {first['daqp_version']}'s C core (its source distribution, pinned, fetched and built "
             "by scripts/c_peers.py) in one C program, on the same 3000 closed-loop QPs, warm-started (DAQP through "
             "its C API as daqp.Model does it: daqp_update_ldp, then daqp_solve), each step timed as the fastest of "
             f"{first['rows']['GPAD double']['passes']} runs interleaved solver by solver (each run replays the "
             "sequence twice and keeps the warm pass); double and float (DAQP built with "
             "DAQP_SINGLE_PRECISION). GPAD with the flags of its own builds (-O3), DAQP with its Python binding's. "
             "Accuracy: every step's solution against DAQP's in double (row violation relative to max(1, |b_i|), "
             "suboptimality relative to max(1, |V*|)). Targets: GPAD's median <= DAQP's and p99 <= 2x DAQP's, "
             "within 1e-3 on every step. OSQP's C core: not measured; its source distribution (osqp 1.1.3) holds no C "
             "sources: its CMakeLists.txt fetches them from github.com (FetchContent), which this machine cannot "
             "reach.", "",
             "| size | solver | median [us] | p99 [us] | max [us] | iterations median / p99 / max | "
             "worst violation / suboptimality | not solved |", "|---|---|---|---|---|---|---|---|"]
    for size, block in c_level.items():
        for name, r in block["rows"].items():
            lines.append(f"| {size} | {name} | {r['median_us']:.2f} | {r['p99_us']:.2f} | {r['max_us']:.1f} | "
                         f"{r['median_it']:.0f} / {r['p99_it']:.0f} / {r['max_it']:.0f} | "
                         f"{_num(r['max_violation_rel'], '{:.1e}')} / {_num(r['max_suboptimality_rel'], '{:.1e}')} | "
                         f"{r['not_solved']} |")
    lines += ["", "| size | precision | GPAD / DAQP median (target <= 1) | GPAD / DAQP p99 (target <= 2) | met |",
              "|---|---|---|---|---|"]
    for size, block in c_level.items():
        for precision, q in block["ratios"].items():
            lines.append(f"| {size} | {precision} | {q['median']:.2f} | {q['p99']:.2f} | "
                         f"{'yes' if q['met'] else '**no**'} |")
    return [*lines, ""]


def codegen_section(cg) -> list[str]:
    """The generated MPC step on the Cortex-A8 under qemu and on x86 (bench_codegen.py)."""
    if not cg:
        return ["## The generated MPC step on the Cortex-A8", "", "(no bench_out/codegen.json: run "
                "scripts/bench_codegen.py)", ""]
    meta = cg["meta"]
    lines = ["## The generated MPC step on the Cortex-A8 (scripts/bench_codegen.py)", "",
             "The whole step (landed phase, yaw limiter, target calculation, rigid-body terms, observer, c and b, "
             "GPAD, the command) generated by sixton_mpc/codegen.py, fed the inputs the law (the same step, "
             "built for this host) saw in its "
             f"closed loop on the paper scenarios. Target: {meta['arm_cc']}, `{' '.join(meta['arm_flags'])}` (IEEE "
             "arithmetic: GPAD's exact certificate needs it, so not the paper's -ffast-math), run under "
             f"{meta['qemu']} `-cpu cortex-a8`; executed instructions per step counted from qemu's "
             "`-d in_asm,exec,nochain` log (each executed block's instruction count, summed between two calls of "
             "the replay's step marker; equal to the `-singlestep` count, tests/test_codegen_target.py). Time on a "
             f"1 GHz Cortex-A8, a range: low = {meta['cpi_low']} cycles per instruction (TI's Cortex-A8 average "
             f"over 150+ benchmarks), high = {meta['cpi_high_integer']:.0f} per integer/load/store instruction and "
             f"{meta['cycles_high_vfp']:.0f} per VFP arithmetic instruction (an assumption: the A8's VFP is not "
             "pipelined); the mix is in the table. Commands against the host build's: largest difference relative "
             "to the rotors' half range, and steps whose iteration or exact-finish count differs. x86: the same "
             "sources, "
             f"`{' '.join(meta['host_flags'])}`, whole step, fastest of 5 passes.", "",
             "| configuration | rows | steps | GPAD iterations p50 / p99 / max; exact-finish row changes max | "
             "A8 instructions p50 / p99 / max | "
             "VFP f32 / f64 share | A8 1 GHz [ms] p50 / p99 / max (low-high) | paper [ms] | x86 step [us] p50 / p99 | "
             "A8 vs Python: command diff, iteration diffs |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in cg["configs"].items():
        it, ins, lo, hi, x86 = r["iterations"], r["instructions"], r["a8_ms_low"], r["a8_ms_high"], r["x86_step_us"]
        steps = sum(s["steps"] for s in r["scenarios"].values())
        diff = max(s["a8_vs_python"]["max_command_difference_rel"] for s in r["scenarios"].values())
        its = sum(s["a8_vs_python"]["iterations_differ_steps"] for s in r["scenarios"].values())
        polish = r.get("polish_steps", {}).get("max", math.nan)
        lines.append(f"| `{name}`: {r['what']} | {r['n_con']} | {steps} | {it['median']:.0f} / {it['p99']:.0f} / "
                     f"{it['max']:.0f}; {_num(polish, '{:.0f}')} | {ins['median']:.0f} / {ins['p99']:.0f} / "
                     f"{ins['max']:.0f} | "
                     f"{100 * r['fp32_share']:.1f} % / {100 * r['fp64_share']:.1f} % | "
                     f"{lo['median']:.3f}-{hi['median']:.3f} / {lo['p99']:.3f}-{hi['p99']:.3f} / "
                     f"{lo['max']:.2f}-{hi['max']:.2f} | {_num(r['paper_ms'])} | {x86['median']:.2f} / "
                     f"{x86['p99']:.2f} | {diff:.1e}, {its} |")
    lines += ["", "| configuration | code: step / GPAD [bytes] | static const data: step / GPAD [bytes] | "
              "context (caller's RAM) [bytes] | deepest stack [bytes] (chain) | instructions: step / GPAD / libm | "
              "set-up once (sixton_mpc_init) [instructions] |", "|---|---|---|---|---|---|---|"]
    for name, r in cg["configs"].items():
        z, split = r["sizes"], r["instruction_split"]
        lines.append(f"| `{name}` | {z['step'].get('text', 0)} / {z['gpad'].get('text', 0)} | "
                     f"{z['step'].get('rodata', 0)} / {z['gpad'].get('rodata', 0)} | {z['context_bytes']} | "
                     f"{r['stack_bytes']} ({' > '.join(r['stack_chain'])}; libm's frames not included) | "
                     f"{100 * split.get('step', 0):.0f} % / {100 * split.get('gpad', 0):.0f} % / "
                     f"{100 * split.get('libm/libc', 0):.0f} % | {_num(r.get('setup_instructions'), '{:.0f}')} |")
    return [*lines, ""]


def readme_target_block(cg) -> str:
    if not cg:
        return "(run scripts/bench_codegen.py, then scripts/results.py)"
    rows = ["| generated step | A8 instructions p50 / max | 1 GHz Cortex-A8 p50 / max (estimate) | paper |",
            "|---|---|---|---|"]
    for name, r in cg["configs"].items():
        ins, lo, hi = r["instructions"], r["a8_ms_low"], r["a8_ms_high"]
        rows.append(f"| `{name}` ({r['n_con']} rows) | {ins['median']:.0f} / {ins['max']:.0f} | "
                    f"{lo['median']:.3f}-{hi['median']:.3f} / {lo['max']:.2f}-{hi['max']:.2f} ms | "
                    f"{_num(r['paper_ms'], '{:.2f} ms')} |")
    return "\n".join(rows)


def solver_section(sol) -> list[str]:
    if sol is None:
        return ["## Solver", "", "(no bench_out/solvers.json: run scripts/bench_solvers.py)", ""]
    lines = ["## Solver on the MPC's QPs (scripts/bench_solvers.py)", "",
             "3000 closed-loop QPs of the paper profile (nominal, wind, battery), eps 1e-3. GPAD in its C "
             "timing loop; the peers through their Python bindings (call overhead included: not the same level; "
             "the fair comparison is the C-level one above). Best of 5 replays removes the host's interruptions.", "",
             "| size | solver | median [us] | p99 [us] | max [us] | best-of-5 median / max [us] | iterations "
             "median / p99 / max |", "|---|---|---|---|---|---|---|"]
    for size, rows in sol["mpc"].items():
        for name, r in rows.items():
            best = r.get("best_of_passes")
            best_txt = f"{best['median_us']:.2f} / {best['max_us']:.1f}" if best else "-"
            lines.append(f"| {size} | {name} | {r['median_us']:.2f} | {r['p99_us']:.1f} | {r['max_us']:.1f} | "
                         f"{best_txt} | {r['median_it']:.0f} / {r['p99_it']:.0f} / {r['max_it']:.0f} |")
    cert = sol.get("mpc_certified", {})
    for size, c in cert.items():
        lines.append("")
        lines.append(f"Certified iteration bound ({size}, paper profile): warm {c['warm']['iteration_bound']}, "
                     f"cold {c['cold']['iteration_bound']}; measured max {c['measured_max_iterations']}.")
    fig2 = sol["fig2"]
    lines += ["", "The paper's fig. 2 (cold random QPs, mean solve time [us]):", "",
              "| n | " + " | ".join(fig2["seconds"]) + " |", "|---|" + "---|" * len(fig2["seconds"])]
    for i, n in enumerate(fig2["sizes"]):
        lines.append(f"| {n} | " + " | ".join(f"{1e6 * v[i]:.1f}" for v in fig2["seconds"].values()) + " |")
    return [*lines, ""]


def shaping_section(sh) -> list[str]:
    if sh is None:
        return ["## Reference shaping", "", "(no bench_out/shaping.json: run scripts/bench_shaping.py)", ""]
    lines = [f"## GPAD iterations with and without reference shaping (scripts/bench_shaping.py, {sh['profile']} "
             f"profile, nominal, {sh['duration_s']:.0f} s)", "",
             "The paper: 340 iterations in the worst case without shaping, 42 with.", "",
             "| shaping | w_du | start | median | p99 | max | not solved |", "|---|---|---|---|---|---|---|"]
    for r in sh["rows"]:
        lines.append(f"| {r['shaping']} | {r['input_rate_weight']:.1f} | {r['start']} | {r['median']:.0f} | "
                     f"{r['p99']:.0f} | {r['max']} | {r['not_solved']} |")
    return [*lines, ""]


def realtime_section(rt, ls, soak) -> list[str]:
    """The stack across its processes (scripts/bench_realtime.py: bench_out/realtime/*.json)."""
    lines = ["## The stack across processes (scripts/bench_realtime.py)", ""]
    if rt is None and ls is None and soak is None:
        return [*lines, "(no bench_out/realtime/*.json: run scripts/bench_realtime.py and --soak)", ""]
    if rt is not None:
        fl = rt["floor"]
        lines += [f"Real time, nominal, 100 Hz, recorder and live Rerun on; {rt['runs'][0]['steps']} steps per "
                  "controller. The machine's floor, measured in the same run: a bare 100 Hz loop sleeping to "
                  f"absolute deadlines woke a period or more late at {fl['miss_rate_pct']:.2f} % of its "
                  f"{fl['steps']} ticks (period p99 {fl['period_p99_ms']:.2f} ms, max {fl['period_max_ms']:.1f} ms): "
                  "this VM's host preempts it, and the stack's misses are to be read against that floor.", "",
                  "| controller | period p50 / p99 / max [ms] | latency state -> command p50 / p99 / max [ms] | "
                  "deadline misses [%] | misses / floor | host steal / misses at steal | CPU controller / sim / "
                  "shaper / recorder / Rerun [% of a core] |", "|---|---|---|---|---|---|---|"]
        for r in rt["runs"]:
            ratio = r["miss_rate_pct"] / fl["miss_rate_pct"] if fl["miss_rate_pct"] > 0 else float("nan")
            cpu = " / ".join(_num(r.get(f"cpu_{k}"), "{:.0f}") for k in
                             ("controller", "sim", "shaper", "recorder", "rerun_bridge"))
            lines.append(f"| {r['controller']} | {_num(r['period_p50_ms'])} / {_num(r['period_p99_ms'], '{:.1f}')} / "
                         f"{_num(r['period_max_ms'], '{:.0f}')} | {_num(r['latency_p50_ms'])} / "
                         f"{_num(r['latency_p99_ms'])} / {_num(r['latency_max_ms'], '{:.1f}')} | "
                         f"{r['miss_rate_pct']:.2f} | {_num(ratio, '{:.2f}')} | "
                         f"{_steal(r)} | {cpu} |")
        lines.append("")
    if ls is not None:
        lines += [f"Lockstep, {ls['duration_s']:.0f} s nominal through the orchestrator (four processes). Per step, "
                  "medians: sim = its step and publish; round trip = state published -> its command at the "
                  "simulator; ctl = the controller's callback with the solve; the rest is DDS and scheduling.", "",
                  "| controller | wall [s] | x real time (all / loop) | start + stop [s] | sim [ms] | round trip "
                  "[ms] | ctl [ms] | solve [ms] | DDS + scheduling [ms] |", "|---|---|---|---|---|---|---|---|---|"]
        for r in ls["runs"]:
            lines.append(f"| {r['controller']} | {r['total_s']:.1f} | {r['speed_total']:.1f} / {r['speed_loop']:.1f} | "
                         f"{r['startup_stop_s']:.1f} | {_num(r['sim_ms'])} | {_num(r['round_trip_ms'])} | "
                         f"{_num(r['ctl_ms'])} | {_num(r['solve_ms'], '{:.3f}')} | {_num(r['transport_ms'])} |")
        lines.append("")
    if soak is not None:
        r, (fl, _) = soak["run"], soak_floor(soak)
        growth = ", ".join(f"{k} {_num(v, '{:+.1f}')}" for k, v in sorted(soak.get("rss_growth_mb", {}).items()))
        levers = soak.get("scheduling")
        held = f" ({scheduling_words(levers, soak.get('mpc'))})" if levers else ""
        lines += [f"Soak, real time, MPC, {r['steps'] / 100:.0f} s{held}: deadline misses {r['deadline_misses']} "
                  f"({r['miss_rate_pct']:.2f} %; floor {fl['miss_rate_pct']:.2f} %"
                  + (f"; host steal / misses at steal {_steal(r)}" if _steal(r) != "-" else "")
                  + "), latency p50 / p99 / max "
                  f"{_num(r['latency_p50_ms'])} / {_num(r['latency_p99_ms'])} / "
                  f"{_num(r['latency_max_ms'], '{:.1f}')} ms"
                  + (f", ctl p99 {_num(r['compute_p99_ms'])} ms, rest p99 {_num(r['transport_wake_p99_ms'])} ms"
                     if "compute_p99_ms" in r else "")
                  + (f"; targets: {soak['targets']}" if "targets" in soak else "")
                  + f"; RSS growth from the second minute to the last [MB]: {growth or '-'}; "
                  f"{'FAILED its bounds' if soak['failed'] else 'within its bounds'}.", ""]
    return lines


def soak_floor(soak) -> tuple[dict, str]:
    """The soak's floor: the probe beside the run where it had one, else the worse of the probes
    before and after it; and which it is, in words."""
    beside = soak["run"].get("floor_beside")
    return (beside, "beside it") if beside else (soak["floor"], "before and after it")


def _steal(r) -> str:
    """A run's host steal on the control CPU(s) and its misses at steal (orchestration/host_steal.py)."""
    if not isinstance(r.get("control_steal_pct"), float) or math.isnan(r["control_steal_pct"]):
        return "-"
    return f"{r['control_steal_pct']:.1f} % / {r['misses_at_steal']}"


def _steal_summary(rows) -> str:
    """The host's steal beside the rows, in words (empty where the rows have no steal figures)."""
    seen = [r for r in rows if _steal(r) != "-"]
    if not seen:
        return ""
    lo, hi = min(r["control_steal_pct"] for r in seen), max(r["control_steal_pct"] for r in seen)
    misses, at = sum(r["deadline_misses"] for r in seen), sum(r["misses_at_steal"] for r in seen)
    ticks = _present(r["floor_beside"].get("steal_tick_share_pct") for r in seen)
    share = f" (as were {min(ticks):.0f}-{max(ticks):.0f} % of all ticks)" if ticks else ""
    return (f" The host stole {lo:.1f}-{hi:.1f} % of the control CPU's runnable time beside the rows (the "
            f"kernel's steal time); {at} of the rows' {misses} misses had steal within 20 ms before or 10 ms "
            f"after{share}.")


def _lever_verdicts(lv):
    """(lever row, "met" / "**not met**", or None where the lever could not run) per lever."""
    for r in lv["levers"]:
        yield r, None if "error" in r else ("met" if r["misses_met"] and r["latency_met"] else "**not met**")


def _quiet_rows_summary(rows) -> str:
    """What the rows measured while the host was quiet (steal under QUIET_STEAL_PCT) held, in words."""
    quiet = [r for r in rows if "error" not in r and _steal(r) != "-" and r["control_steal_pct"] < QUIET_STEAL_PCT]
    if not quiet:
        return ""
    misses = [r["deadline_misses"] for r in quiet]
    p99, peak = _present(r["latency_p99_ms"] for r in quiet), _present(r["latency_max_ms"] for r in quiet)

    def span(values: list, fmt: str) -> str:
        return f"{fmt.format(min(values))}-{fmt.format(max(values))}" if values else "-"

    return (f" On the {len(quiet)} rows where the host stole under {QUIET_STEAL_PCT:g} % of the control CPU's "
            f"runnable time: {min(misses)}-{max(misses)} misses of {quiet[0]['steps']} "
            f"({sum(m == 0 for m in misses)} rows without one), latency p99 {span(p99, '{:.2f}')} ms and "
            f"max {span(peak, '{:.1f}')} ms against 2 and 5 ms: "
            f"{sum(r['latency_met'] for r in quiet)} of them meet the latency targets.")


def levers_section(lv) -> list[str]:
    """The scheduling levers, one after the other in one run (bench_realtime.py --levers)."""
    lines = ["## Real-time levers (scripts/bench_realtime.py --levers)", ""]
    if lv is None:
        return [*lines, "(no bench_out/realtime/levers.json: run scripts/bench_realtime.py --levers)", ""]
    fb, fa = lv["floor_before"], lv["floor_after"]
    lines += [f"MPC, nominal, real time, {lv['duration_s']:.0f} s per lever, recorder on; the first "
              "four rows add up, the rest are as labelled. The machine's floor in the same run (a bare 100 Hz "
              "loop, before and after the levers, and beside each row for its whole run): "
              f"a period or more late at {fb['deadline_misses']} of {fb['steps']} and {fa['deadline_misses']} of "
              f"{fa['steps']} ticks (period p99 {fb['period_p99_ms']:.2f} / {fa['period_p99_ms']:.2f} ms). Targets: "
              "no misses where the floor beside the row has none (else no higher a rate than its), latency "
              "p99 < 2 ms, max < 5 ms; \"at its stalls\": the row's misses within 20 ms of a tick the floor "
              "beside it woke a period late (the host's). Host steal: the kernel's steal time on the control "
              "path's CPU(s) as a share of their runnable time, and the row's misses with steal within 20 ms "
              "before or 10 ms after (a sleeping probe is rarely runnable when the host preempts, so steal "
              "shows what a busy stack meets). Latency = state published -> its command at the "
              "simulator; ctl = the controller's compute (state arrival -> command published); rest = the two "
              "DDS legs and the wake-ups.", "",
              "| lever | misses (rate) | floor beside: misses / the row's at its stalls | host steal / misses at "
              "steal | latency p50 / p99 / max [ms] | ctl p50 / p99 [ms] | rest p50 / p99 [ms] | period p99 [ms] "
              "| targets |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r, met in _lever_verdicts(lv):
        if met is None:
            lines.append(f"| {r['lever']} | could not run: {r['error']} | | | | | | | |")
            continue
        beside = (f"{r['floor_beside_misses']} of {r['floor_beside']['steps']} / {r['misses_at_floor_stalls']}"
                  if "floor_beside" in r else "-")
        lines.append(f"| {r['lever']} | {r['deadline_misses']} ({r['miss_rate_pct']:.2f} %) | {beside} | {_steal(r)} | "
                     f"{_num(r['latency_p50_ms'])} / {_num(r['latency_p99_ms'])} / "
                     f"{_num(r['latency_max_ms'], '{:.1f}')} | "
                     f"{_num(r['compute_p50_ms'])} / {_num(r['compute_p99_ms'])} | "
                     f"{_num(r['transport_wake_p50_ms'])} / {_num(r['transport_wake_p99_ms'])} | "
                     f"{_num(r['period_p99_ms'])} | {met} |")
    return [*lines, ""]


def campaigns_section(camp) -> list[str]:
    """Throughput and the shipped campaigns (scripts/bench_campaign.py: bench_out/campaigns.json)."""
    lines = ["## Campaigns (scripts/bench_campaign.py)", ""]
    if camp is None:
        return [*lines, "(no bench_out/campaigns.json: run scripts/bench_campaign.py)", ""]
    if "steps" in camp:
        lines += ["In process, one core, a 30 s nominal flight (the fastest of three). Per step [us]: simulator "
                  "= its RK4 step and the measurement, shaper, controller (the law's whole step, of which the "
                  "solve; for the generated C step the solve column is the whole C step), loop = the rest "
                  "(recording the step).", "",
                  "| controller | step [us] | simulator | shaper | controller | of which solve | loop | "
                  "x real time | x real time with the law's build | build [s] |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for r in camp["steps"]:
            lines.append(f"| {r['controller']} | {r['step_us']:.1f} | {r['simulator_us']:.1f} | {r['shaper_us']:.1f} | "
                         f"{r['controller_us']:.1f} | {r['solve_us']:.1f} | {r['loop_us']:.1f} | "
                         f"{r['x_real_time_flying']:.0f} | {r['x_real_time_with_build']:.0f} | {r['build_s']:.3f} |")
        lines.append("")
    for name, c in camp.get("campaigns", {}).items():
        if _is_maneuvers(c):
            lines += maneuvers_section(name, c)
            continue
        lines += [f"### `{name}`: {c['description']}", "",
                  f"Flown with the laws of commit {c['law_commit']}." if c.get("law_commit") else
                  "Flown with an earlier law than this page's other figures (before the lift-first laws of issue "
                  "#32): re-run scripts/bench_campaign.py.", "",
                  f"{c['count']} runs per controller of {c['flight_s']:.0f} s flights, in process on {c['workers']} "
                  f"workers: {c['flights']} flights in {c['wall_s']:.0f} s of wall time ({c['flights_per_s']:.1f} "
                  f"flights/s, {c['x_real_time_per_core']:.0f}x real time per core, the laws' builds included). "
                  "Success: no ground contact after take-off, the soft tilt limit held within 0.02 rad, settled in "
                  "the last 3 s (scripts/orchestration/campaign/flight.py, verdict).", "",
                  "| controller | runs | success | rate | 95 % Wilson | ground contact | tilt limit exceeded | "
                  "not settled | errors |", "|---|---|---|---|---|---|---|---|---|"]
        for controller, sm in c["summary"].items():
            f = c["failures"][controller]
            lo, hi = sm["wilson95"]
            lines.append(f"| {controller} | {sm['runs']} | {sm['successes']} | {100 * sm['success_rate']:.1f} % | "
                         f"[{100 * lo:.1f}, {100 * hi:.1f}] % | {f['ground_contact']} | {f['tilt_limit_exceeded']} | "
                         f"{f['not_settled']} | {f['errors']} |")
        mpc = c["summary"].get("mpc", {})
        if "iterating_runs" in mpc:
            ok = mpc.get("iterating_successful_runs")
            lines += ["", f"GPAD's worst step: {mpc['iterating_runs']} of {mpc['runs']} MPC runs have a step that "
                      f"iterates past the exact finish (the most: {mpc['iterations_max']:.0f} iterations"
                      + ("" if ok is None else f"; of those runs {ok} succeeded, the rest are failed flights")
                      + f"; column `iterations_max` of `bench_out/campaigns/{name}/results.parquet`)."]
        lines += ["", f"Success against each sampled parameter: `bench_out/campaigns/{name}/success_by_parameter.png`.",
                  ""]
    return lines


def _is_maneuvers(c: dict) -> bool:
    """A program campaign's entry (its summary has maneuver_figures), on one seed or both."""
    return any("maneuvers" in sm for e in (c, c.get("holdout") or {}) for sm in e.get("summary", {}).values())


def _pct(v) -> str:
    return _num(v, "{:.1f}") if v is None else f"{100 * v:.1f} %"


def _maneuver_cells(m: dict | None) -> dict:
    """One (controller, seed) column of the maneuvers table: row label -> cell."""
    if m is None:
        return {}
    lo, hi = m["wilson95"]
    f, iae, yaw = m["failures"], m["median_iae"], m["yaw_travel"]
    cells = {"flown runs (raised, apart)": f"{m['flown_runs']} ({m['errors']})",
             "success [95 % Wilson]": f"{_pct(m['success_rate'])} [{_num(lo and 100 * lo, '{:.1f}')}, "
                                      f"{_num(hi and 100 * hi, '{:.1f}')}]",
             "ground contact / tilt limit / not settled": f"{f['ground_contact']} / {f['tilt_limit_exceeded']} / "
                                                          f"{f['not_settled']}"}
    for ch, unit in (("roll", "rad s"), ("pitch", "rad s"), ("yaw", "rad s"), ("altitude", "m s")):
        cells[f"median IAE {ch} [{unit}]"] = _num(iae.get(ch))
    cells["hard-limit steps: median (runs with any)"] = (f"{_num(m['hard_limit_steps_median'], '{:.0f}')} "
                                                         f"({m['runs_with_hard_limit_steps']})")
    cells["yaw travel / shortest path: median, within 5 % (runs)"] = (
        "- (no yaw_travel_rad column)" if yaw is None else
        f"{_num(yaw['ratio_median'])}, {_pct(yaw['within_5pct_share'])} ({yaw['runs']})")
    seam = (yaw or {}).get("seam")
    cells["the same on seam programs (yaw set-points across +-pi)"] = (
        "-" if seam is None else f"{_num(seam['ratio_median'])}, {_pct(seam['within_5pct_share'])} ({seam['runs']})")
    return cells


def held_out_worse(c: dict) -> list[str]:
    """The figures where the held-out seed's is worse than the seed's, per controller, in words."""
    held = c.get("holdout")
    if not held:
        return []
    out = []
    for controller, sm in c["summary"].items():
        a, b = sm.get("maneuvers"), held["summary"].get(controller, {}).get("maneuvers")
        if a is None or b is None:
            continue
        label = controller.upper()
        if a["success_rate"] is not None and b["success_rate"] is not None and b["success_rate"] < a["success_rate"]:
            inside = b["success_rate"] >= a["wilson95"][0]
            out.append(f"{label} success {_pct(b['success_rate'])} against {_pct(a['success_rate'])} ("
                       + ("inside" if inside else "below") + " the seed's 95 % interval)")
        for ch, va in a["median_iae"].items():
            vb = b["median_iae"].get(ch)
            if va is not None and vb is not None and vb > va:
                out.append(f"{label} median {ch} IAE {vb:.2f} against {va:.2f}")
        ya, yb = a["yaw_travel"], b["yaw_travel"]
        if ya and yb and ya["ratio_median"] is not None and yb["ratio_median"] is not None:
            if yb["ratio_median"] > ya["ratio_median"]:
                out.append(f"{label} median yaw travel / shortest {yb['ratio_median']:.2f} against "
                           f"{ya['ratio_median']:.2f}")
            if (ya["within_5pct_share"] is not None and yb["within_5pct_share"] is not None
                    and yb["within_5pct_share"] < ya["within_5pct_share"]):
                out.append(f"{label} yaw within 5 % of the shortest path {_pct(yb['within_5pct_share'])} against "
                           f"{_pct(ya['within_5pct_share'])}")
    return out


def maneuvers_section(name: str, c: dict) -> list[str]:
    """A program campaign: its seed (to choose on) beside its holdout_seed (to judge on)."""
    held = c.get("holdout")
    entries = [("seed", c)] + ([("held out", held)] if held else [])
    lines = [f"### `{name}`: {c['description']}", "",
             f"Flown with the laws of commit {c.get('law_commit', '?')}; the MPC as its generated C step (the "
             "campaign file's mpc: block).", ""]
    for label, e in entries:
        lines.append(f"- {label} (`{e.get('flown', 'seed')}: {e.get('seed', '?')}`): {e['count']} runs per "
                     f"controller of {e['flight_s']:.0f} s flights, in process on {e['workers']} workers: "
                     f"{e['flights']} flights in {e['wall_s']:.0f} s of wall time "
                     f"({e['flights_per_s']:.1f} flights/s); table `{e['table']}`.")
    lines += ["", "Each run flies its own sampled set-point program (scripts/orchestration/programs.py). Success "
              "(scripts/orchestration/campaign/flight.py, program_verdict): no touchdown after take-off while the shaped "
              "altitude reference asks 0.5 m or more, the tilt within pi/4 + 0.02 rad outside transients (1.5 s "
              "past a roll or pitch set-point change and its shaped reference's travel), settled in the last 3 s. "
              "A run that raised is counted apart, not in the rate. IAE against the set-points (yaw wrapped); "
              "the yaw travel ratio over runs whose shortest path exceeds 0.5 rad.", ""]
    columns = [(controller, label, e["summary"].get(controller, {}).get("maneuvers"))
               for controller in c["summary"] for label, e in entries]
    cells = [_maneuver_cells(m) for _, _, m in columns]
    rows = list(dict.fromkeys(k for col in cells for k in col))
    lines += ["| figure | " + " | ".join(f"{ctl.upper()}, {label}" for ctl, label, _ in columns) + " |",
              "|---|" + "---|" * len(columns)]
    lines += [f"| {row} | " + " | ".join(col.get(row, "-") for col in cells) + " |" for row in rows]
    if held:
        worse = held_out_worse(c)
        lines += ["", "Where the held-out seed's figure is worse than the seed's: " + "; ".join(worse) + "."
                  if worse else "No held-out figure is worse than the seed's."]
    else:
        lines += ["", "(the held-out seed not flown: scripts/bench_campaign.py --campaigns "
                  f"{name} --seeds holdout)"]
    lines += ["", f"Success against each sampled parameter and program figure: "
              f"`bench_out/campaigns/{name}/success_by_parameter.png`.", ""]
    return lines


def failsafe_section(fs) -> list[str]:
    """How soon the controller fails safe (scripts/bench_realtime.py --failsafe)."""
    lines = ["## Failsafe latency (scripts/bench_realtime.py --failsafe)", ""]
    if fs is None:
        return [*lines, "(no bench_out/realtime/failsafe.json: run scripts/bench_realtime.py --failsafe)", ""]
    s, fl = fs["summary"], fs["floor"]
    return [*lines, f"MPC node and simulator in real time, the simulator stopped (SIGSTOP) {s['stops']} times: "
            f"a failsafe status was heard after {s['heard']} of them, p50 / p90 / max "
            f"{_num(s['delay_p50_ms'], '{:.1f}')} / {_num(s['delay_p90_ms'], '{:.1f}')} / "
            f"{_num(s['delay_max_ms'], '{:.1f}')} ms after the stop "
            f"({s['within_40_ms']} within 40 ms: 3 periods of stale_timeout_s plus a 10 ms watchdog tick), "
            f"reporting a state gap of {_num(s['reported_gap_p50_ms'], '{:.0f}')} ms at the median, at most "
            f"{_num(s['reported_gap_max_ms'], '{:.0f}')} ms. The machine's floor in the same run: a bare 100 Hz "
            f"loop woke a period or more late at {fl['miss_rate_pct']:.2f} % of its ticks.", ""]


def standby_section(sb) -> list[str]:
    """A controller lost mid-flight, with and without a hot standby (scripts/bench_standby.py)."""
    lines = ["## Controller loss and the hot standby (scripts/bench_standby.py)", ""]
    if sb is None:
        return [*lines, "(no bench_out/standby.json: run scripts/bench_standby.py)", ""]
    g = sb["goals"]
    lines += [f"Nominal MPC flight, the primary controller lost at {sb['fault_at_s']:.0f} s of sim time (hovering "
              "at 5 m): SIGKILL (respawned by the orchestrator) or SIGSTOP (resumed 6 s of wall time later; in "
              "lockstep a hung controller without a standby stops sim time, so the loss costs wall time only). "
              "Without a standby (the respawn of earlier sessions) against `--standby`. From the bags: the longest "
              "gap between fresh commands, the altitude lost and the attitude excursion over the next "
              f"{sb['window_s']:.0f} s. Goals with a standby: gap <= {g['gap_periods']} periods, altitude lost "
              f"<= {g['altitude_lost_m']} m.", "",
              "Host steal: the kernel's steal time over the run as a share of the CPUs' runnable time (the host "
              "preempting the VM; a primary stalled 30 ms by it is a lost primary to the standby).", "",
              "| mode | fault | standby | gap [periods] | altitude lost [m] | attitude excursion [rad] | "
              "takeovers | host steal [%] | goals |", "|---|---|---|---|---|---|---|---|---|"]
    for r in sb["runs"]:
        takes = "; ".join(f"{b} at {t:.2f} s" for t, _, b in r["takeovers"]) or "-"
        lines.append(f"| {r['mode']} | {r['fault']} | {'yes' if r['standby'] else 'no'} | {r['gap_periods']} | "
                     f"{r['altitude_lost_m']:.3f} | {r['attitude_excursion_rad']:.5f} | {takes} | "
                     f"{_num(r.get('host_steal_pct'), '{:.1f}')} | {'met' if r['meets_goals'] else 'missed'} |")
    return [*lines, ""]


def transport_section(tr, repeat=None) -> list[str]:
    """Shared memory against loopback UDP (scripts/bench_transport.py: bench_out/transport.json),
    and the failsafe test repeated with the stack's profile (scripts/repeat_test.py)."""
    lines = ["## Fast DDS transport (scripts/bench_transport.py)", ""]
    if repeat is not None:
        lines += [f"`{repeat['node_id']}` repeated {repeat['count']} times in fresh processes "
                  f"(scripts/repeat_test.py, profile {Path(repeat['profile']).name or 'default'}): "
                  f"**{repeat['passed']} of {repeat['count']} passed**.", ""]
    if tr is None:
        return [*lines, "(no bench_out/transport.json: run scripts/bench_transport.py)", ""]
    lines += [f"The stack's profile (scripts/fastdds_localhost.xml) uses: **{tr['stack_profile']}**. Each variant "
              "measured in turn on this machine; hold-up = a publish() blocked >= 0.5 s by a stopped or killed "
              "reader; misses against the floor of a bare 100 Hz loop measured in the same run.", "",
              "| variant | hold-ups | worst publish() [ms] | latency p50 / p99 [ms] | deadline misses [%] (floor) | "
              "lockstep 30 s wall [s] / round trip [ms] | recorder stall test: lossless | failsafe test |",
              "|---|---|---|---|---|---|---|---|"]
    for r in tr["variants"]:
        h, rt, ls = r["holdup"], r.get("realtime"), r.get("lockstep")
        rep = [f"{r[k]['passed']} / {r[k]['runs']}" if k in r else "-" for k in ("recorder_stall", "failsafe")]
        lines.append(f"| {r['profile']} | {h['held']} / {h['runs']} | {h['worst_publish_ms']:.0f} | "
                     + (f"{_num(rt['latency_p50_ms'])} / {_num(rt['latency_p99_ms'])} | {rt['miss_rate_pct']:.2f} "
                        f"({rt['floor_miss_rate_pct']:.2f}) | {ls['total_s']:.1f} / {_num(ls['round_trip_ms'])}"
                        if rt and ls else "- | - | -") + f" | {rep[0]} | {rep[1]} |")
    stall_tests = {f"`{r['recorder_stall']['test']}`" if "test" in r["recorder_stall"]
                   else "a recorder stopped for 1 s of wall time (the test before 2026-12-15)"
                   for r in tr["variants"] if "recorder_stall" in r}
    return [*lines, "", *(f"Recorder stall test: {t}." for t in sorted(stall_tests)), ""]


def readme_causes_block(flight) -> str:
    """Per flight-profile change: the figure it moves most when taken back (bench_flight.py
    --ablation, nominal and aggressive_wind), beside the flight profile's."""
    if not flight or not flight.get("ablation"):
        return "(run scripts/bench_flight.py --ablation, then scripts/results.py)"
    labels = {"overshoot_pct": ("overshoot", "{:.1f} %"), "settling_time_s": ("2 % settling", "{:.2f} s"),
              "iae": ("IAE", "{:.3f}")}
    rows = ["| flight-profile change taken back | where it shows most | taken back | flight profile |",
            "|---|---|---|---|"]
    cases = flight["ablation"]
    for label in next(iter(cases.values())):
        if label == "flight":
            continue
        best = None
        for case, runs in cases.items():
            base, other = runs["flight"], runs[label]
            for ch in CHANNELS:
                for key in labels:
                    a, b = other["channels"][ch][key], base["channels"][ch][key]
                    if _missing(a) or _missing(b):     # a figure one of the runs has not (never settled)
                        continue
                    score = (a - b) / 5.0 if key == "overshoot_pct" else (
                        math.log(a / b) if a > 0 and b > 0 else 0.0)
                    if best is None or score > best[0]:
                        best = (score, case, ch, key, a, b)
            a, b = other["iterations_max"], base["iterations_max"]
            score = math.log((a + 1) / (b + 1))
            if score > best[0]:
                best = (score, case, "GPAD", "iterations_max", a, b)
        nominal = cases.get("nominal", {})
        if "longest_delay_periods" in nominal.get(label, {}):
            # a period of command delay lost weighs as a 65 % worse transient figure (log 1.65 = 0.5)
            a, b = nominal[label]["longest_delay_periods"], nominal["flight"]["longest_delay_periods"]
            if 0.5 * (b - a) > best[0]:
                best = (0.5 * (b - a), "nominal", "command delay flown on 1.5x slower motors", "delay", a, b)
        score, case, ch, key, a, b = best
        name, fmt = labels.get(key, ("worst-step iterations", "{:.0f}") if key != "delay" else ("", "{} periods"))
        rows.append(f"| {label} | no figure 1 % worse or more on these two cases | | |" if score < 0.01 else
                    f"| {label} | {case}, {ch}{' ' + name if name else ''} | {fmt.format(a)} | {fmt.format(b)} |")
    return "\n".join(rows)


def _success_cell(s: dict | None) -> str:
    """A success rate with its 95 % Wilson interval, in per cent; "-" without one."""
    if not s or s.get("success_rate") is None:
        return "-"
    return f"{100 * s['success_rate']:.1f} % [{100 * s['wilson95'][0]:.1f}, {100 * s['wilson95'][1]:.1f}]"


def readme_campaigns_block(camp) -> str:
    if camp is None or not camp.get("campaigns"):
        return "(run scripts/bench_campaign.py, then scripts/results.py)"
    rows = ["| campaign (runs per controller) | MPC success [95 % Wilson] | PID success [95 % Wilson] |",
            "|---|---|---|"]
    for name, c in camp["campaigns"].items():
        if _is_maneuvers(c):
            for label, e in (("seed", c), ("held out", c.get("holdout"))):
                if e is None:
                    continue
                cells = []
                for controller in ("mpc", "pid"):
                    m = e["summary"].get(controller, {}).get("maneuvers")
                    cells.append(_success_cell(m))
                rows.append(f"| `{name}` ({e['count']}), {label} ({e.get('flown', 'seed')} {e.get('seed', '?')}) | "
                            + " | ".join(cells) + " |")
            continue
        cells = []
        for controller in ("mpc", "pid"):
            sm = c["summary"].get(controller)
            cells.append(_success_cell(sm))
        rows.append(f"| `{name}` ({c['count']}){_earlier_law(c)} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def _earlier_law(c: dict) -> str:
    """' (an earlier law)' for a campaign entry with no law_commit: bench_campaign.py records the
    commit it flew since issue #32; the entries before it flew the laws before that round."""
    return "" if c.get("law_commit") else ", flown with an earlier law (re-run scripts/bench_campaign.py)"


def readme_solver_block(sol) -> str:
    c_level = (sol or {}).get("c_level")
    if not c_level:
        return "(run scripts/bench_solvers.py, then scripts/results.py)"
    rows = ["| QP (variables x rows) | GPAD double | DAQP double | GPAD float | DAQP float |", "|---|---|---|---|---|"]
    for size, block in c_level.items():
        cells = [f"{block['rows'][f'{s} {p}']['median_us']:.2f} / {block['rows'][f'{s} {p}']['p99_us']:.2f} us"
                 for p in ("double", "float") for s in ("GPAD", "DAQP")]
        rows.append(f"| {size} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def scheduling_words(s: dict, mpc: dict | None) -> str:
    """A Scheduling (as vars()) and the MPC's parameters in words, e.g. for the soak's line."""
    words = [f"control path under SCHED_FIFO {s['fifo_priority']} / {s['fifo_priority'] + 1}"
             if s.get("fifo_priority") else "no SCHED_FIFO",
             f"off-path nodes at nice {s['off_path_niceness']}", "pinned" if s.get("pin") else "not pinned"]
    if s.get("logging_wake_period_s"):
        words.append(f"recorder and Rerun bridge reading every {1e3 * s['logging_wake_period_s']:.0f} ms")
    if mpc and mpc.get("implementation"):
        words.append(f"MPC implementation {mpc['implementation']}")
    return ", ".join(words)


def readme_realtime_block(lv, soak=None) -> str:
    if lv is None:
        return "(run scripts/bench_realtime.py --levers, then scripts/results.py)"
    fb, fa = lv["floor_before"], lv["floor_after"]
    late = fb["deadline_misses"] + fa["deadline_misses"]
    beside = [r["floor_beside"] for r in lv["levers"] if "floor_beside" in r]
    rows = [f"This VM in that run: a bare 100 Hz loop woke a period late {late} times in {fb['steps'] + fa['steps']} "
            "ticks before and after the levers"
            + (f", {sum(b['deadline_misses'] for b in beside)} times in {sum(b['steps'] for b in beside)} beside them"
               if beside else "") + "." + _steal_summary(lv["levers"]), "",
            "| scheduling (MPC, recorder on) | misses | floor beside | host steal / misses at steal | "
            "latency p99 / max [ms] | targets |",
            "|---|---|---|---|---|---|"]
    met_by = []
    for r, met in _lever_verdicts(lv):
        rows.append(f"| {r['lever']} | could not run | | | | |" if met is None else
                    f"| {r['lever']} | {r['deadline_misses']} of {r['steps']} | {r.get('floor_beside_misses', '-')} | "
                    f"{_steal(r)} | "
                    f"{_num(r['latency_p99_ms'])} / "
                    f"{_num(r['latency_max_ms'], '{:.1f}')} | {met} |")
        if met == "met":
            met_by.append(r["lever"])
    rows.append("")
    rows.append(f"On a host like this one, {lv['duration_s']:.0f} s per row: the targets hold with "
                + ("; ".join(f"\"{m}\"" for m in met_by) if met_by else "none of these levers") + ".")
    rows[-1] += _quiet_rows_summary(lv["levers"])
    if soak is not None and "targets" in soak:
        r = soak["run"]
        fl, where = soak_floor(soak)
        rows.append(f"The long run ({r['steps'] / 100:.0f} s; {scheduling_words(soak['scheduling'], soak.get('mpc'))}; "
                    f"recorder and Rerun on): {r['deadline_misses']} "
                    f"misses of {r['steps']} (the floor probe {where} {fl['deadline_misses']} of "
                    f"{fl['steps']}, its longest period {fl['period_max_ms']:.1f} ms"
                    + (f"; {r['misses_at_floor_stalls']} of the misses at its stalls" if "floor_beside" in r else "")
                    + (f"; host steal on the control CPU {r['control_steal_pct']:.1f} % of its runnable time, "
                       f"{r['misses_at_steal']} of the misses at steal" if _steal(r) != "-" else "")
                    + "), "
                    f"latency p99 / max {_num(r['latency_p99_ms'])} / {_num(r['latency_max_ms'], '{:.1f}')} ms: "
                    "targets "
                    f"{soak['targets'] if soak['targets'] == 'met' else '**not met**'}.")
    return "\n".join(rows)


def _replace_block(text: str, name: str, body: str) -> str:
    block = f"<!-- results:{name} -->\n{body}\n<!-- /results:{name} -->"
    return re.sub(rf"<!-- results:{name} -->.*?<!-- /results:{name} -->", lambda _: block, text, flags=re.S)


def headline_block(flight, camp, sol, cg) -> str:
    """README's one table: the nominal flight, the held-out maneuvers campaign, a step's solve
    against DAQP's C core and the generated step on the Cortex-A8 (each from its benchmark)."""
    rows = ["| figure (benchmark) | MPC, flight profile | cascaded PID / peer |", "|---|---|---|"]
    if flight:
        runs = flight["cases"]["nominal"]
        cells = [" / ".join(_num(runs[k]["channels"][c]["settling_time_s"]) for c in CHANNELS) + " s"
                 for k in ("mpc_flight", "pid")]
        rows.append("| nominal scenario, 2 % settling roll / pitch / yaw / altitude (bench_flight.py) | "
                    + " | ".join(cells) + " |")
    man = next((c for c in (camp or {}).get("campaigns", {}).values() if _is_maneuvers(c)), None)
    if man and man.get("holdout"):
        cells = []
        for controller in ("mpc", "pid"):
            m = man["holdout"]["summary"].get(controller, {}).get("maneuvers")
            cells.append(_success_cell(m))
        rows.append(f"| `maneuvers` campaign, held-out seed, success [95 % Wilson] of {man['holdout']['count']} "
                    "set-point programs (bench_campaign.py) | " + " | ".join(cells) + " |")
    c_level = (sol or {}).get("c_level")
    if c_level:
        size, block = next(iter(c_level.items()))
        g, d = block["rows"]["GPAD double"], block["rows"]["DAQP double"]
        rows.append(f"| a step's QP ({size}), median / p99 solve, double, warm, one C program (bench_solvers.py) | "
                    f"GPAD {g['median_us']:.2f} / {g['p99_us']:.2f} us | DAQP {d['median_us']:.2f} / "
                    f"{d['p99_us']:.2f} us |")
    block = readme_target_block(cg)
    line = next((r for r in block.splitlines() if r.startswith("| `flight_double`")), None)
    if line:
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows.append(f"| the generated flight step on the Cortex-A8 under qemu, instructions p50 / max "
                    f"(bench_codegen.py) | {cells[1]} ({cells[2]} at 1 GHz) | - |")
    return "\n".join(rows)


def glance_section(flight, camp, sol, cg, lv, soak) -> list[str]:
    """The tables README once carried: the flight profile's changes taken back, every campaign,
    the solvers, the generated step, real time."""
    return ["## At a glance", "",
            "What each of the flight profile's changes does, taken back alone (`scripts/bench_flight.py "
            "--ablation` on the nominal and the aggressive_wind scenario):", "", readme_causes_block(flight), "",
            "Success over sampled vehicles, batteries, winds, sensors, delays and set-point programs "
            "(`scripts/sixton_orchestrator.py campaign NAME`):", "", readme_campaigns_block(camp), "",
            "A step's QP, median / p99 per solve: GPAD against DAQP's C core in one C program, the same closed-loop "
            "QPs, warm-started (`scripts/bench_solvers.py`):", "", readme_solver_block(sol), "",
            "The MPC step generated as freestanding C (`python -m sixton_mpc.codegen --out DIR`), built for the "
            "Cortex-A8 and counted under qemu-arm on the paper scenarios (`scripts/bench_codegen.py`):", "",
            readme_target_block(cg), "",
            "Real time, 100 Hz through every process, each scheduling lever measured beside a bare 100 Hz loop "
            "(`scripts/bench_realtime.py --levers`, `--soak`; docs/guide.md says what each lever is):", "",
            readme_realtime_block(lv, soak), ""]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bench", default=str(REPO / "bench_out"))
    parser.add_argument("--out", default=str(REPO / "docs" / "results.md"))
    args = parser.parse_args()
    bench = Path(args.bench)
    flight, env, mar, sol, sh = (_load(bench, n) for n in ("flight.json", "envelope.json", "margins.json",
                                                           "solvers.json", "shaping.json"))
    lines = [
        "# Measured results",
        "",
        "Generated by `scripts/results.py` from the benchmarks' JSON (`bench_out/*.json`, committed); do not "
        "edit by hand. Machine: the project's 2-core VM.",
        "",
    ]
    realtime = [_load(bench / "realtime", n) for n in ("realtime.json", "lockstep.json", "soak.json")]
    camp = _load(bench, "campaigns.json")
    transport = _load(bench, "transport.json")
    repeat = _load(bench, "failsafe_repeat.json")
    cg = _load(bench, "codegen.json")
    lv, soak = _load(bench / "realtime", "levers.json"), _load(bench / "realtime", "soak.json")
    lines += (glance_section(flight, camp, sol, cg, lv, soak) + flight_section(flight) + envelope_section(env)
              + feasible_section(_load(bench, "feasible_envelope.json"))
              + tracking_section(_load(bench, "tracking.json")) + margins_section(mar) + c_level_section(sol)
              + solver_section(sol) + codegen_section(_load(bench, "codegen.json")) + shaping_section(sh)
              + campaigns_section(camp) + realtime_section(*realtime)
              + levers_section(_load(bench / "realtime", "levers.json"))
              + failsafe_section(_load(bench / "realtime", "failsafe.json"))
              + transport_section(transport, repeat) + standby_section(_load(bench, "standby.json")))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    readme = REPO / "README.md"
    text = readme.read_text()
    new = _replace_block(text, "headline", headline_block(flight, camp, sol, cg))
    if new != text:
        readme.write_text(new)
    print(f"wrote {out}" + (" and README's results block" if new != text else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
