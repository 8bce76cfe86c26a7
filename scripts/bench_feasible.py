#!/usr/bin/env python3
"""The feasible benchmark's command: bench/sixton_bench/feasible.py (also python -m sixton_bench feasible)."""
from sixton_bench.feasible import main

raise SystemExit(main())
