"""Report metrics against responses whose figures are known in closed form."""
import math

import numpy as np
import pytest
from sixton_tools.report import channel_metrics, disturbance_window, envelope_metrics, setpoint_at
from sixton_tools.run_data import RunData, Series


def test_second_order_step_overshoot_and_settling_are_the_textbook_values():
    zeta, wn = 0.5, 4.0
    t = np.arange(0, 20, 0.001)
    wd = wn * math.sqrt(1 - zeta**2)
    y = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    m = channel_metrics(t, y, 1.0)
    assert m.overshoot_pct == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)), rel=1e-3)
    # last entry into the 2 % band: where the envelope exp(-zeta wn t)/sqrt(1-zeta^2) ... bounds it
    assert 1.5 < m.settling_time_s < 4.0 / (zeta * wn) + 0.1
    assert m.steady_state_error < 1e-6


def _run(t, roll, pitch=None, altitude=None, setpoint_roll=0.3, wind=None, on_ground=None):
    n = len(t)
    zeros = np.zeros(n)
    state = Series(t, {"roll": roll, "pitch": zeros if pitch is None else pitch, "yaw": zeros,
                       "altitude": np.full(n, 5.0) if altitude is None else altitude, "roll_rate": zeros,
                       "pitch_rate": zeros, "yaw_rate": zeros, "climb_rate": zeros, "battery_voltage": np.full(n, 14.0),
                       "wind_up": zeros if wind is None else wind,
                       "on_ground": np.zeros(n, bool) if on_ground is None else on_ground})
    sp = Series(np.array([0.0]), {"roll": np.array([setpoint_roll]), "pitch": np.zeros(1), "yaw": np.zeros(1),
                                 "altitude": np.array([5.0])})
    from sixton_core.vehicle import VehicleParams, default_params_path

    lo, hi = VehicleParams.from_yaml(default_params_path()).mv_limits()
    mv = np.tile((lo + hi) / 2, (n, 1))
    mv[n // 2, 0] = hi[0]     # one step with rotor 1 at its limit
    return RunData(bag=None, state=state, reference=sp, setpoint=sp, command=Series(t, {"mv": mv}),
                   status=Series(t, {}), controller="mpc", solver="", counts={})


def test_envelope_metrics_count_what_was_planted():
    t = np.arange(0, 10, 0.01)
    roll = np.where((t > 2) & (t < 3), math.pi / 4 + 0.05, 0.3)   # 1 s beyond the limit by 0.05 rad
    altitude = np.where(t < 1, 0.1, 5.0)
    altitude[(t > 6) & (t < 6.5)] = 0.1                           # one touch-down after take-off
    on_ground = altitude <= 0.1
    e = envelope_metrics(_run(t, roll, altitude=altitude, on_ground=on_ground))
    assert e["tilt_beyond_limit_rad"] == pytest.approx(0.05)
    assert e["time_beyond_limit_s"] == pytest.approx(0.99, abs=0.02)
    assert e["time_beyond_limit_tolerance_s"] == pytest.approx(0.99, abs=0.02)
    assert e["lowest_altitude_after_takeoff_m"] == pytest.approx(0.1)
    assert e["ground_contacts"] == 1
    assert e["hard_limit_steps"] == 1


def test_setpoint_series_and_disturbance_window():
    t = np.arange(0, 10, 0.01)
    wind = np.interp(t, [0, 3, 5, 10], [0, 0, 2, 2])
    data = _run(t, np.zeros(len(t)), wind=wind)
    assert np.all(setpoint_at(data, "roll") == 0.3)
    window = disturbance_window(data, after_s=1.0)
    assert t[window][0] == pytest.approx(3.0, abs=0.011) and t[window][-1] == pytest.approx(6.0, abs=0.011)
