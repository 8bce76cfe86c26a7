"""The MPC's flight profile against the PID on every shipped scenario, flown in process (the
nodes' own objects, sixton_orchestration/inprocess.py; the DDS runs of tests/test_scenarios.py
fly the same).

Targets (docs/guide.md "MPC profiles"; scripts/bench_flight.py prints the figures): on every paper
scenario (nominal, wind, battery and the aggressive variants) the flight profile overshoots at
most 5 % per channel, settles (2 % band) and integrates its error (IAE) no worse than the PID,
violates no hard limit and rejects the wind and the battery drop no worse than the paper
profile. Margins: settling and IAE within 2 % of the PID's (the report's 10 ms grid), the
disturbance deviation within 2 % (or 1 mm) of the paper profile's. A target the profile missed
would be listed in bench_flight.KNOWN_GAPS with the ratio to the PID that is accepted, and
asserted against it: the pitch settling of the 0.5 rad cases is (the PID's anti-windup under
saturation, issue #32, settles it sooner).

On the stress scenarios (envelope_*) the MPC never touches the ground after take-off and holds
|roll|, |pitch| <= pi/4 + 0.02 rad while the set-point asks for more.
"""
import math

import pytest
from sixton_bench import flight as bench_flight
from sixton_orchestration import scenario as scenarios

STRESS = sorted({n.removesuffix("_mpc") for n in scenarios.available() if n.startswith("envelope_")
                 and n.endswith("_mpc")})


@pytest.fixture(scope="module")
def vehicle():
    from sixton_core.vehicle import VehicleParams, default_params_path

    return VehicleParams.from_yaml(default_params_path())


@pytest.mark.parametrize("case", bench_flight.PAPER_CASES)
def test_flight_profile_meets_its_targets_against_the_pid(vehicle, case):
    flight = bench_flight.fly(case, "mpc", vehicle=vehicle)
    pid = bench_flight.fly(case, "pid", vehicle=vehicle)
    paper = bench_flight.fly(case, "mpc", {"profile": "paper"}, vehicle=vehicle)
    misses = bench_flight.target_misses(case, flight, pid, paper)
    # every miss is a known gap (bench_flight.KNOWN_GAPS, docs/guide.md "MPC profiles") within its bound
    unknown = [m for m in misses if m["known_gap"] is None]
    assert not unknown, unknown
    for m in misses:
        assert m["value"] <= m["known_gap"] * m["bound"], m
    assert flight["hard_limit_violation"] == 0
    assert flight["envelope"]["ground_contacts"] == 0


def test_the_observers_rotor_model_keeps_the_motor_lag_out_of_the_disturbance(vehicle):
    """observer_motor_lag (the flight profile's): while the 0.5 rad tilt starts and brakes, the
    disturbance estimate of roll and pitch stays small; without the rotor model the observer
    reads the rotors' lag as a disturbance of +-0.8 rad/s^2 (the stall that made the roll settle
    in 0.80 s, bench_flight.py --ablation)."""
    import dataclasses

    from sixton_orchestration import inprocess

    scenario = dataclasses.replace(scenarios.load("aggressive_wind_mpc"), duration_s=1.2)
    largest = {}
    for motor_lag in (True, False):
        law = inprocess.build_law(scenario, vehicle, {"observer_motor_lag": motor_lag})
        step, seen = law.step, []

        def recording(x, r, battery_voltage_v=None, plan=None, step=step, seen=seen):
            result = step(x, r, battery_voltage_v=battery_voltage_v, plan=plan)
            seen.append(abs(result.disturbance[:2]).max())
            return result

        law.step = recording
        inprocess.fly(scenario, vehicle=vehicle, law=law)
        largest[motor_lag] = max(seen)
    assert largest[True] < 0.3 < 0.5 < largest[False], largest


def test_the_paper_profile_still_flies_the_papers_formulation(vehicle):
    """The paper profile is kept for fidelity: its overshoot is the one the issue measured."""
    paper = bench_flight.fly("nominal", "mpc", {"profile": "paper"}, vehicle=vehicle)
    assert paper["channels"]["roll"]["overshoot_pct"] > 50  # 96 % measured: not the flight profile
    assert paper["iterations_max"] <= 2000


@pytest.mark.parametrize("case", STRESS)
def test_stress_scenarios_keep_the_mpc_off_the_ground_and_within_the_tilt_limit(vehicle, case):
    flight = bench_flight.fly(case, "mpc", vehicle=vehicle)
    env = flight["envelope"]
    assert env["ground_contacts"] == 0, env
    assert env["lowest_altitude_after_takeoff_m"] > 0.1, env
    assert env["tilt_beyond_limit_rad"] <= 0.02, env
    assert flight["hard_limit_violation"] == 0
    # and it still flies: the altitude set-point is held at the end
    assert flight["channels"]["altitude"]["steady_state_error"] < 0.05, flight["channels"]["altitude"]


def test_a_tilt_set_point_beyond_the_limit_is_held_at_the_limit_not_followed(vehicle):
    """envelope_tilt asks for 1.0 rad roll and pitch, then 1.2 rad roll: the MPC tilts to its
    lift-limited share of pi/4, not beyond, and stays in the air (the issue: it followed 1.06 rad
    for 9 s and fell). The 1.0 rad step costs altitude for a while (3.2 m lowest, measured: the
    tilt comes faster than the collective can make up its lift), regained by the end."""
    import numpy as np
    from sixton_orchestration import inprocess

    data = inprocess.fly(scenarios.load("envelope_tilt_mpc"), vehicle=vehicle)
    st = data.state
    asked = st.t >= 10.0
    assert np.max(np.abs(st["roll"][asked])) <= math.pi / 4 + 0.02
    assert np.min(st["altitude"][st.t >= 3.0]) > 2.5
    assert abs(st["altitude"][-1] - 5.0) < 0.05


