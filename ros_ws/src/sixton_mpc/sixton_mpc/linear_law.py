"""The MPC's unconstrained control law as a linear discrete-time system (no ROS), for margins.

Without active constraints the condensed QP's optimum is w* = -H^-1 c (H is block diagonal in
the inputs and the slacks, whose rows eps >= 0 hold at eps = 0), and c is affine in the measured
state x, the disturbance estimate d, the previous input and the reference. Its first move
u = K_x x + K_d d + K_u u_prev (+ reference terms) closed through the disturbance observer is a
linear controller y = x -> u with the observer state and the previous input as its states. At
hover the "body" kinematics' terms (gyroscopic, tilt lift loss, angle drift) are of second order,
so the law linearised there is this one for both kinematics.

Units: u in normalised MV deviations (formulation.py), x in the state order of STATE_NAMES.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .formulation import N_U, N_X


@dataclass(frozen=True)
class LinearLaw:
    """q+ = A q + B y, u = C q + D y (y: the measured state, u: the command, positive feedback
    convention: u = K(z) y). q = [observer state (12); previous input (6)] with the observer on,
    and [...; the observer's rotor model (6)] with its motor lag (linearised: the rotor's mean
    thrust over a period (1 - w1) u_prev + w1 rho, then rho+ = a rho + (1 - a) u_prev)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    sample_time_s: float


def first_move_gains(controller) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(K_x, K_d, K_u): the unconstrained first move u(0) as a function of x, d and u_prev
    (with lag_compensation_steps, the QP's state A_l x + B_l u_prev + E_l d folded in)."""
    qp = controller.qp
    nu = qp.n_inputs
    H_uu = qp.H[:nu, :nu]
    solve = np.linalg.solve
    K_x = -solve(H_uu, qp.c_x[:nu])[:N_U]
    K_d = -solve(H_uu, qp.c_d[:nu])[:N_U]
    K_u = -solve(H_uu, qp.c_u[:nu])[:N_U]
    if controller.settings.lag_compensation_steps:
        K_x, K_d, K_u, _ = controller.lag.fold(K_x, K_d, K_u)
    return K_x, K_d, K_u


def mpc_linear_law(controller) -> LinearLaw:
    """The unconstrained MPC (an MpcController) with its observer, as a LinearLaw."""
    K_x, K_d, K_u = first_move_gains(controller)
    ts = controller.settings.sample_time_s
    if not controller.observer_settings.enabled:
        return _static_law(K_x, K_u, ts)
    Aa, Ba, C, L = controller.observer_matrices()
    n = Aa.shape[0]
    IL = np.eye(n) - L @ C
    M, N = IL @ Aa, IL @ Ba
    S = np.zeros((4, n))
    S[:, N_X:] = np.eye(4)
    KdS = K_d @ S
    D = K_x + KdS @ L
    if controller.motor_lag is None:
        A = np.block([[M, N], [KdS @ M, KdS @ N + K_u]])
        B = np.vstack([L, D])
        Cq = np.hstack([KdS @ M, KdS @ N + K_u])
        return LinearLaw(A=A, B=B, C=Cq, D=D, sample_time_s=ts)
    a, w1, _ = controller.motor_lag   # w2 multiplies a second-order term
    N_u, N_rho, eye = N * (1 - w1), N * w1, np.eye(N_U)
    Cq = np.hstack([KdS @ M, KdS @ N_u + K_u, KdS @ N_rho])
    A = np.vstack([np.hstack([M, N_u, N_rho]), Cq, np.hstack([np.zeros((N_U, n)), (1 - a) * eye, a * eye])])
    B = np.vstack([L, D, np.zeros((N_U, D.shape[1]))])
    return LinearLaw(A=A, B=B, C=Cq, D=D, sample_time_s=ts)


def _static_law(K_x: np.ndarray, K_u: np.ndarray, ts: float) -> LinearLaw:
    """u_k = K_x y_k + K_u u_(k-1): one state block, the previous input."""
    return LinearLaw(A=K_u, B=K_x, C=K_u, D=K_x, sample_time_s=ts)
