"""What every benchmark shares: where the repository and the JSON are, the command line's common
part, and the writing of a result file."""
from __future__ import annotations

import argparse
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
OUT = REPO / "bench_out"       # the committed JSON results.py reads (plots and run folders are not committed)

# module name -> what it measures: ``python -m sixton_bench`` lists these and runs one
BENCHMARKS = {
    "flight": "flight quality of the MPC profiles against the PID on the shipped scenarios",
    "altitude": "the MPC's altitude levers on the maneuvers campaign's training seed",
    "tracking": "airborne tracking on random set-point programs, seed by seed",
    "envelope": "the certified operating envelope swept",
    "feasible": "the feasible envelope: tilt against voltage and climb rate, flown at its edge",
    "margins": "stability margins of the unconstrained laws (python-control)",
    "shaping": "the reference shaper's plans against the set-points",
    "solvers": "GPAD against OSQP, DAQP and the others on the closed loop's QPs",
    "codegen": "the generated step: x86 time and Cortex-A8 instruction counts under qemu",
    "campaign": "the campaigns: throughput and every shipped campaign's table",
    "realtime": "real-time latency of the DDS stack against the machine's floor",
    "levers": "real-time levers, each a row beside the floor",
    "lockstep": "lockstep flights: wall time per simulated second",
    "soak": "a long real-time soak: misses and memory over time",
    "failsafe": "the failsafe's repeated flights",
    "standby": "hot standby: takeover time after a killed controller",
    "transport": "the DDS transports (SHM, UDP, a lossy link)",
    "writer_holdup": "how long a publish() can block on a slow reader",
}


def parser(description: str, out_default: Path = OUT) -> argparse.ArgumentParser:
    """A benchmark's command line with the options every benchmark has: --out, the folder its
    JSON (and plots) go to."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--out", type=Path, default=out_default, help=f"result folder (default {out_default})")
    return p


def write_json(path: Path, payload, indent: int = 1) -> Path:
    """``payload`` as standard JSON (NaN and inf as null) at ``path``, its folder made; the path."""
    from sixton_core import jsonio

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(jsonio.dumps(payload, indent=indent))
    return path
