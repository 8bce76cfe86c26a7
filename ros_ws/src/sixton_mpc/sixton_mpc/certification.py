"""Certified iteration bound of the MPC's QPs over an operating envelope (no ROS).

GPAD's complexity estimate (Patrinos & Bemporad 2014) needs a bound on the optimal duals. For a
parametric QP (c, b affine in the state, reference, disturbance and previous input) a Slater
point valid for the whole operating range gives one: if every QP of the range has a point w^
with b_i - G_i w^ >= margin_i > 0 and V(w^) - V* <= gap, then sum_i y*_i margin_i <= gap for
every optimal dual y*, and ``gpad.Solver.certify`` turns (margin, gap) into the dual bound and
the iteration count after which the averaged iterate meets both tolerances.

The envelope is a box of the parameters, written as the controller sees them:
tracking error e = x - r (yaw error the short way round), reference r, disturbance estimate d,
and the previous input, which always lies in the hard rotor box (the command is clipped).
Then c = c_x e + (c_x + c_r) r + c_d d + c_u u_prev and b = b0 + b_x x + b_d d, x = r + e also
within a box of physical states (above the ground, say).

The Slater point: every rotor at the middle of its range, both slacks at a common value eps^
(chosen to minimise the bound). Every estimate below is a worst case over the box, by interval
arithmetic on the affine maps, so the margins and the gap hold for every QP inside it:
- margins: min over the box of b_i(theta) - G_i w^;
- gap: V(w^) - V* <= max over w in W of grad V(w^)'(w^ - w) (V convex), W a box that contains
  every optimum: rotors in their limits; eps1* <= the largest soft-row excess any input in the
  box can produce (eps enters only its soft rows, eps >= 0, and rho eps^2: eps1* equals the
  largest excess at the optimal input); eps2* likewise over the terminal rows.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from sixton_core.angles import wrap_angle

from .formulation import N_U, N_X, CondensedQP, LagPrediction, MpcConfigError, PredictionModel

DISTURBANCE_NAMES = ("roll", "pitch", "yaw", "vertical")
SOFT_KINDS = ("soft", "terminal", "descent")   # the rows a slack softens (formulation.condense)


@dataclass(frozen=True)
class OperatingEnvelope:
    """The parameter box over which the iteration bound is certified (assumed, not from the paper).

    Defaults cover every closed-loop QP of the paper's scenarios with room to spare (measured in
    the nominal, wind, battery and 0.5 rad aggressive runs: |e| <= 0.29 rad tilt, 2.1 rad/s rates,
    1.4 rad yaw, 4.4 m altitude, 10 m/s climb; |d| <= 2.4 rad/s^2, 4.9 m/s^2)."""

    # |x - r| per state [rad, rad/s, rad, rad/s, rad, rad/s, m, m/s]; yaw error wraps to +-pi
    error_max: tuple = (0.6, 4.0, 0.6, 4.0, math.pi, 4.0, 10.0, 15.0)
    # reference box per state [same units]: tilt set-points within the soft limits, climb <= 10 m/s;
    # rates up to 4 rad/s: the flight profile returns its tilt references after lift-off at 3 rad/s
    reference_min: tuple = (-math.pi / 4, -4.0, -math.pi / 4, -4.0, -math.pi, -4.0, 0.0, -10.0)
    reference_max: tuple = (math.pi / 4, 4.0, math.pi / 4, 4.0, math.pi, 4.0, 100.0, 10.0)
    # |d| of the disturbance estimate [rad/s^2 roll, pitch, yaw; m/s^2 vertical]
    disturbance_max: tuple = (5.0, 5.0, 5.0, 10.0)
    # the measured state itself [same units]: above the ground, tilt and climb within what the
    # vehicle survives; x = r + e is taken in the intersection of this box and r + e's box
    state_min: tuple = (-1.0, -6.0, -1.0, -6.0, -2 * math.pi, -6.0, 0.0, -15.0)
    state_max: tuple = (1.0, 6.0, 1.0, 6.0, 2 * math.pi, 6.0, 100.0, 15.0)

    def validate(self) -> None:
        def need(cond: bool, name: str, text: str) -> None:
            if not cond:
                raise MpcConfigError(f"operating envelope '{name}' {text} (got {getattr(self, name)!r})")

        def finite(values, count) -> bool:
            return len(values) == count and all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)

        need(finite(self.error_max, N_X) and all(v >= 0 for v in self.error_max), "error_max",
             "must be 8 finite numbers >= 0")
        need(finite(self.reference_min, N_X), "reference_min", "must be 8 finite numbers")
        need(finite(self.reference_max, N_X) and all(hi >= lo for lo, hi in zip(self.reference_min,
                                                                                self.reference_max, strict=True)),
             "reference_max", "must be 8 finite numbers, each >= its reference_min")
        need(finite(self.disturbance_max, 4) and all(v >= 0 for v in self.disturbance_max), "disturbance_max",
             "must be 4 finite numbers >= 0")
        need(finite(self.state_min, N_X), "state_min", "must be 8 finite numbers")
        need(finite(self.state_max, N_X) and all(hi >= lo for lo, hi in zip(self.state_min, self.state_max,
                                                                            strict=True)),
             "state_max", "must be 8 finite numbers, each >= its state_min")
        lo, hi = self.state_box()
        need(bool(np.all(lo <= hi)), "state_min", "and state_max must meet reference +- error_max somewhere")

    def state_box(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of the measured state x = r + e: the state box cut by the reference and error boxes."""
        err = np.asarray(self.error_max, float)
        lo = np.maximum(np.asarray(self.state_min, float), np.asarray(self.reference_min, float) - err)
        hi = np.minimum(np.asarray(self.state_max, float), np.asarray(self.reference_max, float) + err)
        return lo, hi

    @functools.cached_property
    def _boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of the stacked (|x - r|, r, x, |d|): one comparison per step."""
        inf8, inf4 = np.full(N_X, -np.inf), np.full(4, -np.inf)
        return (np.concatenate([inf8, self.reference_min, self.state_min, inf4]),
                np.concatenate([self.error_max, self.reference_max, self.state_max, self.disturbance_max]))

    def contains(self, state: np.ndarray, reference: np.ndarray, disturbance: np.ndarray) -> bool:
        """True if this step's parameters lie in the envelope (so the certified bound applies);
        ``state`` with its yaw already taken the short way round to the reference. A reference
        heading continued past +-pi (the controller keeps it continuous) is taken with the state
        back by its whole turns: the QP sees the heading only through x - r."""
        lower, upper = self._boxes
        turns = reference[4] - wrap_angle(reference[4])
        if turns:
            state, reference = state.copy(), reference.copy()
            state[4] -= turns
            reference[4] -= turns
        v = np.concatenate([np.abs(state - reference), reference, state, np.abs(disturbance)])
        return bool(((v >= lower) & (v <= upper)).all())


@dataclass(frozen=True)
class SlaterCertificate:
    """What the solver is told (row_margin, gap_bound), and the point they were computed for."""

    row_margin: np.ndarray   # (m,) min over the envelope of b_i - G_i w^ [row units]
    gap_bound: float         # max over the envelope of V(w^) - V* [cost units]
    slater_point: np.ndarray  # w^ (u at mid-range, both slacks at `slack`)
    slack: float             # eps^ [rad or m]
    slack_max: np.ndarray    # (2,) bounds on the optimal eps1*, eps2* over the envelope


def _affine_range(offset: np.ndarray, gain: np.ndarray, centre: np.ndarray, radius: np.ndarray):
    """Lower and upper bounds of offset + gain @ theta over the box |theta - centre| <= radius."""
    mid = offset + gain @ centre
    spread = np.abs(gain) @ radius
    return mid - spread, mid + spread


def angle_drift_bound(envelope: OperatingEnvelope) -> np.ndarray:
    """Largest |v| = |eta_dot - w| [rad/s] (RigidBodyTerms.angle_drift) of a state in the envelope:
    |v| <= |eta_dot| + |w|, with |w| = |W^-1 eta_dot| bounded row by row (|sin|, |cos| <= 1)."""
    x_lo, x_hi = envelope.state_box()
    rate = np.maximum(np.abs(x_lo[[1, 3, 5]]), np.abs(x_hi[[1, 3, 5]]))
    w_max = np.array([rate[0] + rate[2], rate[1] + rate[2], rate[1] + rate[2]])
    return rate + w_max


def _parameter_boxes(qp: CondensedQP, model: PredictionModel, envelope: OperatingEnvelope,
                     lag: LagPrediction | None = None):
    """c over theta_c = [e, r, d, u_prev (, v)] and b over theta_b = [x, d (, u_prev) (, v)]:
    (centre, radius, map) each, and the rotor box. c depends on e and r (and cancels in what only
    moves the error), b on x; v is the angle drift of the "body" kinematics. ``lag``: the QP
    starts from lag.predict(x, u_prev, d, v) (MpcSettings.lag_compensation_steps), which folds
    into the maps and makes b depend on u_prev too."""
    u_lo = model.normalised_from_mv(model.mv_min)
    u_hi = model.normalised_from_mv(model.mv_max)
    r_lo, r_hi = np.asarray(envelope.reference_min, float), np.asarray(envelope.reference_max, float)
    x_lo, x_hi = envelope.state_box()
    d_max = np.asarray(envelope.disturbance_max, float)
    u_centre, u_radius = (u_lo + u_hi) / 2, (u_hi - u_lo) / 2
    c_x, c_d, c_u, c_v = qp.c_x, qp.c_d, qp.c_u, qp.c_v
    b_x, b_d, b_u, b_v = qp.b_x, qp.b_d, None, qp.b_v
    if lag is not None:
        c_x, c_d, c_u, c_v = lag.fold(c_x, c_d, c_u, c_v)
        b_x, b_d, b_u, b_v = lag.fold(b_x, b_d, None, b_v)
    c_box = (np.concatenate([np.zeros(N_X), (r_lo + r_hi) / 2, np.zeros(4), u_centre]),
             np.concatenate([envelope.error_max, (r_hi - r_lo) / 2, d_max, u_radius]),
             np.hstack([c_x, c_x + qp.c_r, c_d, c_u]))
    b_box = (np.concatenate([(x_lo + x_hi) / 2, np.zeros(4)]), np.concatenate([(x_hi - x_lo) / 2, d_max]),
             np.hstack([b_x, b_d]))
    if b_u is not None:
        b_box = (np.concatenate([b_box[0], u_centre]), np.concatenate([b_box[1], u_radius]),
                 np.hstack([b_box[2], b_u]))
    if qp.c_v is not None:
        v_max = angle_drift_bound(envelope)
        c_box = (np.concatenate([c_box[0], np.zeros(3)]), np.concatenate([c_box[1], v_max]),
                 np.hstack([c_box[2], c_v]))
        b_box = (np.concatenate([b_box[0], np.zeros(3)]), np.concatenate([b_box[1], v_max]),
                 np.hstack([b_box[2], b_v]))
    return c_box, b_box, u_lo, u_hi


def _lowest_bounds(qp: CondensedQP, b_box, lowest_tilt_rad: float | None,
                   lowest_descent_shift: float = 0.0, lowest_climb_shift: float = 0.0) -> np.ndarray:
    """The smallest b_i over the envelope; ``lowest_tilt_rad``: the tightest tilt limit the
    controller may put in the tilt rows' place (MpcSettings.thrust_margin), None if it keeps them;
    the shifts: the most the step lowers the descent and the climb rows by."""
    centre, radius, gain = b_box
    low = _affine_range(qp.b0, gain, centre, radius)[0]
    if lowest_tilt_rad is not None:
        tilt = qp.tilt_axis >= 0
        low[tilt] -= qp.b0[tilt] - lowest_tilt_rad     # those rows' b0 is the soft tilt limit
    if qp.descent_rows is not None and len(qp.descent_rows):
        low[qp.descent_rows] += min(0.0, lowest_descent_shift)   # the braking curve (descent_bound_shift)
    if qp.climb_rows is not None and len(qp.climb_rows):
        low[qp.climb_rows] += min(0.0, lowest_climb_shift)   # braking / settled_climb_shift
    # The lift drift g (cos phi cos theta - 1) <= 0 enters the climb rows as b_lift * drift with
    # b_lift <= 0 (formulation.py): it only ever raises those bounds, so their lowest value over
    # the envelope is the one without it.
    assert qp.b_lift is None or np.all(qp.b_lift <= 0)
    return low


def slater_certificate(qp: CondensedQP, model: PredictionModel, envelope: OperatingEnvelope,
                       slack: float, lowest_tilt_rad: float | None = None,
                       lag: LagPrediction | None = None, lowest_descent_shift: float = 0.0,
                       lowest_climb_shift: float = 0.0) -> SlaterCertificate | None:
    """The certificate for the Slater point with both slacks at ``slack``; None if that point is
    not strictly feasible over the whole envelope."""
    envelope.validate()
    c_box, b_box, u_lo, u_hi = _parameter_boxes(qp, model, envelope, lag)
    nu = qp.n_inputs
    blocks = nu // N_U
    w_hat = np.concatenate([np.tile((u_lo + u_hi) / 2, blocks), [slack, slack]])
    b_low = _lowest_bounds(qp, b_box, lowest_tilt_rad, lowest_descent_shift, lowest_climb_shift)
    row_margin = b_low - qp.G @ w_hat
    if not np.all(row_margin > 0):
        return None
    # every optimum lies in W: inputs within their limits, slacks within [0, slack_max]
    w_lo = np.concatenate([np.tile(u_lo, blocks), [0.0, 0.0]])
    w_hi = np.concatenate([np.tile(u_hi, blocks), [0.0, 0.0]])
    g_inputs = qp.G[:, :nu]
    reach = np.where(g_inputs > 0, g_inputs * w_hi[:nu], g_inputs * w_lo[:nu]).sum(axis=1)  # max_u G_i u
    excess = reach - b_low
    # each slack's largest excess over the rows it softens (its column in G)
    softened = np.array([kind in SOFT_KINDS for kind in qp.row_kinds])
    slack_max = np.array([max(0.0, excess[softened & (qp.G[:, col] < 0)].max(initial=0.0))
                          for col in (nu, nu + 1)])
    w_hi[nu:] = slack_max
    offset = qp.H @ w_hat + (0.0 if qp.c0 is None else qp.c0)   # c0: the slacks' linear penalty
    grad_lo, grad_hi = _affine_range(offset, c_box[2], c_box[0], c_box[1])
    step_lo, step_hi = w_hat - w_hi, w_hat - w_lo      # w^ - w over W
    corners = np.stack([grad_lo * step_lo, grad_lo * step_hi, grad_hi * step_lo, grad_hi * step_hi])
    gap = float(corners.max(axis=0).sum())
    return SlaterCertificate(row_margin=row_margin, gap_bound=max(gap, 0.0), slater_point=w_hat, slack=slack,
                             slack_max=slack_max)


def certify_solver(solver, qp: CondensedQP, model: PredictionModel, envelope: OperatingEnvelope,
                   lowest_tilt_rad: float | None = None, lag: LagPrediction | None = None,
                   lowest_descent_shift: float = 0.0, lowest_climb_shift: float = 0.0):
    """Certify ``solver`` (a gpad.Solver of this QP) over the envelope with the Slater slack that
    gives the smallest iteration bound; returns (certificate, dual_bound). The solver keeps it."""
    envelope.validate()
    _, b_box, u_lo, u_hi = _parameter_boxes(qp, model, envelope, lag)
    b_low = _lowest_bounds(qp, b_box, lowest_tilt_rad, lowest_descent_shift, lowest_climb_shift)
    # the slack must cover the worst soft-row excess of the mid-range input over the envelope
    u_mid = np.tile((u_lo + u_hi) / 2, qp.n_inputs // N_U)
    soft = np.array([kind in SOFT_KINDS for kind in qp.row_kinds])
    floor = max(0.0, float(np.max(qp.G[soft, :qp.n_inputs] @ u_mid - b_low[soft], initial=0.0)))
    # rounding to the solver's precision must not enlarge a margin or shrink the gap
    shrink = 1 - 8 * float(np.finfo(solver.dtype).eps)
    best = None
    for extra in np.geomspace(1e-3, 1e2, 61):
        cert = slater_certificate(qp, model, envelope, floor + extra, lowest_tilt_rad, lag, lowest_descent_shift,
                                  lowest_climb_shift)
        if cert is None:
            continue
        dual_bound = solver.certify(cert.row_margin * shrink, cert.gap_bound / shrink)
        # the smallest iteration bound; with none reported (adaptive restart) the smallest dual ball
        if best is None or (solver.iteration_bound, dual_bound) < best[0]:
            best = ((solver.iteration_bound, dual_bound), cert, dual_bound)
    if best is None:
        raise MpcConfigError("no Slater point is strictly feasible over the operating envelope")
    _, cert, dual_bound = best
    solver.certify(cert.row_margin * shrink, cert.gap_bound / shrink)
    return cert, dual_bound
