#!/usr/bin/env python3
"""The solvers benchmark's command: bench/sixton_bench/solvers.py (also python -m sixton_bench solvers)."""
from sixton_bench.solvers import main

raise SystemExit(main())
