"""The MPC law (no ROS): the generated C step of a configured design (design.MpcDesign,
codegen.py, step/sixton_mpc_step.c) run through ctypes every period. One implementation of
the law in the product; its Python twin, the test oracle, is test/python_law.py.
"""
from __future__ import annotations

import ctypes
import math
import time
import types
from pathlib import Path

import numpy as np
from sixton_core.control_result import SOLVER_INVALID_INPUT, ControlResult

from .codegen import CodegenError, build_library
from .design import GPAD_STATUS, MpcDesign
from .formulation import N_U, N_X, MpcConfigError

FAILSAFE_REASONS = {1: "state has NaN/inf", 2: "reference has NaN/inf", 3: "QP infeasible", 4: "solver failed",
                    5: "reference plan has NaN/inf"}


class StepInfo(ctypes.Structure):
    """sixton_mpc_info of sixton_mpc_step.h."""

    _fields_ = [("failsafe", ctypes.c_int), ("solver_status", ctypes.c_int), ("iterations", ctypes.c_int),
                ("exact_finish_steps", ctypes.c_int), ("saturated", ctypes.c_int), ("gap", ctypes.c_double),
                ("cost", ctypes.c_double), ("violation", ctypes.c_double), ("slack_stage", ctypes.c_double),
                ("slack_terminal", ctypes.c_double), ("disturbance", ctypes.c_double * 4),
                ("state_used", ctypes.c_double * N_X), ("reference_used", ctypes.c_double * N_X)]


_DOUBLES = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")


