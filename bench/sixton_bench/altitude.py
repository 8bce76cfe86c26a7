#!/usr/bin/env python3
"""Benchmark: the MPC's altitude tracking on random programs, lever by lever (issue #32).

On the maneuvers campaign (sixton_orchestration/campaigns/maneuvers.yaml) the MPC's median altitude IAE is
above the PID's; the whole gap lies after the shaped reference has arrived (the vehicle's
vertical speed then). Each candidate below changes one lever of the flight profile's altitude
loop and flies the first --count runs of the campaign's training seed (its `seed`) with the MPC;
the PID flies them once, as the bar.

The rule, fixed before any run: the candidate with the lowest median altitude IAE whose success
count is at least the flight profile's, and whose median roll, pitch and yaw IAE are each within
2 % of the flight profile's. The chosen one is then judged on the paper's targets
(scripts/bench_flight.py's, flown here in process): a miss beyond its known gap rejects it and the
rule's next candidate is judged, down to base (the profile as shipped, which holds them). What
is adopted is judged on the campaign's held-out seed (scripts/bench_campaign.py --only campaigns
--campaigns maneuvers), never here.

  scripts/bench_altitude.py                 # 100 runs per candidate (--count), every candidate
  scripts/bench_altitude.py --count 50 --only base,h2

Output: a table on stdout and bench_out/altitude.json (each candidate's figures, the rule's
choice); the runs' tables in bench_out/altitude/<candidate>/. Run in the environment of
scripts/env.sh.
"""
from __future__ import annotations

import argparse
import functools
import json
import math
import shutil
import sys
from pathlib import Path

import yaml
from sixton_mpc.design import FLIGHT_SETTINGS
from sixton_orchestration import campaign as campaigns

from sixton_bench import harness

REPO = harness.REPO
OUT = harness.OUT
TRACKING_TOLERANCE = 0.02      # the rule: roll, pitch and yaw median IAE within 2 % of the profile's
# the settings the candidates change: "base" is the profile as shipped when a study runs, and the
# JSON keeps these values of it per study (once a choice lands, base is that choice: a new study)
LEVERS = ("state_weights", "acceleration_limits", "sink_acceleration_limit_mps2", "descent_rate_gain",
          "descent_brake_share", "braking_acceleration_limit_mps2", "settled_climb_acceleration_limit_mps2",
          "climb_settle_band_rad")


def _acceleration(vertical_mps2: float) -> list[float]:
    return [*FLIGHT_SETTINGS.acceleration_limits[:3], vertical_mps2]


# one lever each (and one pair); "base" is the flight profile as shipped. The levers are those
# of the climb and the descent: on the training seed's programs the MPC's altitude error exceeds
# the PID's while it climbs (the climb row's acceleration limit) and while it sinks towards a low
# set-point (the braking curve: sink rate within descent_rate_gain x the height left, and within
# what braking at descent_brake_share of full thrust stops from)
CANDIDATES: dict[str, dict] = {
    "base": {},
    "sink1.0": {"descent_rate_gain": 1.0},
    "sink1.4": {"descent_rate_gain": 1.4},
    "climb5": {"acceleration_limits": _acceleration(5.0)},
    "climb5_sink1.4": {"acceleration_limits": _acceleration(5.0), "descent_rate_gain": 1.4},
    # study 2 (descent_rate_gain 1.0 chosen): the climb and the downward row apart. A symmetric 5
    # m/s^2 row lowered the altitude IAE below the PID's but cost yaw and a ground contact in study
    # 1; which way gave which?
    "climb5_down3.5": {"acceleration_limits": _acceleration(5.0), "sink_acceleration_limit_mps2": 3.5},
    "climb4.25_down3.5": {"acceleration_limits": _acceleration(4.25), "sink_acceleration_limit_mps2": 3.5},
    "down5": {"sink_acceleration_limit_mps2": 5.0},
    # study 3 (down5 chosen): climb5's ground contact (training run 2) came while braking a fast
    # sink with every rotor at its limit, no roll torque left. The climb rows' limit apart while
    # sinking (braking_acceleration_limit_mps2): a fast climb from rest, braking within less
    "climb5_brake3.5": {"acceleration_limits": _acceleration(5.0), "braking_acceleration_limit_mps2": 3.5},
    "climb5_brake4.25": {"acceleration_limits": _acceleration(5.0), "braking_acceleration_limit_mps2": 4.25},
    "climb4.25_brake3.5": {"acceleration_limits": _acceleration(4.25), "braking_acceleration_limit_mps2": 3.5},
    "brake5": {"braking_acceleration_limit_mps2": 5.0},
    # study 4 (base kept: study 3's choice missed the paper targets, its take-off climb taking the
    # rotors the attitude steps need): the faster climb only once the attitude has arrived (roll
    # and pitch errors and the yaw reference's rate within a band), never while sinking. Its
    # settled5_* and settled4.25_band0.05 (bench_out/altitude.json) missed the 0.5 rad cases' yaw:
    # the yaw limiter holds its reference while the rotors are busy, so a waiting turn read as
    # settled. Study 5: the same settings, the heading's error against the one given counted too;
    # it missed the same target by as much: on the ground the landed phase holds the heading, so
    # the take-off read as settled and climbed at 5 m/s^2 into the turn. Study 6: the heading's
    # error taken before the landed phase
    "settled5_given_band0.05": {"settled_climb_acceleration_limit_mps2": 5.0},
    "settled5_given_band0.1": {"settled_climb_acceleration_limit_mps2": 5.0, "climb_settle_band_rad": 0.1},
    "settled5_given_band0.02": {"settled_climb_acceleration_limit_mps2": 5.0, "climb_settle_band_rad": 0.02},
    "settled4.25_given_band0.05": {"settled_climb_acceleration_limit_mps2": 4.25},
}


