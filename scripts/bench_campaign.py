#!/usr/bin/env python3
"""The campaign benchmark's command: bench/sixton_bench/campaign.py (also python -m sixton_bench campaign)."""
from sixton_bench.campaign import main

raise SystemExit(main())
