#!/usr/bin/env python3
"""The shaping benchmark's command: bench/sixton_bench/shaping.py (also python -m sixton_bench shaping)."""
from sixton_bench.shaping import main

raise SystemExit(main())
