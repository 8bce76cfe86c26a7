"""A campaign's results: the table (parts into one, bit-identity bytes), success with Wilson
intervals, a program campaign's figures, the summary document and the plots."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from sixton_core import jsonio

from .. import programs
from .spec import PARAMETERS, Campaign

# the only columns that differ between two runs of one campaign: what the wall clock measured
TIMING_COLUMNS = ("wall_time_s", "solve_time_p99_us")


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate."""
    if n == 0:
        return (math.nan, math.nan)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))



def table_bytes(results: Path, drop: tuple[str, ...] = TIMING_COLUMNS) -> bytes:
    """The table without ``drop``, as Arrow IPC bytes: two tables are bit-identical (NaN and
    all) when these are equal."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pq.read_table(results)
    table = table.drop([c for c in drop if c in table.column_names]).replace_schema_metadata(None)
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, table.schema) as writer:
        writer.write_table(table)
    return sink.getvalue().to_pybytes()


def write_table(parts: Path, result: Path) -> Path:
    """The part files as one table, rows sorted by (run_index, controller), columns in a fixed
    order (the sampled parameters, then the metrics by name)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = [r for part in sorted(parts.glob("*.parquet")) for r in pq.read_table(part).to_pylist()]
    rows.sort(key=lambda r: (r["run_index"], r["controller"]))
    head = ["run_index", "controller", "scenario"]
    names = sorted({k for r in rows for k in r} - set(head))
    table = pa.Table.from_pylist([{k: r.get(k) for k in head + names} for r in rows])
    pq.write_table(table, result)
    return result


def summarise(results: Path) -> dict:
    """Per controller: runs, successes, the rate with its 95 % Wilson interval, failed runs, and
    the solver's worst step: the runs with a step that iterated (GPAD past its exact finish) and
    the most iterations of a step. (A run that raised counts in ``runs`` as a failure here and in
    ``crashed_runs``.) A program campaign's table adds ``maneuvers`` (maneuver_figures)."""
    import pyarrow.parquet as pq

    t = pq.read_table(results).to_pydict()
    out = {}
    for controller in sorted(set(t["controller"])):
        rows = [i for i, c in enumerate(t["controller"]) if c == controller]
        ok = sum(bool(t["success"][i]) for i in rows)
        lo, hi = wilson_interval(ok, len(rows))
        errors = sum(1 for i in rows if t["error"][i])
        flown = [i for i in rows if t.get("iterations_max") and not t["error"][i]]
        its = [float(t["iterations_max"][i]) for i in flown]
        out[controller] = {"runs": len(rows), "successes": ok, "success_rate": ok / len(rows),
                           "wilson95": [lo, hi], "crashed_runs": errors,
                           "iterating_runs": sum(1 for v in its if v > 0),
                           "iterating_successful_runs": sum(1 for i in flown
                                                            if t["iterations_max"][i] > 0 and t["success"][i]),
                           "iterations_max": max(its) if its else 0.0}
        if "program.events" in t:
            out[controller]["maneuvers"] = maneuver_figures(t, rows)
    return out


YAW_TRAVEL_MIN_SHORTEST_RAD = 0.5     # runs whose set-points ask less yaw than this: no travel ratio
YAW_TRAVEL_WITHIN = 0.05              # "the short way": travel within 5 % of the shortest path


def maneuver_figures(t: dict, rows: list[int]) -> dict:
    """A program campaign's figures over ``rows`` of table ``t`` (columns as lists): runs that
    raised are ``errors``, apart; every other figure is over the flown runs (those that did not
    raise): success with its 95 % Wilson interval, failures per criterion of program_verdict (a
    run can fail on several), the median IAE per channel against the set-points [rad s, m s]
    (run_metrics: yaw's error wrapped), hard-limit steps, and the yaw travel against the
    shortest path (the columns yaw_travel_rad and yaw_shortest_rad when the table has them, None
    when not): over the runs whose shortest path exceeds 0.5 rad, the median of travelled /
    shortest and the share within 5 % of it."""
    flown = [i for i in rows if not t["error"][i]]

    def column(name):
        return [t[name][i] for i in flown] if name in t else []

    def median(values):
        values = [float(v) for v in values if v is not None and math.isfinite(float(v))]
        return float(np.median(values)) if values else None

    ok = sum(bool(v) for v in column("success"))
    lo, hi = wilson_interval(ok, len(flown))
    failures = {name: sum(1 for v in column(key) if v is not None and not v)
                for name, key in (("ground_contact", "no_ground_contact"), ("tilt_limit_exceeded", "tilt_limit_held"),
                                  ("not_settled", "settled"))}
    hard = [float(v) for v in column("hard_limit_steps") if v is not None]
    yaw = None
    if "yaw_travel_rad" in t and "yaw_shortest_rad" in t:
        def travel(only_seam: bool) -> dict:
            # the seam programs: runs whose yaw set-points cross +-pi the short way (program.seam_crossings)
            seam = column("program.seam_crossings") or [0] * len(flown)
            ratios = [float(a) / float(b) for a, b, n in zip(column("yaw_travel_rad"), column("yaw_shortest_rad"),
                                                              seam, strict=True)
                      if a is not None and b is not None and float(b) > YAW_TRAVEL_MIN_SHORTEST_RAD
                      and (not only_seam or (n or 0) > 0)]
            return {"runs": len(ratios), "ratio_median": median(ratios),
                    "within_5pct_share": (sum(r <= 1 + YAW_TRAVEL_WITHIN for r in ratios) / len(ratios))
                    if ratios else None}
        yaw = {**travel(False), "seam": travel(True)}
    return {"flown_runs": len(flown), "errors": len(rows) - len(flown), "successes": ok,
            "success_rate": ok / len(flown) if flown else None, "wilson95": [lo, hi], "failures": failures,
            "median_iae": {ch: median(column(f"{ch}_iae")) for ch in ("roll", "pitch", "yaw", "altitude")},
            "hard_limit_steps_median": median(hard),
            "runs_with_hard_limit_steps": sum(1 for v in hard if v > 0), "yaw_travel": yaw}


