"""docs/results.md's sections, one module per group of benchmarks (scripts/results.py assembles the page)."""
