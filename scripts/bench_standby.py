#!/usr/bin/env python3
"""The standby benchmark's command: bench/sixton_bench/standby.py (also python -m sixton_bench standby)."""
from sixton_bench.standby import main

raise SystemExit(main())
