"""Filling the stack's messages from the step objects' results (no node): one place for what a
node publishes and what an in-process flight records (sixton_orchestration/inprocess.py writes
the recorder's bag from the same functions, so both bags hold the same messages)."""
from __future__ import annotations

import numpy as np

from . import topics


def fill_flight_reference(out, stamp_ns: int, value, rate):
    """FlightReference ``out`` stamped ``stamp_ns`` [ns] with shaped values [rad, rad, rad, m]
    and rates [rad/s, rad/s, rad/s, m/s] (roll, pitch, yaw, altitude); returns it."""
    topics.set_stamp_nanoseconds(out.header.stamp, stamp_ns)
    out.header.frame_id = "world"
    out.roll, out.pitch, out.yaw, out.altitude = (float(v) for v in value)
    out.roll_rate, out.pitch_rate, out.yaw_rate, out.climb_rate = (float(v) for v in rate)
    return out


def fill_reference_plan(out, values, rates, period_s: float):
    """FlightReference ``out``'s plan: values and rates (M, 4) in the channels' order after 1..M
    more periods of period_s [s] (ReferenceShaper.plan), as M rows [values, rates]; M = 0 clears
    it. Returns out."""
    values, rates = np.asarray(values, dtype=float), np.asarray(rates, dtype=float)
    out.plan = np.hstack([values, rates]).ravel().tolist() if len(values) else []
    out.plan_period_s = float(period_s) if len(values) else 0.0
    return out


def reference_plan(msg) -> tuple[np.ndarray, np.ndarray, float] | None:
    """(values, rates, period_s) of a FlightReference's plan, each (M, 4); None without one (M = 0).
    A plan whose length is not a multiple of 8 is a ValueError naming it."""
    flat = np.asarray(msg.plan, dtype=float)
    if len(flat) % 8:
        raise ValueError(f"FlightReference plan has {len(flat)} numbers: not M rows of 8 (4 values, 4 rates)")
    if not len(flat):
        return None
    rows = flat.reshape(-1, 8)
    return rows[:, :4], rows[:, 4:], float(msg.plan_period_s)


def fill_setpoint(out, stamp_ns: int, target):
    """FlightReference ``out`` as a raw set-point [rad, rad, rad, m], rates zero; returns it."""
    return fill_flight_reference(out, stamp_ns, target, (0.0, 0.0, 0.0, 0.0))


def fill_command(cmd, state, source: str, result):
    """MotorCommand ``cmd`` answering VehicleState ``state`` with a ControlResult; returns it."""
    cmd.header.stamp = state.header.stamp
    cmd.state_sequence = state.sequence
    cmd.source = source
    cmd.mv = result.mv.tolist()
    return cmd


def fill_status(st, state, source: str, result, compute_time_s: float):
    """ControllerStatus ``st`` of the step answering ``state`` (controller, solver and the
    iteration limit and bound are set once by the caller); returns it."""
    st.header.stamp = state.header.stamp
    st.state_sequence = state.sequence
    st.source = source
    st.solver_status = result.solver_status
    st.iterations = result.iterations
    st.polish_steps = result.exact_finish_steps  # the recorded field keeps its name (bags, JSON)
    st.solve_time = result.solve_time_s
    st.cost = result.cost
    st.constraint_violation = result.violation
    st.slack_attitude = result.slack_stage
    st.slack_terminal = result.slack_terminal
    st.saturated = result.saturated
    st.within_certified_envelope = result.within_envelope
    st.suboptimality_bound = result.suboptimality_bound
    st.failsafe_active = bool(result.failsafe_reason)
    st.failsafe_reason = result.failsafe_reason
    st.compute_time = compute_time_s
    return st
