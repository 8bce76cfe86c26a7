#!/usr/bin/env python3
"""The altitude benchmark's command: bench/sixton_bench/altitude.py (also python -m sixton_bench altitude)."""
from sixton_bench.altitude import main

raise SystemExit(main())
