#!/usr/bin/env python3
"""The orchestrator's command line (sixton_orchestration.cli; `--help` lists the commands), with
runs/ in this repository. Run in the environment of scripts/env.sh (scripts/run.sh does that)."""
import sys
from pathlib import Path

from sixton_orchestration.cli import main

if __name__ == "__main__":
    sys.exit(main(runs_root=Path(__file__).resolve().parents[1] / "runs"))
