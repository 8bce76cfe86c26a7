#!/usr/bin/env python3
"""The flight benchmark's command: bench/sixton_bench/flight.py (also python -m sixton_bench flight)."""
from sixton_bench.flight import main

raise SystemExit(main())
