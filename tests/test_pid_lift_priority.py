"""The PID's priorities under saturation, flown in process (issue #32): lift first, then roll and
pitch, then yaw. On a low battery (eq. 1's rotor limits through the battery map: at 11.9 V the
upper rotors reach 1.39x their hover thrust, the lower 1.67x) tilts of 0.6 and 1.0 rad are more
than the rotors can carry with any room to spare; the PID caps the tilt at what its lift share
carries at the measured voltage, and never touches the ground while the reference asks for
0.5 m or more (before: it sank to the ground in each of these programs)."""
import math

import numpy as np
import pytest
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

EQ7 = {"roll": 0.2618, "pitch": -0.2618, "yaw": 0.7854, "altitude": 5.0}
PROGRAMS = {
    # 11.9 V: 0.6 rad climbing to 10 m, the opposite tilt descending to 2 m, a 4 m/s updraft at 14 s
    "swing": {"setpoints": [dict(EQ7, time_s=0.0), dict(EQ7, time_s=5.0, roll=0.6, pitch=-0.6, altitude=10.0),
                            dict(EQ7, time_s=12.0, roll=-0.6, pitch=0.6, altitude=2.0),
                            dict(EQ7, time_s=22.0, roll=0.0, pitch=0.0)],
              "disturbances": {"wind_up": [[0.0, 0.0], [14.0, 0.0], [14.5, 4.0]], "battery": [[0.0, 11.9]]}},
    # the battery sagging 14 -> 11.9 V while tilted 0.6 rad climbing to 9 m
    "sag": {"setpoints": [dict(EQ7, time_s=0.0), dict(EQ7, time_s=5.0, roll=0.6, pitch=-0.6, altitude=9.0),
                          dict(EQ7, time_s=22.0, roll=0.0, pitch=0.0)],
            "disturbances": {"wind_up": [[0.0, 0.0]], "battery": [[0.0, 14.0], [5.0, 14.0], [15.0, 11.9]]}},
    # 11.9 V: set-points of 1.0 rad while climbing to 10 m
    "tilt_1_rad": {"setpoints": [dict(EQ7, time_s=0.0), dict(EQ7, time_s=6.0, roll=1.0, pitch=-1.0, altitude=10.0),
                                 dict(EQ7, time_s=18.0, roll=0.0, pitch=0.0)],
                   "disturbances": {"wind_up": [[0.0, 0.0]], "battery": [[0.0, 11.9]]}},
}


@pytest.fixture(scope="module")
def vehicle():
    from sixton_core.vehicle import VehicleParams, default_params_path

    return VehicleParams.from_yaml(default_params_path())


def fly(name: str, vehicle):
    scenario = scenarios.parse({"controller": "pid", "mode": "lockstep", "duration_s": 30.0,
                                "shaper": {"mode": "slew"}, **PROGRAMS[name]}, f"low_battery_{name}")
    law = inprocess.build_law(scenario, vehicle)
    return inprocess.fly(scenario, vehicle=vehicle, law=law), law


@pytest.mark.parametrize("name", sorted(PROGRAMS))
def test_a_low_battery_never_brings_the_pid_to_the_ground(vehicle, name):
    from sixton_tools.report import envelope_metrics, setpoint_at

    data, law = fly(name, vehicle)
    st = data.state
    airborne = np.flatnonzero(st["altitude"] > 0.3)[0]
    asked = setpoint_at(data, "altitude") >= 0.5
    on_ground = np.asarray(st["on_ground"], dtype=bool)
    touching = on_ground[airborne:] & asked[airborne:]
    assert not np.any(touching), f"on the ground at {st.t[airborne:][touching][:1]} s"
    assert envelope_metrics(data)["ground_contacts"] == 0
    # the tilt it reached: within the lift share's cap at the measured voltage (plus the attitude
    # loop's own overshoot of a step), not the set-point's
    cap = np.array([math.acos(min(1.0, law.lift_cos_min(v))) for v in st["battery_voltage"]])
    tilt = np.arccos(np.clip(np.cos(st["roll"]) * np.cos(st["pitch"]), -1.0, 1.0))
    assert np.max(tilt[airborne:] - cap[airborne:]) < 0.1
    # and it still flies the program's end: level at 5 m
    assert abs(st["altitude"][-1] - 5.0) < 0.1
