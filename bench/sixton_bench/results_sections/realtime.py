"""docs/results.md: the real-time sections (bench_realtime, bench_transport, bench_standby)."""
from __future__ import annotations

import math
from pathlib import Path

from sixton_orchestration.host_steal import QUIET_STEAL_PCT

from .common import _num, _present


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
    """A run's host steal on the control CPU(s) and its misses at steal (sixton_orchestration/host_steal.py)."""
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
