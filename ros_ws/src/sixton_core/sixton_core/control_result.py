"""What one control step returns, for every control law (MPC, PID): the command and everything
ControllerStatus reports (no ROS in the type; the status codes are the message's constants)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from sixton_msgs.msg import ControllerStatus

# ControllerStatus.solver_status values, taken from the message (the contract)
SOLVER_NONE = ControllerStatus.SOLVER_NONE
SOLVER_SOLVED = ControllerStatus.SOLVER_SOLVED
SOLVER_MAX_ITERATIONS = ControllerStatus.SOLVER_MAX_ITERATIONS
SOLVER_INFEASIBLE = ControllerStatus.SOLVER_INFEASIBLE
SOLVER_INVALID_INPUT = ControllerStatus.SOLVER_INVALID_INPUT
SOLVER_SOLVED_INACCURATE = ControllerStatus.SOLVER_SOLVED_INACCURATE
ITERATION_BOUND_SATURATED = ControllerStatus.ITERATION_BOUND_SATURATED


def iteration_bound_text(bound: int) -> str:
    """ControllerStatus.iteration_bound as a reader should take it: "none", the number, or
    "> 2000000000 (saturated)" where the certificate exceeds what the field holds."""
    if not bound:
        return "none"
    return f"> {ITERATION_BOUND_SATURATED} (saturated)" if bound >= ITERATION_BOUND_SATURATED else str(int(bound))



@dataclass
class ControlResult:
    """One control step: the motor command and everything ControllerStatus reports."""

    mv: np.ndarray
    solver_status: int
    iterations: int
    solve_time_s: float
    cost: float
    violation: float
    slack_stage: float
    slack_terminal: float
    saturated: bool
    failsafe_reason: str = ""
    disturbance: np.ndarray = field(default_factory=lambda: np.zeros(4))
    within_envelope: bool = False  # the step's QP lies in the envelope the iteration bound covers
    exact_finish_steps: int = 0  # working-row changes of GPAD's exact finish (0: none, OSQP, PID)
    suboptimality_bound: float = -1.0  # certified V(w) - V* from GPAD's duals; -1: not certified
