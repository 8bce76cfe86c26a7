#!/usr/bin/env python3
"""The writer_holdup benchmark's command: bench/sixton_bench/writer_holdup.py (python -m sixton_bench
writer_holdup is the same)."""
from sixton_bench.writer_holdup import main

raise SystemExit(main())
