"""Unit-test helpers of this package live beside the tests, GPAD's QPs and exact reference beside
sixton_gpad's (qp_generators.py, for test_gpad_mpc_qps.py): make both importable; the shared
fixtures (the vehicle constants, the prediction model at Ts = 0.01 s)."""
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parents[1] / "sixton_gpad" / "test")]


@pytest.fixture(scope="session")
def vehicle():
    from sixton_core.vehicle import VehicleParams, default_params_path

    return VehicleParams.from_yaml(default_params_path())


@pytest.fixture(scope="session")
def model(vehicle):
    from sixton_mpc.formulation import prediction_model

    return prediction_model(vehicle, 0.01)