@pytest.mark.parametrize(("lag_compensation_steps", "flies"), [(2, True), (0, False)])
def test_the_lag_compensation_keeps_the_mpc_flying_with_the_pids_command_delay(lag_compensation_steps, flies):
    """The nominal flight with the command acting 3 periods late on 1.5x slower motors (the
    delay_sweep campaign's worst vehicle, where the PID flies): the flight profile succeeds by the
    campaign's verdict; the same law without lag_compensation_steps loses the roll loop."""
    import dataclasses

    from sixton_core.vehicle import VehicleParams, default_params_path
    from sixton_orchestration import inprocess
    from sixton_orchestration.campaign import verdict

    slow_motors = VehicleParams.from_yaml(default_params_path()).perturbed(motor_lag_scale=1.5)
    for controller, overrides in (("mpc", {"lag_compensation_steps": lag_compensation_steps}), ("pid", None)):
        sc = dataclasses.replace(scenarios.load(f"nominal_{controller}"), command_delay_steps=3, duration_s=20.0)
        data = inprocess.fly(sc, vehicle=slow_motors, law_overrides=overrides)
        expected = flies if controller == "mpc" else True
        assert verdict(data)["success"] is expected, (controller, lag_compensation_steps)


def _airborne_doublet():
    """At 5 m from t = 5 s: roll +0.4 / -0.4 / 0 rad and pitch +0.3 / -0.3 / 0 rad, 1.5 s apart
    (the slew shaper ramps each at 1 rad/s)."""
    import dataclasses

    def sp(t, roll, pitch):
        return {"time_s": t, "roll": roll, "pitch": pitch, "yaw": 0.0, "altitude": 5.0}

    return dataclasses.replace(scenarios.load("nominal_mpc"), duration_s=11.0, wind_up=[[0.0, 0.0]],
                               battery=[[0.0, 14.0]],
                               setpoints=[sp(0.0, 0.0, 0.0), sp(5.0, 0.4, 0.3), sp(6.5, -0.4, -0.3), sp(8.0, 0.0, 0.0)])


def _doublet_figures(data, channel):
    """(IAE against the set-point from 5 s [rad s], largest overshoot of a step [% of the step],
    mean lag behind the shaped ramp over the last 0.1 s of each ramp [rad])."""
    import itertools

    import numpy as np
    from sixton_tools.report import setpoint_at

    t, y = data.state.t, data.state[channel]
    target, reference, rate = setpoint_at(data, channel), data.reference[channel], data.reference[f"{channel}_rate"]
    after = t >= 5.0 - 1e-9
    iae = float(np.sum(np.abs(y - target)[after]) * 0.01)
    changes = [*np.flatnonzero(after[1:] & (np.abs(np.diff(target)) > 1e-9)) + 1, len(t)]
    overshoot = max(100 * max(0.0, float(np.max((y[a:b] - target[a]) * np.sign(target[a] - target[a - 1]))))
                    / abs(target[a] - target[a - 1]) for a, b in itertools.pairwise(changes))
    ramping = np.flatnonzero(after & (np.abs(rate) > 1e-9))
    ends = ramping[np.r_[np.flatnonzero(np.diff(ramping) > 1), len(ramping) - 1]]
    lag = float(np.mean([np.mean((reference[e - 9:e + 1] - y[e - 9:e + 1]) * np.sign(rate[e])) for e in ends]))
    return iae, overshoot, lag


def test_the_reference_plan_takes_out_the_lag_behind_the_shaped_ramp(vehicle):
    """Issue #32: with its references held over the horizon (and led along their rates,
    bench_tracking.WITHOUT_PLAN) the flight profile lags a 1 rad/s ramp (the test measures by how much) and
    integrates more error against the set-point than the PID behind the same shaper. With the
    shaper's plan as the stage references (tilt_preview, the flight profile) the lag is gone and
    the MPC's roll and pitch IAE against the set-point are within the PID's, with at most 5 %
    overshoot (scripts/bench_tracking.py measures it on random programs)."""
    from sixton_bench import tracking as bench_tracking
    from sixton_orchestration import inprocess

    scenario = _airborne_doublet()
    pid = inprocess.fly(scenario.with_overrides(controller="pid"), vehicle=vehicle)
    held = inprocess.fly(scenario, vehicle=vehicle, law_overrides=bench_tracking.WITHOUT_PLAN)
    planned = inprocess.fly(scenario, vehicle=vehicle)
    for channel in ("roll", "pitch"):
        pid_iae, _, _ = _doublet_figures(pid, channel)
        held_iae, _, held_lag = _doublet_figures(held, channel)
        iae, overshoot, lag = _doublet_figures(planned, channel)
        assert held_lag > 0.06 and held_iae > pid_iae, (channel, held_lag, held_iae, pid_iae)
        assert abs(lag) < 0.02 and iae <= pid_iae and overshoot <= 5.0, (channel, lag, iae, pid_iae, overshoot)


def test_every_ablation_and_what_if_row_is_a_law_that_builds(vehicle):
    """bench_flight.py --ablation takes back one flight-profile change per row: each row, with the
    settings that change needs beside it, must still be a valid law (a row the profile outgrew
    stopped the benchmark half-way)."""
    from sixton_mpc.parameters import build_controller

    for name, overrides in bench_flight.ABLATION.items():
        assert build_controller(vehicle, dict(overrides)) is not None, name
