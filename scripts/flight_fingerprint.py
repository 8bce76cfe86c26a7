#!/usr/bin/env python3
"""Fingerprints of in-process flights: a SHA-256 per scenario over every recorded state and
command array, for "every flight figure bit-identical before and after" a restructuring.

  scripts/flight_fingerprint.py > before.txt
  ... restructure, rebuild (scripts/setup.sh) ...
  scripts/flight_fingerprint.py | diff before.txt -      # no output: the same flights

Flies the paper scenarios with both controllers, the seam, the low-voltage descent, the tilt
envelope and the paper profile.
"""
from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

PAPER = ("nominal", "wind", "battery", "aggressive_wind", "aggressive_battery")
FLIGHTS = ([(f"{name}_{c}", {}) for name in PAPER for c in ("mpc", "pid")]
           + [("yaw_seam_mpc", {}), ("yaw_seam_pid", {}), ("envelope_low_voltage_descent_mpc", {}),
              ("envelope_tilt_mpc", {}), ("nominal_mpc", {"profile": "paper"})])


def fingerprint(data, without: tuple[str, ...] = ()) -> str:
    """SHA-256 over every series' times and columns (by name), the columns ``without`` left out."""
    digest = hashlib.sha256()
    for series in (data.state, data.reference, data.command):
        digest.update(np.ascontiguousarray(series.t, dtype=float).tobytes())
        for key in sorted(set(series.values) - set(without)):
            digest.update(key.encode())
            digest.update(np.ascontiguousarray(series.values[key], dtype=float).tobytes())
    return digest.hexdigest()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", nargs="+", help="these scenario names only")
    parser.add_argument("--without", nargs="+", default=[],
                        help="columns left out (new ones, to compare with a fingerprint from before them)")
    args = parser.parse_args()
    for name, overrides in FLIGHTS:
        if args.only and name not in args.only:
            continue
        data = inprocess.fly(scenarios.load(name), law_overrides=overrides or None)
        label = name + "".join(f" {k}={v}" for k, v in overrides.items())
        print(f"{fingerprint(data, tuple(args.without))}  {label}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
