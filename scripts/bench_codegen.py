#!/usr/bin/env python3
"""The codegen benchmark's command: bench/sixton_bench/codegen.py (also python -m sixton_bench codegen)."""
from sixton_bench.codegen import main

raise SystemExit(main())
