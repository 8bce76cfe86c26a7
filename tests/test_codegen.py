"""The law of the product (sixton_mpc.controller.MpcController: the generated C step,
sixton_mpc/codegen.py, sixton_mpc/step/sixton_mpc_step.c) is its Python oracle's
(ros_ws/src/sixton_mpc/test/python_law.py): on every paper scenario, both profiles, the C step
fed the oracle's own closed loop (the same state, reference, plan and voltage every period, each
keeping its own observer, filters and warm start) gives the same command within 1e-9 of the
rotors' half range in double and 1e-3 in float, with the same GPAD iteration counts and statuses;
flown alone, it flies the oracle's flight."""
import math
import sys

import numpy as np
import pytest
from testenv import REPO

sys.path.insert(0, str(REPO / "ros_ws" / "src" / "sixton_mpc" / "test"))
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

PAPER = ["nominal_mpc", "wind_mpc", "battery_mpc", "aggressive_wind_mpc", "aggressive_battery_mpc"]


class Shadow:
    """The oracle flying, the product's C step answering the same inputs beside it."""

    def __init__(self, law, generated):
        self.law, self.generated, self.rows = law, generated, []

    def __getattr__(self, name):
        return getattr(self.law, name)

    def step(self, x, r, battery_voltage_v=None, plan=None):
        a = self.law.step(x, r, battery_voltage_v=battery_voltage_v, plan=plan)
        b = self.generated.step(x, r, battery_voltage_v=battery_voltage_v, plan=plan)
        gap = float(np.max(np.abs(a.mv - b.mv) / self.law.model.mv_half_range))
        self.rows.append((gap, (a.iterations, a.exact_finish_steps), (b.iterations, b.exact_finish_steps),
                          a.solver_status, b.solver_status, a.failsafe_reason, b.failsafe_reason))
        return a


def python_twin(law):
    """The oracle of a product law: the same design, the Python step."""
    from python_law import PythonMpcLaw

    return PythonMpcLaw(law._vehicle, law.settings, law.solver_settings, law.observer_settings,
                        failsafe_mv_scale=0.97, envelope=law.envelope)


def shadow_flight(name: str, overrides: dict) -> list[tuple]:
    scenario = scenarios.load(name)
    law = inprocess.build_law(scenario, inprocess_vehicle(), overrides)
    shadow = Shadow(python_twin(law), law)
    inprocess.fly(scenario, vehicle=inprocess_vehicle(), law=shadow)
    return shadow.rows


def inprocess_vehicle():
    from sixton_core.vehicle import load_vehicle

    return load_vehicle()


def assert_same(rows, tolerance, steps=3001):
    gaps = np.array([row[0] for row in rows])
    assert len(rows) == steps
    assert gaps.max() <= tolerance, (gaps.max(), int(gaps.argmax()))
    assert [row[1] for row in rows] == [row[2] for row in rows], "iteration or exact-finish counts differ"
    assert [row[3] for row in rows] == [row[4] for row in rows], "solver statuses differ"
    assert [row[5] for row in rows] == [row[6] for row in rows], "failsafe reasons differ"


@pytest.mark.parametrize("profile", ["flight", "paper"])
@pytest.mark.parametrize("name", PAPER)
def test_generated_double_step_equals_the_python_law(name, profile):
    rows = shadow_flight(name, {"profile": profile})
    assert_same(rows, 1e-9)
    assert max(sum(row[1]) for row in rows) > 0   # the solver worked on these QPs


@pytest.mark.parametrize("profile", ["flight", "paper"])
@pytest.mark.parametrize("name", ["nominal_mpc", "aggressive_wind_mpc"])
def test_generated_float_step_equals_the_python_float_law(name, profile):
    assert_same(shadow_flight(name, {"profile": profile, "precision": "float"}), 1e-3)


def test_generated_step_equals_the_python_law_across_the_yaw_seam():
    """The seam program (yaw_seam_mpc: the reference heading given wrapped, across +-pi twice):
    the C step continues the heading as the oracle does."""
    assert_same(shadow_flight("yaw_seam_mpc", {"profile": "flight"}), 1e-9, steps=2401)


def test_a_generated_step_of_another_configuration_is_told_apart():
    # the comparison can fail: a step generated with one state weight changed differs
    from sixton_mpc.parameters import build_controller

    law = python_twin(build_controller(inprocess_vehicle(), {}))
    other = build_controller(inprocess_vehicle(), {"state_weights": [10, 0.2, 10, 0.6, 20, 1, 2, 1.1]})
    shadow = Shadow(law, other)
    inprocess.fly(scenarios.load("nominal_mpc"), vehicle=inprocess_vehicle(), law=shadow)
    assert max(row[0] for row in shadow.rows) > 1e-6


def test_the_product_law_flies_the_oracles_flight():
    scenario = scenarios.load("wind_mpc")
    product_law = inprocess.build_law(scenario, inprocess_vehicle())
    assert type(product_law).__name__ == "MpcController"
    product = inprocess.fly(scenario, law=product_law)
    oracle = inprocess.fly(scenario, law=python_twin(product_law))
    for key in ("roll", "pitch", "yaw", "altitude"):
        assert np.max(np.abs(oracle.state[key] - product.state[key])) < 1e-9, key


