"""What every section of docs/results.md uses: loading a benchmark JSON, number formats, the channel table."""
from __future__ import annotations

import json
import math
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]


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


def _pct(v) -> str:
    return _num(v, "{:.1f}") if v is None else f"{100 * v:.1f} %"


def _success_cell(s: dict | None) -> str:
    """A success rate with its 95 % Wilson interval, in per cent; "-" without one."""
    if not s or s.get("success_rate") is None:
        return "-"
    return f"{100 * s['success_rate']:.1f} % [{100 * s['wilson95'][0]:.1f}, {100 * s['wilson95'][1]:.1f}]"


def _earlier_law(c: dict) -> str:
    """' (an earlier law)' for a campaign entry with no law_commit: bench_campaign.py records the
    commit it flew since issue #32; the entries before it flew the laws before that round."""
    return "" if c.get("law_commit") else ", flown with an earlier law (re-run scripts/bench_campaign.py)"
