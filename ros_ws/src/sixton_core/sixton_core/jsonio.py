"""The JSON the stack writes: standard JSON (RFC 8259, what JSON.parse and every strict reader
take), a missing or unbounded figure (NaN, +-inf) written as null. Python's json module writes
NaN and Infinity bare unless told not to; here every writer goes through finite_json and
allow_nan=False, so a non-finite float that slipped past would raise instead of being written.
Readers take null as "no figure" (None)."""
from __future__ import annotations

import json
import math


def finite_json(value):
    """``value`` with every non-finite float (NaN, inf) as None, numpy scalars and arrays as
    Python numbers and lists, tuples as lists: what json.dumps(..., allow_nan=False) writes.
    Dictionary keys are kept; anything else passes through unchanged."""
    if isinstance(value, dict):
        return {k: finite_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_json(v) for v in value]
    if type(value).__module__ == "numpy" and hasattr(value, "tolist"):
        # numpy arrays and scalars (np.float64, np.int64, np.bool_, ...) without importing numpy
        return finite_json(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(value, **kwargs) -> str:
    """json.dumps of finite_json(value) with allow_nan=False (``kwargs``: json.dumps's others)."""
    return json.dumps(finite_json(value), allow_nan=False, **kwargs)
