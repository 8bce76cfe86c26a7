"""Unit-test helpers of this package live beside the tests: make them importable."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
