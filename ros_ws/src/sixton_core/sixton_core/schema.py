"""A node's parameters as one schema (no ROS in the table): name, default, description ending in
its unit ("[s]"; "[-]" dimensionless), range, choices, list length, read-only. The type is the
default's. Every node declares its ROS parameters from its table (``declare``); the orchestrator
checks scenario blocks and the values it is about to give a node against the same table
(``check``); docs/parameters.md's tables are made from them (scripts/parameter_tables.py).
A default is written once: in the settings dataclass the table takes it from."""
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
    choices: tuple[str, ...] | None = None   # the values a string may take
    length: int | None = None         # a list's exact length (None: any)

    @property
    def unit(self) -> str:
        """The unit the description ends with ("s" of "... [s]"), "" if none (a closing bracket
        group with brackets inside is a format, "[t0 [s], v0 [V], ...]", not a unit)."""
        text = self.description.rstrip()
        if not text.endswith("]") or "[" not in text:
            return ""
        before = text[:text.rindex("[")]
        return text[len(before) + 1:-1] if before.count("[") == before.count("]") else ""

    @property
    def kind(self) -> str:
        """bool | int | float | str | list (of floats): the default's type."""
        d = self.default
        return ("bool" if isinstance(d, bool) else "int" if isinstance(d, int) else "float" if isinstance(d, float)
                else "str" if isinstance(d, str) else "list")


def descriptor(p: Param):
    """The rcl_interfaces ParameterDescriptor of ``p`` (description, range, read-only)."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor

    text = p.description if p.choices is None else f"{p.description} (one of: {' | '.join(p.choices)})"
    d = ParameterDescriptor(description=text, read_only=p.read_only)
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


def _at(where: str) -> str:
    """A message's prefix: "where: ", or nothing when the caller names the place itself."""
    return f"{where}: " if where else ""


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
    if ok and p.length is not None and isinstance(value, list):
        ok = len(value) == p.length
    if not ok:
        kind = {bool: "true or false", int: "an integer", float: "a finite number", str: "a string"}.get(
            type(d), "a list of finite numbers" if p.length is None else f"a list of {p.length} finite numbers")
        raise ValueError(f"{_at(where)}parameter '{p.name}' must be {kind}, got {value!r}")
    if p.choices is not None and value not in p.choices:
        raise ValueError(f"{_at(where)}parameter '{p.name}' must be one of {' | '.join(p.choices)}, got {value!r}")
    if p.span is not None and not p.span[0] <= value <= p.span[1]:
        raise ValueError(f"{_at(where)}parameter '{p.name}' must be in [{p.span[0]}, {p.span[1]}], got {value!r}")
    return value


def check(values: dict, schema: Sequence[Param], where: str, error: type[Exception] = ValueError) -> dict:
    """``values`` checked against ``schema``: unknown names, wrong types and out-of-range values are
    an ``error`` (a ValueError unless the caller names its own, e.g. the orchestrator's one-line
    ScenarioError) naming them (and the allowed names), after "``where``: " (none if empty);
    returns the typed values."""
    names = {p.name: p for p in schema}
    try:
        unknown = sorted(set(values) - set(names))
        if unknown:
            raise ValueError(f"{_at(where)}unknown parameter(s) {unknown}; allowed: {sorted(names)}")
        return {k: _typed(names[k], v, where) for k, v in values.items()}
    except ValueError as exc:
        if error is ValueError:
            raise
        raise error(str(exc)) from None


def defaults(schema: Sequence[Param]) -> dict:
    return {p.name: p.default for p in schema}


def plain(value):
    """A settings dataclass's value as a ROS parameter value (tuples as lists)."""
    return list(value) if isinstance(value, tuple) else value


def from_settings(settings, rows: Sequence[tuple], prefix: str = "", **extra) -> tuple[Param, ...]:
    """Params whose defaults are the fields of the dataclass instance ``settings``: each row is
    (field, description[, span[, choices]]); the parameter is named ``prefix + field``; a
    list field gets its length fixed. ``extra``: Param keywords for every row (read_only)."""
    out = []
    for row in rows:
        field, description, span, choices = (*row, None, None)[:4]
        default = plain(getattr(settings, field))
        out.append(Param(prefix + field, default, description, span, choices=choices,
                         length=len(default) if isinstance(default, list) else None, **extra))
    return tuple(out)


def markdown_table(schema: Sequence[Param]) -> str:
    """``schema`` as a Markdown table: name, type, default, unit, range or choices, description."""
    lines = ["| parameter | type | default | unit | range / choices | description |", "|---|---|---|---|---|---|"]
    for p in schema:
        allowed = (" \\| ".join(p.choices) if p.choices else f"[{p.span[0]}, {p.span[1]}]" if p.span else "")
        if p.length is not None:
            allowed = (allowed + " " if allowed else "") + f"{p.length} values"
        text = p.description.rstrip()
        if p.unit:
            text = text[:text.rindex("[")].rstrip()
        default = "\"\"" if p.default == "" else str(p.default).replace("|", "\\|")
        text = text.replace("|", "\\|")
        lines.append(f"| `{p.name}` | {p.kind} | {default} | {p.unit} | {allowed} | {text} |")
    return "\n".join(lines)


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
