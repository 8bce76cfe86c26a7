"""The tests' helpers live beside them (qp_generators.py: the QPs and their exact reference): make
them importable (sixton_mpc's tests of GPAD on the MPC's QPs use them too)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