def candidate_file(name: str, block: dict, controllers: list[str], count: int, where: Path) -> Path:
    """The maneuvers campaign with ``block`` as its mpc: block, ``controllers`` only."""
    data = yaml.safe_load((campaigns.CAMPAIGN_DIR / "maneuvers.yaml").read_text())
    data.update(name=f"maneuvers_{name}", controllers=controllers, count=count)
    if block:
        data["mpc"] = block
    where.mkdir(parents=True, exist_ok=True)
    path = where / f"maneuvers_{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def fly(name: str, block: dict, controller: str, count: int, workers: int) -> dict:
    import pyarrow.parquet as pq

    out = OUT / "altitude" / name
    table = out / "runs" / "results.parquet"
    key_file = out / "law.txt"
    before = (out / f"maneuvers_{name}.yaml").read_text() if (out / f"maneuvers_{name}.yaml").is_file() else None
    path = candidate_file(name, block, [controller], count, OUT / "altitude" / ".next")
    law = law_key()
    if before == path.read_text() and table.is_file() and key_file.is_file() and key_file.read_text() == law:
        print(f"  [{name}] flown before with this file: {table}", flush=True)   # the same runs: kept
    else:
        if out.exists():
            shutil.rmtree(out)
        out.mkdir(parents=True)
        path = Path(shutil.move(str(path), out / path.name))
        table = campaigns.run_campaign(path, out / "runs", workers=workers, count=count,
                                       progress=lambda line: print(f"  [{name}] {line}", flush=True))
        key_file.write_text(law)
    t = pq.read_table(table).to_pydict()
    errors = [e for e in t.get("error", []) if e]
    if t["run_index"] and len(errors) == len(t["run_index"]):   # a law that cannot be built: no figures
        raise SystemExit(f"bench_altitude: candidate {name}: every run raised, e.g. {errors[0]}")
    return campaigns.maneuver_figures(t, list(range(len(t["run_index"]))))


def law_key() -> str:
    """What a candidate's runs were flown with beyond its file: the flight profile as shipped and
    the law's sources (their tree and any change not committed); runs kept only if it matches."""
    import subprocess

    def git(*args):
        return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True).stdout

    return "\n".join([repr(FLIGHT_SETTINGS), git("rev-parse", "HEAD:ros_ws/src"),
                      git("diff", "HEAD", "--", "ros_ws/src")])


def base_settings() -> dict:
    """The levers' values in the flight profile the study flies as "base"."""
    return {k: (list(v) if isinstance(v, tuple) else v) for k in LEVERS for v in [getattr(FLIGHT_SETTINGS, k)]}


def add_study(studies: list[dict], study: dict) -> list[dict]:
    """The studies so far with ``study`` in place of the one on the same base with the same
    candidates, else after them: a choice that lands makes a new base, a lever redefined on the same
    base new candidates, and the study before stays beside the next."""
    def same(s):
        return s["base_settings"] == study["base_settings"] and set(s["candidates"]) == set(study["candidates"])

    return [*(s for s in studies if not same(s)), study]


def ranked(figures: dict) -> list[str]:
    """The candidates the rule admits, best first (base among them)."""
    base = figures["base"]

    def fits(f):
        return f["successes"] >= base["successes"] and all(
            f["median_iae"][ch] <= (1 + TRACKING_TOLERANCE) * base["median_iae"][ch] for ch in ("roll", "pitch", "yaw"))

    return sorted((n for n, f in figures.items() if n != "pid" and fits(f)),
                  key=lambda n: figures[n]["median_iae"]["altitude"])


