"""Deterministic, non-default instances of every sixton_msgs message (for round-trip tests).

Every field is filled through rosidl introspection, so a field added to a .msg file is covered
without touching the tests.
"""
from __future__ import annotations

import importlib
from pathlib import Path

MSG_DIR = Path(__file__).resolve().parents[2] / "ros_ws" / "src" / "sixton_msgs" / "msg"


def message_names() -> list[str]:
    """Names of all messages the sixton_msgs package defines (from its msg/ directory)."""
    return sorted(p.stem for p in MSG_DIR.glob("*.msg"))


def message_class(type_name: str):
    """Class of ``pkg/Name`` or of ``Name`` in sixton_msgs."""
    pkg, _, name = type_name.rpartition("/")
    return getattr(importlib.import_module(f"{pkg or 'sixton_msgs'}.msg"), name)


def _value(field_type: str, seed: int):
    if field_type == "boolean":
        return seed % 2 == 1
    if field_type == "string":
        return f"text-{seed}"
    if field_type in ("double", "float"):
        return seed + 0.25
    if field_type.startswith(("uint", "int", "byte", "octet")):
        return seed % 100 + 1
    raise TypeError(field_type)


def filled(cls, seed: int = 1):
    """Instance of ``cls`` whose every field differs from its default (values depend on seed)."""
    msg = cls()
    for i, (name, field_type) in enumerate(cls.get_fields_and_field_types().items()):
        s = seed * 31 + i
        if field_type.startswith("sequence<"):   # unbounded (or bounded, <...,N>) sequence: 3 elements
            base = field_type[len("sequence<"):].rstrip(">").split(",")[0]
            setattr(msg, name, [_value(base, s + k) for k in range(3)])
        elif "[" in field_type:
            base, _, size = field_type.partition("[")
            size = int(size.rstrip("]") or 3)
            setattr(msg, name, [_value(base, s + k) for k in range(size)])
        elif "/" in field_type:
            setattr(msg, name, filled(message_class(field_type), s))
        elif name == "nanosec":
            setattr(msg, name, s * 1000)
        else:
            setattr(msg, name, _value(field_type, s))
    return msg


def as_dict(msg) -> dict:
    """Plain nested dict/list form of a message, for equality checks."""
    out = {}
    for name in msg.get_fields_and_field_types():
        value = getattr(msg, name)
        if hasattr(value, "get_fields_and_field_types"):
            out[name] = as_dict(value)
        elif hasattr(value, "tolist"):
            out[name] = value.tolist()
        else:
            out[name] = list(value) if isinstance(value, (list, tuple)) else value
    return out