class GeneratedStep:
    """One context of a built step library: ``step(x, r, voltage_v)`` -> (mv, StepInfo)."""

    def __init__(self, library: str | Path, n_var: int, n_con: int, precision: str):
        self._lib = lib = ctypes.CDLL(str(library))
        lib.sixton_mpc_context_size.restype = ctypes.c_size_t
        lib.sixton_mpc_init.argtypes = [ctypes.c_void_p]
        lib.sixton_mpc_step.argtypes = [ctypes.c_void_p, _DOUBLES, _DOUBLES, ctypes.c_double, _DOUBLES,
                                        ctypes.POINTER(StepInfo)]
        lib.sixton_mpc_step_planned.argtypes = [ctypes.c_void_p, _DOUBLES, _DOUBLES, ctypes.c_double, ctypes.c_void_p,
                                                ctypes.c_void_p, ctypes.c_int, _DOUBLES, ctypes.POINTER(StepInfo)]
        lib.sixton_mpc_track.argtypes = [ctypes.c_void_p, _DOUBLES]
        lib.sixton_mpc_reset.argtypes = [ctypes.c_void_p]
        real = ctypes.c_double if precision == "double" else ctypes.c_float
        for name in ("sixton_mpc_last_c", "sixton_mpc_last_b"):
            getattr(lib, name).argtypes = [ctypes.c_void_p]
            getattr(lib, name).restype = ctypes.POINTER(real)
        size = lib.sixton_mpc_context_size()
        self._buffer = ctypes.create_string_buffer(size + 64)
        self._ctx = ctypes.c_void_p((ctypes.addressof(self._buffer) + 63) // 64 * 64)  # 64-byte aligned
        err = lib.sixton_mpc_init(self._ctx)
        if err != 0:
            raise CodegenError(f"sixton_mpc_init of {library} failed with GPAD error {err}")
        self.n_var, self.n_con = n_var, n_con
        self.info = StepInfo()
        self._mv = np.zeros(N_U)

    def step(self, x: np.ndarray, r: np.ndarray, voltage_v: float, plan=None) -> tuple[np.ndarray, StepInfo]:
        """plan: None, or (values, rates), each C-contiguous float64 (M, 4) (sixton_mpc_step_planned)."""
        if plan is None:
            err = self._lib.sixton_mpc_step(self._ctx, x, r, voltage_v, self._mv, ctypes.byref(self.info))
        else:
            values, rates = plan
            err = self._lib.sixton_mpc_step_planned(self._ctx, x, r, voltage_v, values.ctypes.data, rates.ctypes.data,
                                                    len(values), self._mv, ctypes.byref(self.info))
        if err != 0:
            raise CodegenError(f"sixton_mpc_step failed with GPAD error {err}")
        return self._mv.copy(), self.info

    def track(self, mv: np.ndarray) -> None:
        self._lib.sixton_mpc_track(self._ctx, np.ascontiguousarray(mv, dtype=float))

    def reset(self) -> None:
        self._lib.sixton_mpc_reset(self._ctx)

    def last_qp(self) -> tuple[np.ndarray, np.ndarray]:
        """(c, b) the last step gave GPAD, in its precision (copies)."""
        c = np.ctypeslib.as_array(self._lib.sixton_mpc_last_c(self._ctx), shape=(self.n_var,))
        b = np.ctypeslib.as_array(self._lib.sixton_mpc_last_b(self._ctx), shape=(self.n_con,))
        return c.copy(), b.copy()


class MpcController(MpcDesign):
    """The MPC law: configure once (``__init__``: the design, then its step generated as C and
    built, cached by content), then ``step(x, r, battery_voltage_v, plan)`` every period, in C."""

    def __init__(self, vehicle, settings, solver, *args, **kwargs):
        if solver.solver != "gpad":
            raise MpcConfigError(f"parameter 'solver' = {solver.solver!r}: the law solves with GPAD "
                                 "(OSQP is the test oracle's reference solver)")
        self._step = None
        super().__init__(vehicle, settings, solver, *args, **kwargs)
        self.library = build_library(self)
        self._step = GeneratedStep(self.library, self.qp.n_var, self.qp.n_con, self.solver_settings.precision)

    def reset(self) -> None:
        """Forget the observer, the previous input, the reference filters and GPAD's warm start."""
        self.u_prev = np.zeros(N_U)
        if self._step is not None:
            self._step.reset()

    def track(self, mv) -> None:
        """The command the plant got in the last step was another controller's (hot standby):
        the observer predicts with it and the input-rate term starts from it (bumpless transfer).
        ``mv`` [(RPS)^2], clipped to the hard limits as the simulator applies it."""
        mv = np.clip(np.asarray(mv, dtype=float), self.model.mv_min, self.model.mv_max)
        self.u_prev = self.model.normalised_from_mv(mv)
        self._step.track(mv)

    def step(self, x, r, battery_voltage_v: float | None = None, plan=None) -> ControlResult:
        x = np.ascontiguousarray(x, dtype=float)
        r = np.ascontiguousarray(r, dtype=float)
        voltage = math.nan if battery_voltage_v is None else float(battery_voltage_v)
        if plan is not None and self.settings.tilt_preview:
            self.checked_plan(plan)   # the shape (a ValueError naming it); NaN/inf: the step's failsafe
            plan = tuple(np.ascontiguousarray(p, dtype=float) for p in plan)
        else:
            plan = None
        t0 = time.perf_counter()
        mv, info = self._step.step(x, r, voltage, plan)
        elapsed = time.perf_counter() - t0
        status = GPAD_STATUS.get(info.solver_status, SOLVER_INVALID_INPUT)
        if self.on_solve is not None and info.solver_status != 0:
            c, b = self._step.last_qp()
            self.on_solve(c, b, None, types.SimpleNamespace(status=info.solver_status, iterations=info.iterations,
                                                            exact_finish_steps=info.exact_finish_steps,
                                                            gap=info.gap))
        if info.failsafe:
            result = super().failsafe(FAILSAFE_REASONS.get(info.failsafe, "solver failed"))
            if info.solver_status != 0:
                result.solver_status, result.iterations = status, int(info.iterations)
                result.exact_finish_steps = int(info.exact_finish_steps)
            return result
        self.u_prev = self.model.normalised_from_mv(mv)
        d = np.array(info.disturbance)
        return ControlResult(mv=mv, solver_status=status, iterations=int(info.iterations),
                             exact_finish_steps=int(info.exact_finish_steps), solve_time_s=elapsed,
                             cost=info.cost, violation=info.violation, slack_stage=info.slack_stage,
                             slack_terminal=info.slack_terminal, saturated=bool(info.saturated), disturbance=d,
                             within_envelope=self.envelope.contains(np.array(info.state_used),
                                                                    np.array(info.reference_used), d),
                             suboptimality_bound=info.gap if info.gap != -1 else -1.0)