def adopt(order: list[str], judge) -> tuple[str, dict]:
    """The rule's candidates ``order`` judged in turn by ``judge(name)`` (the targets it misses)
    down to the first that misses none, base (the profile as shipped) ending the search:
    (adopted, {judged name: misses})."""
    judged = {}
    for name in order:
        if name == "base":
            return "base", judged
        judged[name] = judge(name)
        if not judged[name]:
            return name, judged
    return "base", judged


@functools.cache
def _target_bars(case: str) -> tuple[dict, dict]:
    """The PID's and the paper profile's flights of ``case``, which no candidate changes: flown
    once for every candidate judged."""
    from sixton_bench import flight as bench_flight

    return bench_flight.fly(case, "pid"), bench_flight.fly(case, "mpc", {"profile": "paper"})


def paper_target_misses(block: dict, cases: tuple[str, ...] | None = None) -> list[str]:
    """The paper targets (scripts/bench_flight.py's) the flight profile with ``block`` misses
    beyond their known gaps on ``cases`` (default every paper case), as text; empty when they hold."""
    from sixton_bench import flight as bench_flight

    misses = []
    for case in cases or bench_flight.PAPER_CASES:
        flight = bench_flight.fly(case, "mpc", {"profile": "flight", **block})
        pid, paper = _target_bars(case)
        for m in bench_flight.target_misses(case, flight, pid, paper):
            if not (m["known_gap"] and m["value"] <= m["known_gap"] * m["bound"]):
                misses.append(f"{case} {m['channel']} {m['metric']} {m['value']:.3f} > {m['against']} {m['bound']:.3f}")
    return misses


def row(name: str, f: dict) -> str:
    iae = f["median_iae"]
    fail = f["failures"]

    def num(v):
        return f"{v:7.3f}" if v is not None and math.isfinite(v) else "      -"

    return (f"{name:12s} {f['successes']:4d}/{f['flown_runs']:<4d} {num(iae['roll'])} {num(iae['pitch'])} "
            f"{num(iae['yaw'])} {num(iae['altitude'])}   {fail['ground_contact']:3d} {fail['tilt_limit_exceeded']:3d} "
            f"{fail['not_settled']:3d}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=100, help="runs of the training seed per candidate")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--only", default="", help="comma-separated candidates (base is always flown)")
    args = parser.parse_args()
    names = list(CANDIDATES) if not args.only else ["base", *[n for n in args.only.split(",") if n != "base"]]
    unknown = [n for n in names if n not in CANDIDATES]
    if unknown:
        parser.error(f"--only: unknown candidates {unknown}; known: {', '.join(CANDIDATES)}")
    figures = {"pid": fly("pid", {}, "pid", args.count, args.workers)}
    for n in names:
        figures[n] = fly(n, CANDIDATES[n], "mpc", args.count, args.workers)
    order = ranked(figures)
    chosen = order[0]

    def judge(name):
        print(f"  [{name}] the paper targets ...", flush=True)
        return paper_target_misses(CANDIDATES[name])

    adopted, judged = adopt(order, judge)
    seed = campaigns.load("maneuvers").seed
    print(f"\nmaneuvers seed {seed}, runs 0..{args.count - 1}: median IAE against the set-points "
          "[rad s, m s]; failures: ground, tilt, not settled")
    print(f"{'candidate':12s} {'success':9s} {'roll':>7s} {'pitch':>7s} {'yaw':>7s} {'alt':>7s}   gnd tlt set")
    for n, f in figures.items():
        print(row(n, f) + ("   <- the rule's choice" if n == chosen else "")
              + ("   <- adopted" if n == adopted and n != "base" else ""))
    for name, misses in judged.items():
        print(f"paper targets with {name}: " + ("hold" if not misses else "missed: " + "; ".join(misses)))
    print(f"adopted: {adopted}" + (" (the profile as shipped stays)" if adopted == "base" else ""))
    study = {"base_settings": base_settings(),
             "candidates": {n: CANDIDATES.get(n, {"controller": "pid"}) for n in figures},
             "figures": figures, "chosen": chosen, "paper_target_misses": judged, "adopted": adopted}
    path = OUT / "altitude.json"
    earlier = json.loads(path.read_text()) if path.is_file() else {}
    payload = {"campaign": "maneuvers", "seed": seed, "count": args.count,
               "rule": __doc__.split("The rule, fixed before any run: ")[1].split("\n\n")[0].replace("\n", " "),
               "studies": add_study(earlier.get("studies", []) if earlier.get("count") == args.count else [], study)}
    harness.write_json(path, payload)
    print(f"wrote {OUT / 'altitude.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
