"""scripts/bench_altitude.py's rule (issue #32): the candidate it chooses on the training seed,
and what it adopts once the paper's targets have judged it."""

import pytest


def _figures(successes: int, roll=1.0, pitch=1.0, yaw=4.0, altitude=12.0) -> dict:
    return {"successes": successes, "median_iae": {"roll": roll, "pitch": pitch, "yaw": yaw, "altitude": altitude}}


def test_the_rule_takes_the_lowest_altitude_error_among_the_candidates_that_give_up_nothing():
    from sixton_bench import altitude as bench_altitude

    figures = {"pid": _figures(90, altitude=10.0),          # the bar, never a candidate
               "base": _figures(99),
               "fewer_successes": _figures(98, altitude=10.5),
               "yaw_worse": _figures(99, yaw=4.0 * 1.03, altitude=10.6),
               "roll_within_2pct": _figures(99, roll=1.019, altitude=11.5),
               "higher": _figures(100, altitude=12.5)}
    assert bench_altitude.ranked(figures) == ["roll_within_2pct", "base", "higher"]
    del figures["roll_within_2pct"]
    assert bench_altitude.ranked(figures) == ["base", "higher"]


def test_a_choice_that_misses_a_paper_target_is_not_adopted():
    from sixton_bench import altitude as bench_altitude

    misses = {"best": ["nominal roll overshoot_pct 7.8 > target 5.0"], "next": [], "third": []}
    assert bench_altitude.adopt(["best", "next", "base", "third"], misses.get) == ("next", {"best": misses["best"],
                                                                                             "next": []})
    assert bench_altitude.adopt(["best", "base", "next"], misses.get) == ("base", {"best": misses["best"]})
    assert bench_altitude.adopt(["base", "best"], misses.get) == ("base", {})


def test_the_paper_targets_judge_the_profile_and_a_faster_climb():
    """On the nominal case the flight profile as shipped misses no paper target (every case:
    tests/test_flight_quality.py); a 5 m/s^2 climb row (study 3's choice on the training seed)
    misses its roll overshoot target: what the judgement is there for."""
    from sixton_bench import altitude as bench_altitude

    assert bench_altitude.paper_target_misses({}, ("nominal",)) == []
    misses = bench_altitude.paper_target_misses(bench_altitude.CANDIDATES["climb5_brake3.5"], ("nominal",))
    assert any(m.startswith("nominal roll overshoot_pct") for m in misses), misses


def test_every_candidate_is_a_valid_mpc_block():
    from sixton_bench import altitude as bench_altitude
    from sixton_orchestration import scenario

    for name, block in bench_altitude.CANDIDATES.items():
        scenario.check_controller_block("mpc", block, name)
    with pytest.raises(scenario.ScenarioError, match="acceleration_limits"):
        scenario.check_controller_block("mpc", {"acceleration_limits": [0.0, 0.0]}, "x")


def test_every_candidate_builds_the_law_it_names():
    """A block the schema takes can still name a law that cannot be built (a sink limit beyond what
    the rotors can give): each candidate builds, as its runs would."""
    from sixton_bench import altitude as bench_altitude
    from sixton_core.vehicle import VehicleParams, default_params_path
    from sixton_mpc.parameters import build_controller

    vehicle = VehicleParams.from_yaml(default_params_path())
    for name, block in bench_altitude.CANDIDATES.items():
        assert build_controller(vehicle, block) is not None, name

