#!/usr/bin/env python3
"""The tracking benchmark's command: bench/sixton_bench/tracking.py (also python -m sixton_bench tracking)."""
from sixton_bench.tracking import main

raise SystemExit(main())
