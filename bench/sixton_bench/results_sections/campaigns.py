"""docs/results.md: the campaign sections (bench_campaign), the maneuvers campaign on both seeds."""
from __future__ import annotations

from .common import _earlier_law, _num, _pct, _success_cell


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
                  "the last 3 s (sixton_orchestration/campaign/flight.py, verdict).", "",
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
             "Each seed flown with the laws of the commit it names; the MPC as its generated C step (the "
             "campaign file's mpc: block).", ""]
    for label, e in entries:
        lines.append(f"- {label} (`{e.get('flown', 'seed')}: {e.get('seed', '?')}`, laws of commit "
                     f"{e.get('law_commit', '?')}): {e['count']} runs per "
                     f"controller of {e['flight_s']:.0f} s flights, in process on {e['workers']} workers: "
                     f"{e['flights']} flights in {e['wall_s']:.0f} s of wall time "
                     f"({e['flights_per_s']:.1f} flights/s); table `{e['table']}`.")
    lines += ["", "Each run flies its own sampled set-point program (sixton_orchestration/programs.py). Success "
              "(sixton_orchestration/campaign/flight.py, program_verdict): no touchdown after take-off while the "
              "shaped altitude reference asks 0.5 m or more, the tilt within pi/4 + 0.02 rad outside transients (1.5 s "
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
                rows.append(f"| `{name}` ({e['count']}), {label} ({e.get('flown', 'seed')} {e.get('seed', '?')}, "
                            f"law {e.get('law_commit', '?')}) | "
                            + " | ".join(cells) + " |")
            continue
        cells = []
        for controller in ("mpc", "pid"):
            sm = c["summary"].get(controller)
            cells.append(_success_cell(sm))
        rows.append(f"| `{name}` ({c['count']}){_earlier_law(c)} | " + " | ".join(cells) + " |")
    return "\n".join(rows)
