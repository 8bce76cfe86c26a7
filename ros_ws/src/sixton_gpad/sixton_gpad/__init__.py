"""GPAD QP solver (C core: ``include/gpad.h`` of this package), in double or float precision.

    min 1/2 w'Hw + c'w   s.t.   G w <= b

``Solver(H, G, precision="double", **settings)`` does the setup once (H, G copied); every step
``w, info = solver.solve(c, b)`` with ``c``, ``b`` 1-D C-contiguous arrays of the solver's dtype
(``solver.dtype``) — no conversion or copy on that path; a wrong dtype, shape or layout raises
``ValueError``. ``info`` is a named tuple: status, status_text, iterations, restarts,
exact_finish_steps (working-row changes of the exact finish, setting ``exact_finish``), objective,
max_violation (original units), gap (certified suboptimality bound, -1 if none), solve_time [s],
dual_norm (||y||_2 of the kept duals in the solver's scaled rows: what ``dual_bound`` bounds).
NaN/inf data or an H that is not positive definite raises ``InvalidInputError`` (a ValueError).

``solver.certify(row_margin, gap_bound)`` declares a Slater point for every QP to come
(``b - G w^ >= row_margin > 0``, ``V(w^) - V* <= gap_bound``): the solver then reports a certified
``iteration_bound`` (see ``gpad_certify`` in gpad.h) and keeps its warm starts inside the dual ball.

``C_SOURCE_DIR`` holds the core's C sources as installed (``C_SOURCES``, ``C_HEADERS``): what a
freestanding build compiles (the generated MPC step's bundle, sixton_mpc/codegen.py).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import _gpad_double, _gpad_float

_BUILDS = {"double": (_gpad_double, np.float64), "float": (_gpad_float, np.float32)}

SOLVED = _gpad_double.SOLVED
MAX_ITERATIONS = _gpad_double.MAX_ITERATIONS
PRIMAL_INFEASIBLE = _gpad_double.PRIMAL_INFEASIBLE
INVALID_INPUT = _gpad_double.INVALID_INPUT
SOLVED_INACCURATE = _gpad_double.SOLVED_INACCURATE
# iteration_bound's value when the certified bound exceeds it (no usable guarantee; gpad.h)
ITERATION_BOUND_SATURATED = _gpad_double.ITERATION_BOUND_SATURATED
InvalidInputError = (_gpad_double.InvalidInputError, _gpad_float.InvalidInputError)


def _build(precision: str):
    try:
        return _BUILDS[precision]
    except KeyError:
        raise ValueError(f"precision must be 'double' or 'float', not {precision!r}") from None


def default_settings(precision: str = "double") -> dict:
    """The C core's defaults (``GPAD_DEFAULT_*``) for the given precision."""
    return _build(precision)[0].default_settings()


def workspace_size(n: int, m: int, precision: str = "double") -> int:
    """Bytes of workspace ``gpad_setup`` needs for n variables and m rows in that build (this
    machine's ABI; ``gpad_workspace_size``)."""
    return _build(precision)[0].workspace_size(n, m)


# the core's C sources (src/, one file per concern) and headers, as setup.py installs them
C_SOURCE_DIR = Path(__file__).resolve().parent / "csrc"
C_SOURCES = ("gpad_certificate.c", "gpad_exact_finish.c", "gpad_iterate.c", "gpad_linalg.c", "gpad_setup.c")
C_HEADERS = ("gpad.h", "gpad_config.h", "gpad_internal.h", "gpad_linalg.h")


class Solver:
    """Owns one GPAD workspace; see the module docstring."""

    def __init__(self, H, G, precision: str = "double", **settings):
        module, self.dtype = _build(precision)
        self.precision = precision
        self._solver = module.Solver(H, G, **settings)
        # bound methods of the C object: no Python frame in between on the hot path
        self.solve = self._solver.solve
        self.get_duals = self._solver.get_duals
        self.set_duals = self._solver.set_duals
        self.reset_duals = self._solver.reset_duals
        self.update_settings = self._solver.update_settings
        self.certify = self._solver.certify

    n = property(lambda self: self._solver.n, doc="number of variables")
    m = property(lambda self: self._solver.m, doc="number of constraint rows")
    settings = property(lambda self: self._solver.settings, doc="settings in force (a copy)")
    lipschitz = property(lambda self: self._solver.lipschitz, doc="L = ||G H^-1 G'||_2, scaled problem")
    reduced_rows = property(lambda self: self._solver.reduced_rows, doc="rows left after merging")
    iteration_bound = property(lambda self: self._solver.iteration_bound, doc="certified bound, 0 if none")
