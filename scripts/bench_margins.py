#!/usr/bin/env python3
"""The margins benchmark's command: bench/sixton_bench/margins.py (also python -m sixton_bench margins)."""
from sixton_bench.margins import main

raise SystemExit(main())