def maneuver_words(m: dict) -> str:
    """maneuver_figures in one line (the command line's summary)."""
    def num(v, fmt="{:.2f}", scale=1.0):
        return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(scale * v)

    lo, hi = m["wilson95"]
    f, yaw = m["failures"], m["yaw_travel"]
    return (f"{m['successes']}/{m['flown_runs']} flown runs = {num(m['success_rate'], '{:.1f}', 100)} % "
            f"[{num(lo, '{:.1f}', 100)}, {num(hi, '{:.1f}', 100)}] ({m['errors']} raised, apart); "
            f"ground contact {f['ground_contact']}, tilt {f['tilt_limit_exceeded']}, not settled {f['not_settled']}; "
            "median IAE " + " ".join(f"{ch} {num(v)}" for ch, v in m["median_iae"].items())
            + f"; hard-limit steps median {num(m['hard_limit_steps_median'], '{:.0f}')}; yaw travel / shortest "
            + ("- (no yaw_travel_rad column)" if yaw is None else
               f"median {num(yaw['ratio_median'])}, within 5 % {num(yaw['within_5pct_share'], '{:.0f}', 100)} % "
               f"of {yaw['runs']} runs (seam programs: median {num(yaw['seam']['ratio_median'])} of "
               f"{yaw['seam']['runs']})"))


def summary_document(campaign: Campaign, results: Path) -> dict:
    """summary.json: which seed was flown (``flown``: seed or holdout_seed) and its value, and
    the per-controller summary (summarise)."""
    return jsonio.finite_json({"campaign": campaign.name, "flown": campaign.flown, "seed": campaign.seed,
                               "controllers": summarise(results)})


def plot_summary(results: Path, out: Path) -> list[Path]:
    """Success rate against each sampled parameter (binned), one curve per controller."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pyarrow.parquet as pq

    t = pq.read_table(results).to_pydict()
    described = {**PARAMETERS, **programs.PROGRAM_COLUMNS}
    names = [k for k in PARAMETERS if k in t] + [k for k in programs.PROGRAM_COLUMNS if k in t and len(set(t[k])) > 1]
    if not names:
        return []
    cols = min(3, len(names))
    rows = math.ceil(len(names) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.6 * rows), squeeze=False)
    for ax, name in zip(axes.ravel(), names, strict=False):
        values = np.array(t[name], dtype=float)
        edges = np.unique(np.quantile(values, np.linspace(0, 1, 9)))
        for controller in sorted(set(t["controller"])):
            sel = np.array([c == controller for c in t["controller"]])
            ok = np.array(t["success"], dtype=bool)[sel]
            v = values[sel]
            if len(np.unique(values)) <= 10:   # a few distinct values (choice, grid): one point each
                xs = np.unique(v)
                rate = [ok[v == x].mean() for x in xs]
            else:
                idx = np.clip(np.digitize(v, edges[1:-1]), 0, len(edges) - 2)
                xs = (edges[:-1] + edges[1:]) / 2
                rate = [ok[idx == b].mean() if np.any(idx == b) else np.nan for b in range(len(xs))]
            ax.plot(xs, rate, "o-", label=controller)
        ax.set_xlabel(f"{name} ({described[name]})", fontsize=7)
        ax.set_ylabel("success rate")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes.ravel()[len(names):]:
        ax.axis("off")
    fig.tight_layout()
    path = out / "success_by_parameter.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return [path]
