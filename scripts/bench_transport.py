#!/usr/bin/env python3
"""The transport benchmark's command: bench/sixton_bench/transport.py (also python -m sixton_bench transport)."""
from sixton_bench.transport import main

raise SystemExit(main())
