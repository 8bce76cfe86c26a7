"""The MPC control law: closed loop on the linear and the nonlinear model, failsafe, iteration cap."""
import math

import numpy as np
import pytest
from python_law import PythonMpcLaw as MpcController
from qp_data import closed_loop
from sixton_core.control_result import SOLVER_MAX_ITERATIONS, SOLVER_NONE, SOLVER_SOLVED
from sixton_core.paper import EQ7_REFERENCE
from sixton_mpc.design import SolverSettings
from sixton_mpc.formulation import MpcSettings
from sixton_sim.simulator import Disturbances, Profile

EQ7 = np.array(EQ7_REFERENCE)


def fly_nonlinear(vehicle, controller, disturbances, seconds, reference=EQ7):
    """The closed loop with the reference held (the shaper off): states and commands."""
    target = np.asarray(reference)[[0, 2, 4, 6]]
    states, results = closed_loop(controller, vehicle, seconds, target, disturbances, shaping="off")
    return states, np.array([r.mv for r in results])


def test_linear_closed_loop_reaches_eq_7(vehicle):
    ctl = MpcController(vehicle, MpcSettings(), SolverSettings())
    x = np.zeros(8)
    x[6] = 0.1
    for _ in range(800):
        result = ctl.step(x, EQ7)
        assert result.solver_status == SOLVER_SOLVED
        x = ctl.model.A @ x + ctl.model.B @ ctl.model.normalised_from_mv(result.mv)
    assert np.allclose(x, EQ7, atol=1e-3)


@pytest.mark.parametrize("case", ["nominal", "wind", "battery"])
def test_nonlinear_closed_loop_tracks_eq_7_without_offset(vehicle, case):
    disturbances = {"nominal": Disturbances(),
                    "wind": Disturbances(wind_up_mps=Profile.from_points([0, 0, 10, 0, 20, 5], "wind")),
                    "battery": Disturbances(battery_voltage_v=Profile.from_points([0, 14, 10, 14, 20, 11.9], "b"))}
    ctl = MpcController(vehicle, MpcSettings(), SolverSettings())
    states, commands = fly_nonlinear(vehicle, ctl, disturbances[case], 25.0)
    final = states[-200:]  # the last 2 s, after the disturbance has stopped changing at 20 s
    assert np.max(np.abs(final - EQ7), axis=0)[[0, 2, 4, 6]] == pytest.approx(0, abs=0.01)
    lo, hi = ctl.model.mv_min, ctl.model.mv_max
    assert np.all(commands >= lo - 1e-9) and np.all(commands <= hi + 1e-9)
    # the setpoint respects the soft limits, so they hold all the way
    assert np.max(np.abs(states[:, [0, 2]])) <= math.pi / 4 and np.min(states[:, 6]) >= 0.1 - 1e-9


def test_osqp_and_gpad_command_the_same_flight(vehicle):
    gp = MpcController(vehicle, MpcSettings(), SolverSettings(solver="gpad", eps=1e-5, max_iter=20000))
    os_ = MpcController(vehicle, MpcSettings(), SolverSettings(solver="osqp", eps=1e-5, max_iter=20000))
    _, cmd_gpad = fly_nonlinear(vehicle, gp, Disturbances(), 3.0)
    _, cmd_osqp = fly_nonlinear(vehicle, os_, Disturbances(), 3.0)
    rel = np.abs(cmd_gpad - cmd_osqp) / (ctl_range := gp.model.mv_max - gp.model.mv_min)
    assert ctl_range.min() > 0 and np.max(rel) < 0.01


def test_float_solver_flies_the_nominal_case(vehicle):
    ctl = MpcController(vehicle, MpcSettings(), SolverSettings(precision="float"))
    states, _ = fly_nonlinear(vehicle, ctl, Disturbances(), 10.0)
    assert np.max(np.abs(states[-100:] - EQ7)[:, [0, 2, 4, 6]]) < 0.01


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_nan_state_or_reference_gives_the_failsafe(vehicle, bad):
    ctl = MpcController(vehicle, MpcSettings(), SolverSettings())
    x = np.zeros(8)
    x[2] = bad
    result = ctl.step(x, EQ7)
    assert result.solver_status == SOLVER_NONE and "state has NaN/inf" in result.failsafe_reason
    assert np.allclose(result.mv, 0.97 * ctl.model.mv_trim)
    r = EQ7.copy()
    r[6] = bad
    assert "reference has NaN/inf" in ctl.step(np.zeros(8), r).failsafe_reason


def test_iteration_cap_still_commands_within_the_hard_limits(vehicle):
    # the exact finish off: from no rows at all it now solves this QP before the first iteration
    ctl = MpcController(vehicle, MpcSettings(), SolverSettings(max_iter=2, warm_start=False, exact_finish=False))
    x = np.zeros(8)
    x[6] = 0.1
    far = EQ7.copy()
    far[6] = 500.0  # a wild reference: the first iterates are far outside the limits
    result = ctl.step(x, far)
    assert result.solver_status == SOLVER_MAX_ITERATIONS and result.iterations == 2
    assert np.all(result.mv >= ctl.model.mv_min) and np.all(result.mv <= ctl.model.mv_max)
    assert result.saturated


def _turn(law, offset_rad: float, steps: int = 150) -> tuple[np.ndarray, list]:
    """The law's commands for a heading turning at 0.8 rad/s from 2.9 + offset rad, the
    reference 0.1 rad ahead, both given wrapped to (-pi, pi] (as the simulator and the shaper
    publish them); hovering at 4 m. Also whether each step lay in the certified envelope."""
    from sixton_core.angles import wrap_angle

    mvs, inside = [], []
    for k in range(steps):
        heading = 2.9 + offset_rad + 0.008 * k
        x = np.array([0.0, 0.0, 0.0, 0.0, wrap_angle(heading), 0.8, 4.0, 0.0])
        r = np.array([0.0, 0.0, 0.0, 0.0, wrap_angle(heading + 0.1), 0.8, 4.0, 0.0])
        result = law.step(x, r, 14.0)
        mvs.append(result.mv)
        inside.append(result.within_envelope)
    return np.array(mvs), inside


def test_a_turn_across_the_seam_commands_as_one_that_does_not_cross_it(vehicle):
    """The law does not depend on where north is: a turn whose wrapped heading and reference
    jump by 2 pi at +-pi (steps 20..30) commands what the same turn 1.6 rad earlier (no jump)
    does; the observer, the lag prediction and the yaw limiter never see the jump, and every
    step stays inside the certified envelope."""
    from sixton_mpc.parameters import build_controller

    law = build_controller(vehicle, {})
    crossing, inside = _turn(law, 0.0)
    law.reset()
    calm, inside_calm = _turn(law, -1.6)
    gap = np.max(np.abs(crossing - calm), axis=1) / np.max(law.model.mv_half_range)
    assert gap.max() < 1e-6, (gap.max(), int(gap.argmax()))
    assert all(inside) and all(inside_calm)
    # and the memory of the continued heading goes with reset(): a fresh start at the seam flies the same
    law.reset()
    again, _ = _turn(law, 0.0)
    assert np.array_equal(again, crossing)