def test_failsafe_and_standby_tracking_match():
    from sixton_mpc.parameters import build_controller

    twin = build_controller(inprocess_vehicle(), {})
    law = python_twin(twin)
    x = np.array([0.02, 0.0, -0.01, 0.0, 0.1, 0.0, 1.0, 0.0])
    r = np.array([0.1, 0.0, 0.0, 0.0, 0.2, 0.0, 2.0, 0.0])
    for bad, reason in ((0, "state has NaN/inf"), (1, "reference has NaN/inf")):
        args = [x.copy(), r.copy()]
        args[bad][3] = math.nan
        a, b = law.step(*args), twin.step(*args)
        assert a.failsafe_reason == b.failsafe_reason == reason
        assert np.array_equal(a.mv, b.mv)
    # the reference plan (tilt_preview): a NaN in the rows read is the failsafe, a short plan an error
    assert law.plan_steps > 0
    values = np.tile([0.1, 0.0, 0.2, 2.0], (law.plan_steps, 1))
    rates = np.zeros_like(values)
    bad = values.copy()
    bad[law.plan_steps - 1, 1] = math.nan
    a, b = law.step(x, r, plan=(bad, rates)), twin.step(x, r, plan=(bad, rates))
    assert a.failsafe_reason == b.failsafe_reason == "reference plan has NaN/inf"
    bad[law.plan_steps - 1, 1], bad[0, 3] = 0.0, math.nan      # altitude is not read
    a, b = law.step(x, r, plan=(bad, rates)), twin.step(x, r, plan=(bad, rates))
    assert a.failsafe_reason == b.failsafe_reason == ""
    assert np.max(np.abs(a.mv - b.mv) / law.model.mv_half_range) < 1e-9
    for controller in (law, twin):
        with pytest.raises(ValueError, match="reference plan"):
            controller.step(x, r, plan=(values[:-1], rates[:-1]))
    law.reset()
    twin.reset()
    hover = law.model.mv_trim * 1.02
    for _ in range(50):   # a standby tracking another controller's commands, then taking over
        law.step(x, r, 12.5)
        twin.step(x, r, 12.5)
        law.track(hover)
        twin.track(hover)
    a, b = law.step(x, r, 12.5), twin.step(x, r, 12.5)
    assert np.max(np.abs(a.mv - b.mv) / law.model.mv_half_range) < 1e-9
    assert a.iterations == b.iterations


def test_the_law_solves_with_gpad():
    from sixton_mpc.formulation import MpcConfigError
    from sixton_mpc.parameters import build_controller

    with pytest.raises(MpcConfigError, match=r"parameter 'solver'.*GPAD"):
        build_controller(inprocess_vehicle(), {"solver": "osqp"})
    with pytest.raises(MpcConfigError, match="implementation"):
        build_controller(inprocess_vehicle(), {"implementation": "generated"})   # one law: no such parameter


def test_the_codegen_command_writes_a_bundle_and_names_a_bad_input(tmp_path):
    """``python -m sixton_mpc.codegen`` (docs/guide.md): a bundle for the node's parameters, and
    one line naming what is wrong otherwise (never a traceback)."""
    import subprocess

    from testenv import child_env

    def run(*args):
        return subprocess.run([sys.executable, "-m", "sixton_mpc.codegen", *args], env=child_env(),
                              capture_output=True, text=True, timeout=300)

    done = run("--out", str(tmp_path / "bundle"), "--set", "profile=paper")
    assert done.returncode == 0 and "wrote the" in done.stdout, done.stderr
    assert (tmp_path / "bundle" / "sixton_mpc_step.c").is_file()
    for args, named in ((["--set", "horizon=0"], "horizon"), (["--vehicle", str(tmp_path / "none.yaml")], "none.yaml"),
                        (["--set", "horizon=[1"], "--set horizon")):
        bad = run("--out", str(tmp_path / "bad"), *args)
        assert bad.returncode == 2 and named in bad.stderr and "Traceback" not in bad.stderr, bad.stderr


@pytest.mark.parametrize("name, lever, value", [
    # the climb rows' braking limit, blended in with the sink rate
    ("envelope_low_voltage_descent_mpc", "braking_acceleration_limit_mps2", 3.0),
    # the climb rows' settled limit, once roll, pitch and the yaw turn have arrived
    ("nominal_mpc", "settled_climb_acceleration_limit_mps2", 4.5),
])
def test_the_product_law_flies_the_oracles_flight_with_a_climb_row_lever(name, lever, value):
    """The step moves the climb rows' bound by the state (braking_acceleration_limit_mps2,
    settled_climb_acceleration_limit_mps2): the product flies the oracle's flight with the lever
    on, and the lever changes that flight (the rows bind). Flown alone, not shadowed: with the
    rows binding the shadowed step's observer (fed its own commands, not the applied ones) drifts
    from the oracle's."""
    base = {"profile": "flight", "acceleration_limits": [0.0, 0.0, 0.0, 5.0 if "braking" in lever else 3.5]}
    scenario = scenarios.load(name)
    flights = {}
    for on in (value, 0.0):
        product_law = inprocess.build_law(scenario, inprocess_vehicle(), {**base, lever: on})
        flights[on] = inprocess.fly(scenario, vehicle=inprocess_vehicle(), law=product_law)
        if on:
            oracle = inprocess.fly(scenario, vehicle=inprocess_vehicle(), law=python_twin(product_law))
            for key in ("roll", "pitch", "yaw", "altitude"):
                assert np.max(np.abs(oracle.state[key] - flights[on].state[key])) < 1e-9, key
    assert np.max(np.abs(flights[value].state["altitude"] - flights[0.0].state["altitude"])) > 1e-3
