#!/usr/bin/env python3
"""The realtime benchmark's command: bench/sixton_bench/realtime.py (also python -m sixton_bench realtime)."""
from sixton_bench.realtime import main

raise SystemExit(main())
