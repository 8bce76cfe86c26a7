#!/usr/bin/env python3
"""The envelope benchmark's command: bench/sixton_bench/envelope.py (also python -m sixton_bench envelope)."""
from sixton_bench.envelope import main

raise SystemExit(main())
