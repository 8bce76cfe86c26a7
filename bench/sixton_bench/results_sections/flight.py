"""docs/results.md: the flight sections (bench_flight, bench_envelope, bench_feasible, bench_tracking,
bench_margins)."""
from __future__ import annotations

import math
from pathlib import Path

from .common import CHANNELS, _least, _missing, _num, channel_table


def flight_section(flight) -> list[str]:
    if flight is None:
        return ["## Flight quality", "", "(no bench_out/flight.json: run scripts/bench_flight.py --ablation)", ""]
    lines = [
        "## Flight quality: MPC profiles against the PID (scripts/bench_flight.py)",
        "",
        "In process, the nodes' own objects (sixton_orchestration/inprocess.py); 30 s flights. Overshoot "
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


def altitude_section(alt) -> list[str]:
    """The altitude levers on the maneuvers campaign's training seed, one table per study (the
    profile each flew as base), and the rule's choice (scripts/bench_altitude.py)."""
    lines = ["## Altitude on random programs, lever by lever (scripts/bench_altitude.py)", ""]
    if alt is None:
        return [*lines, "(no bench_out/altitude.json: run scripts/bench_altitude.py)", ""]
    lines += [f"The maneuvers campaign's training seed ({alt['seed']}), runs 0..{alt['count'] - 1}, in process; "
              "median IAE against the set-points [rad s, m s], failures per criterion (a run can fail on several). "
              f"The rule, fixed before the runs: {alt['rule']}", ""]
    for number, study in enumerate(alt["studies"], 1):
        then = ", ".join(f"`{k}` {v}" for k, v in study["base_settings"].items())
        lines += [f"Study {number}, base: {then}.", "",
                  "| candidate | changes | success | roll | pitch | yaw | altitude | ground / tilt / not settled |",
                  "|---|---|---|---|---|---|---|---|"]
        for name, f in study["figures"].items():
            change = study["candidates"].get(name, {})
            words = "the PID" if name == "pid" else (", ".join(f"`{k}` {v}" for k, v in change.items()) or "base")
            iae = [_num(f["median_iae"][ch], "{:.3f}") for ch in CHANNELS]
            fails = " / ".join(str(f["failures"][k]) for k in ("ground_contact", "tilt_limit_exceeded", "not_settled"))
            adopted = study.get("adopted", study["chosen"])    # studies 1-2: the choice held the targets
            marks = [word for word, n in (("chosen", study["chosen"]), ("adopted", adopted)) if n == name != "base"]
            mark = f" ({', '.join(marks)})" if marks else ""
            lines.append(f"| {name}{mark} | {words} | {f['successes']}/{f['flown_runs']} | " + " | ".join(iae)
                         + f" | {fails} |")
        lines.append("")
        for name, misses in study.get("paper_target_misses", {}).items():
            verdict = "held" if not misses else "missed " + "; ".join(misses)
            lines.append(f"- {name} on the paper's targets (scripts/bench_flight.py): {verdict}")
        if study.get("adopted") == "base":
            lines.append("- adopted: none; the flight profile as shipped stays")
        if study.get("paper_target_misses") or study.get("adopted") == "base":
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
