"""The MPC's parameter schema: one default per parameter (the profile's dataclasses), every
field declared, a wrong name, type or range an MpcConfigError naming it."""
import dataclasses

import pytest
from sixton_mpc.design import PROFILES, ObserverSettings, SolverSettings
from sixton_mpc.formulation import MpcConfigError, MpcSettings
from sixton_mpc.parameters import (
    ENVELOPE_NAMES,
    LAW_NAMES,
    MPC_NAMES,
    OBSERVER_NAMES,
    SOLVER_NAMES,
    build_controller,
    defaults,
    profile_differences,
    resolve,
)


def test_every_settings_field_is_a_declared_parameter_and_nothing_else():
    assert set(MPC_NAMES) == {f.name for f in dataclasses.fields(MpcSettings)}
    assert set(SOLVER_NAMES) == {f.name for f in dataclasses.fields(SolverSettings)}
    observer_fields = {f.name for f in dataclasses.fields(ObserverSettings)}
    assert {n.removeprefix("observer_") for n in OBSERVER_NAMES} == observer_fields
    assert len(LAW_NAMES) == len(MPC_NAMES) + len(SOLVER_NAMES) + len(OBSERVER_NAMES) + len(ENVELOPE_NAMES)


@pytest.mark.parametrize("profile", sorted(PROFILES))
def test_defaults_are_the_profiles_dataclass_values(profile):
    settings, solver, observer = PROFILES[profile]
    values = defaults(profile)
    for name in MPC_NAMES:
        expected = getattr(settings, name)
        assert values[name] == (list(expected) if isinstance(expected, tuple) else expected), name
    assert values["max_iter"] == solver.max_iter and values["observer_enabled"] == observer.enabled


def test_the_paper_profile_is_the_papers_formulation():
    paper = PROFILES["paper"][0]
    assert (paper.horizon, paper.control_horizon, paper.constraint_horizon, paper.sample_time_s) == (20, 1, 5, 0.01)
    assert paper.state_weights == (10.0, 0.1, 10.0, 0.1, 20.0, 1.0, 10.0, 0.5)
    assert paper.terminal_cost == "none" and paper.kinematics == "hover" and paper.acceleration_limits == (0, 0, 0, 0)
    # the flight profile keeps the paper's prediction and constraint horizons, Ts and limits; of
    # the control horizon it grows to two blocked moves (the first held 50 ms, controller.py)
    changed = profile_differences("flight")
    for kept in ("horizon", "constraint_horizon", "sample_time_s", "max_tilt_rad"):
        assert kept not in changed
    assert changed["control_horizon"] == (1, 2) and changed["move_block_steps"] == (1, 5)
    assert changed["lag_compensation_steps"] == (0, 2)


@pytest.mark.parametrize(("params", "message"), [
    ({"state_wieghts": [1.0] * 8}, r"unknown MPC parameter\(s\) \['state_wieghts'\]; allowed: .*'state_weights'"),
    ({"horizon": 2.5}, "parameter 'horizon' must be an integer"),
    ({"horizon": 0}, r"parameter 'horizon' must be in \[1, 200\]"),
    ({"warm_start": "yes"}, "parameter 'warm_start' must be true or false"),
    ({"state_weights": [1.0, 2.0]}, "parameter 'state_weights' must be a list of 8 finite numbers"),
    ({"eps": float("nan")}, "parameter 'eps' must be a finite number"),
    ({"profile": "race"}, r"parameter 'profile' must be one of \['flight', 'paper'\]"),
    ({"profile": ["flight"]}, r"parameter 'profile' must be one of \['flight', 'paper'\]"),
    ({"acceleration_limits": [0.0, 0.0, -1.0, 0.0]}, "acceleration_limits"),
    # a yaw limit the rotors cannot reach either way (1.65 / 2.23 rad/s^2): rows that never bind
    ({"acceleration_limits": [0.0, 0.0, 2.5, 3.5]},
     r"'acceleration_limits' \[2\] = 2.5 is at or above what the rotors can give the yaw .* never bind"),
    ({"sink_acceleration_limit_mps2": 30.0}, r"'sink_acceleration_limit_mps2' = 30 is at or above .* never bind"),
    ({"acceleration_limits": [0.0] * 4, "sink_acceleration_limit_mps2": 2.0},
     "'sink_acceleration_limit_mps2' must be >= 0 .* needs acceleration_limits"),
    ({"braking_acceleration_limit_mps2": 30.0}, r"'braking_acceleration_limit_mps2' = 30 is at or above .* never bind"),
    ({"acceleration_limits": [0.0] * 4, "sink_acceleration_limit_mps2": 0.0, "braking_acceleration_limit_mps2": 2.0},
     "'braking_acceleration_limit_mps2' must be >= 0 .* needs acceleration_limits"),
    ({"braking_blend_speed_mps": 0.0}, r"parameter 'braking_blend_speed_mps' must be in \[0.001, 100"),
    ({"settled_climb_acceleration_limit_mps2": 30.0},
     r"'settled_climb_acceleration_limit_mps2' = 30 is at or above .* never bind"),
    ({"acceleration_limits": [0.0] * 4, "sink_acceleration_limit_mps2": 0.0,
      "settled_climb_acceleration_limit_mps2": 2.0},
     "'settled_climb_acceleration_limit_mps2' must be >= 0 .* needs acceleration_limits"),
    ({"climb_settle_band_rad": 0.0}, r"parameter 'climb_settle_band_rad' must be in \[0.0001, 10"),
])
def test_bad_parameters_name_the_field(vehicle, params, message):
    with pytest.raises(MpcConfigError, match=message):
        build_controller(vehicle, params)


def test_a_given_value_overrides_the_profile_and_nothing_else():
    resolved = resolve({"profile": "paper", "horizon": 30})
    assert resolved["horizon"] == 30
    assert {k: v for k, v in resolved.items() if k != "horizon"} == {k: v for k, v in defaults("paper").items()
                                                                       if k != "horizon"}
