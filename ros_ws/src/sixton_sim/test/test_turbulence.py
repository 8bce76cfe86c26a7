"""Dryden turbulence (sixton_sim/turbulence.py): the specification's scales, the stationary
standard deviations at any step and airspeed, the seed, the axes along the mean wind; and the
simulator's horizontal wind through the drag."""
import math

import numpy as np
import pytest
from sixton_core.vehicle import VehicleParams, default_params_path
from sixton_sim.simulator import Disturbances, Profile, SixtonSimulator
from sixton_sim.turbulence import FT_M, DrydenTurbulence, dryden_scales


def test_scales_are_mil_f_8785c_low_altitude():
    s = dryden_scales(wind20_mps=15.0, altitude_m=100 * FT_M)      # 100 ft
    shape = 0.177 + 0.000823 * 100
    assert s.sigma_mps[2] == pytest.approx(1.5)
    assert s.sigma_mps[0] == s.sigma_mps[1] == pytest.approx(1.5 / shape ** 0.4)
    assert s.length_m[2] == pytest.approx(100 * FT_M)
    assert s.length_m[0] == pytest.approx(100 / shape ** 1.2 * FT_M)
    assert dryden_scales(15.0, 0.5) == dryden_scales(15.0, 10 * FT_M)   # the model's floor, 10 ft


@pytest.mark.parametrize("airspeed_mps, period_s", [(1.0, 1.0), (8.0, 0.05), (3.0, 0.5)])
def test_stationary_standard_deviations_are_the_specifications(airspeed_mps, period_s):
    """Long runs at one altitude: each component's std within 6 % of sigma (the estimate's own
    spread over ~ a few hundred correlation lengths), its mean near zero."""
    altitude_m = 5.0
    sigma = np.array(dryden_scales(7.7, altitude_m).sigma_mps)
    length = max(dryden_scales(7.7, altitude_m).length_m)
    steps = int(400 * length / (airspeed_mps * period_s))
    turbulence = DrydenTurbulence(7.7, seed=11)
    gusts = np.array([turbulence.step(period_s, altitude_m, airspeed_mps, (0.0, 0.0, 0.0)) for _ in range(steps)])
    assert np.all(np.abs(gusts.std(axis=0) / sigma - 1) < 0.06), gusts.std(axis=0) / sigma
    assert np.all(np.abs(gusts.mean(axis=0)) < 0.25 * sigma)


def test_correlation_follows_the_distance_flown():
    """The longitudinal component's lag-one correlation is exp(-V T / L_u): faster through the
    field, the gusts change faster."""
    altitude_m = 5.0
    length_u = dryden_scales(7.7, altitude_m).length_m[0]
    for airspeed in (2.0, 10.0):
        t = DrydenTurbulence(7.7, seed=5)
        u = np.array([t.step(0.1, altitude_m, airspeed, (0.0, 0.0, 0.0))[0] for _ in range(40000)])
        rho = np.corrcoef(u[:-1], u[1:])[0, 1]
        assert rho == pytest.approx(math.exp(-airspeed * 0.1 / length_u), abs=0.01)


def test_the_seed_decides_and_the_u_axis_follows_the_mean_wind():
    a = [DrydenTurbulence(7.7, seed=1).step(0.01, 5.0, 2.0, (0.0, 0.0, 0.0)) for _ in range(2)]
    assert np.array_equal(a[0], a[1])
    assert not np.array_equal(a[0], DrydenTurbulence(7.7, seed=2).step(0.01, 5.0, 2.0, (0.0, 0.0, 0.0)))
    east = DrydenTurbulence(7.7, seed=1).step(0.01, 5.0, 2.0, (3.0, 0.0, 0.0))
    north = DrydenTurbulence(7.7, seed=1).step(0.01, 5.0, 2.0, (0.0, 3.0, 0.0))
    assert north[0] == pytest.approx(-east[1]) and north[1] == pytest.approx(east[0]) and north[2] == east[2]
    assert np.array_equal(DrydenTurbulence(0.0).step(0.01, 5.0, 2.0, (3.0, 0.0, 0.0)), np.zeros(3))


@pytest.mark.parametrize("bad", [-1.0, math.nan, math.inf])
def test_a_bad_intensity_is_named(bad):
    with pytest.raises(ValueError, match="wind20_mps must be a finite number >= 0"):
        DrydenTurbulence(bad)


def test_a_horizontal_wind_pushes_a_level_vehicle_downwind_through_the_drag():
    """Level at hover thrust in a 5 m/s north-west wind: the vehicle's horizontal velocity goes
    towards the wind's on each axis (the air-relative drag, its own coefficient per axis) without
    passing it, and the measurement reports the wind."""
    params = VehicleParams.from_yaml(default_params_path())
    wind = Disturbances(wind_east_mps=Profile.constant(-3.0), wind_north_mps=Profile.constant(4.0))
    sim = SixtonSimulator(params, wind)
    sim.place_hovering(10.0)
    for _ in range(300):
        sim.step(params.hover_mv(14.0))
    v = sim.x[3:5]
    assert 0.1 < v[0] / -3.0 < 1.0 and 0.1 < v[1] / 4.0 < 1.0, v
    assert np.array_equal(sim.measurement().wind_mps, [-3.0, 4.0, 0.0])
