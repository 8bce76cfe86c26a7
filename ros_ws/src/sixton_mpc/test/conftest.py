"""Unit-test helpers of this package live beside the tests: make them importable; the shared
fixtures (the vehicle constants, the prediction model at Ts = 0.01 s)."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture(scope="session")
def vehicle():
    from sixton_core.vehicle import VehicleParams, default_params_path

    return VehicleParams.from_yaml(default_params_path())


@pytest.fixture(scope="session")
def model(vehicle):
    from sixton_mpc.formulation import prediction_model

    return prediction_model(vehicle, 0.01)
