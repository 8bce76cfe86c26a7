#!/usr/bin/env python3
"""The benchmarks' commands: scripts/bench_NAME.py and scripts/results.py are links to this file,
which runs bench/sixton_bench/NAME.py (results.py) as the command (python -m sixton_bench NAME is
the same), in the environment of scripts/env.sh."""
import runpy
import sys
from pathlib import Path

if __name__ == "__main__":   # (spawn's worker processes import this file again: nothing runs then)
    command = Path(sys.argv[0]).name.removesuffix(".py").removeprefix("bench_")
    runpy.run_module(f"sixton_bench.{command}", run_name="__main__", alter_sys=True)
