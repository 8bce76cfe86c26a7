"""The Sixton stack's benchmarks: one benchmark per module, one harness (harness.py), run as
``python -m sixton_bench NAME [options]`` or ``scripts/bench_NAME.py [options]`` in the environment
of scripts/env.sh. Each writes its figures as JSON to bench_out/ (sixton_core.jsonio: standard
JSON, missing figures as null) and prints its tables; results.py makes docs/results.md from that
JSON. Speed and memory targets live here, never in the tests."""
