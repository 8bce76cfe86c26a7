"""A node's parameters as one schema (no ROS in the table): name, default, description with
unit, range, read-only. Nodes declare their ROS parameters from it (``descriptor``); the
orchestrator checks the values it is about to give a node against it (``check``)."""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Param:
    name: str
    default: object
    description: str                  # what, with its unit
    span: tuple | None = None         # closed (min, max) for numbers
    read_only: bool = True


def descriptor(p: Param):
    """The rcl_interfaces ParameterDescriptor of ``p`` (description, range, read-only)."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor

    d = ParameterDescriptor(description=p.description, read_only=p.read_only)
    if p.span is not None:
        if isinstance(p.default, int) and not isinstance(p.default, bool):
            d.integer_range = [IntegerRange(from_value=int(p.span[0]), to_value=int(p.span[1]), step=1)]
        else:
            d.floating_point_range = [FloatingPointRange(from_value=float(p.span[0]), to_value=float(p.span[1]),
                                                         step=0.0)]
    return d


def declare(node, schema: Sequence[Param]) -> None:
    """Declare every parameter of ``schema`` on ``node`` with its default and descriptor."""
    for p in schema:
        node.declare_parameter(p.name, p.default, descriptor(p))


def _typed(p: Param, value, where: str):
    d = p.default
    if isinstance(d, bool):
        ok = isinstance(value, bool)
    elif isinstance(d, int):
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif isinstance(d, float):
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        value = float(value) if ok else value
    elif isinstance(d, str):
        ok = isinstance(value, str)
    else:  # a list of numbers
        ok = isinstance(value, (list, tuple)) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
        value = [float(v) for v in value] if ok else value
    if not ok:
        kind = {bool: "true or false", int: "an integer", float: "a finite number", str: "a string"}.get(
            type(d), "a list of finite numbers")
        raise ValueError(f"{where}: parameter '{p.name}' must be {kind}, got {value!r}")
    if p.span is not None and not p.span[0] <= value <= p.span[1]:
        raise ValueError(f"{where}: parameter '{p.name}' must be in [{p.span[0]}, {p.span[1]}], got {value!r}")
    return value


def check(values: dict, schema: Sequence[Param], where: str) -> dict:
    """``values`` checked against ``schema``: unknown names, wrong types and out-of-range values are
    a ValueError naming them (and the allowed names); returns the typed values."""
    names = {p.name: p for p in schema}
    unknown = sorted(set(values) - set(names))
    if unknown:
        raise ValueError(f"{where}: unknown parameter(s) {unknown}; allowed: {sorted(names)}")
    return {k: _typed(names[k], v, where) for k, v in values.items()}


def defaults(schema: Sequence[Param]) -> dict:
    return {p.name: p.default for p in schema}


# --- what a running node is given -------------------------------------------------------------
def refuse_unknown_overrides(node) -> None:
    """Raise (rclpy's ParameterException: the node runner turns it into a one-line error and exit
    code 2) if a parameter file or a ``-p name:=value`` gave this node a name it never declared:
    ROS would otherwise ignore it and the node would fly its default, silently. Call it once every
    parameter is declared."""
    from rclpy.exceptions import ParameterException

    unknown = sorted(set(node._parameter_overrides) - set(node._parameters))
    if unknown:
        raise ParameterException(f"{node.get_name()}: unknown parameter(s) (a typo?); declared: "
                                 f"{sorted(node._parameters)}", unknown)


def guard_changes(node, schema: Sequence[Param], apply) -> None:
    """Let ``node`` take changes of the writable parameters of ``schema`` while it runs: each new
    value checked against the schema (type, finite, range; the refusal names the parameter and
    why), and only a whole valid set applied, through ``apply(name, value)``. Read-only ones are
    refused by rclpy itself ("Trying to set a read-only parameter")."""
    from rcl_interfaces.msg import SetParametersResult

    writable = {p.name: p for p in schema if not p.read_only}

    def on_set(parameters) -> SetParametersResult:
        typed = []
        for parameter in parameters:
            p = writable.get(parameter.name)
            if p is None:
                continue   # rclpy's own (use_sim_time), or read-only: refused before this
            try:
                typed.append((p.name, _typed(p, parameter.value, node.get_name())))
            except ValueError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        for name, value in typed:
            apply(name, value)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)
