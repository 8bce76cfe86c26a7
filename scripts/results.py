#!/usr/bin/env python3
"""docs/results.md from bench_out/*.json: bench/sixton_bench/results.py's command."""
from sixton_bench.results import main

raise SystemExit(main())
