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
import re
from pathlib import Path

from sixton_bench.results_sections.campaigns import _is_maneuvers, campaigns_section, readme_campaigns_block
from sixton_bench.results_sections.common import CHANNELS, REPO, _load, _num, _success_cell
from sixton_bench.results_sections.flight import (
    altitude_section,
    envelope_section,
    feasible_section,
    flight_section,
    margins_section,
    readme_causes_block,
    tracking_section,
)
from sixton_bench.results_sections.realtime import (
    failsafe_section,
    levers_section,
    readme_realtime_block,
    realtime_section,
    standby_section,
    transport_section,
)
from sixton_bench.results_sections.solver import (
    c_level_section,
    codegen_section,
    readme_solver_block,
    readme_target_block,
    shaping_section,
    solver_section,
)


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
              + tracking_section(_load(bench, "tracking.json")) + altitude_section(_load(bench, "altitude.json"))
              + margins_section(mar) + c_level_section(sol)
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
