#!/usr/bin/env python3
"""Benchmark: GPAD against the QP solvers a user would pick instead today (not a test).

Part 1, the paper's fig. 2: for each n of a sweep, 20 random QPs of the paper's generator, each
solved 10 times from a cold start; mean time per solve for GPAD and DAQP at the C level (one C
program: GPAD's duals reset, DAQP's working set emptied before each solve), GPAD through the
Python extension, and through their Python bindings OSQP, DAQP, quadprog (Goldfarb-Idnani, the
family of the paper's QPKWIK), ProxQP (proxsuite) and Clarabel. Log-log plot of time against n.

Part 2, the MPC's own QPs (8 x 87 and 8 x 343), logged from closed loops on the nonlinear
simulator (nominal, wind, battery): median/p99/max time and iterations per solver, warm-started
in sequence where the solver can; GPAD cold vs warm, double vs float, with the MPC's solver
settings (sixton_mpc.design.SolverSettings), with every speed-up switch (scaling, merging,
Jacobi, restart) and with none; then GPAD's iterations with each switch off alone and on alone
(which ones pay off on these QPs); and GPAD's certified iteration bound over the MPC's operating
envelope beside the measured worst case. GPAD's C-level numbers come from the pure C
loop (sixton_gpad/bench/gpad_bench.c), the others' from their Python bindings (their own overhead
included, as a user would meet it: labelled so). The fair comparison is C against C: DAQP's C
core (its pinned source distribution, fetched and built by bench/sixton_bench/c_peers.py) runs in the same
C program as GPAD on the same sequences, warm-started through its C API, double and float,
each step's solution checked against DAQP's in double ("C level" in the output and in
solvers.json). The C loop replays each sequence 5 times: the first pass is
what a flight would see, a step's fastest pass is its cost without the host's interruptions.

Writes bench_out/fig2_solver_times.png, bench_out/mpc_qp_times.png and bench_out/solvers.json.

  scripts/bench_solvers.py [--sizes 2 4 8 16 32 64] [--seconds 10] [--quick]
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from sixton_bench import harness

REPO = harness.REPO
GPAD_DIR = REPO / "ros_ws" / "src" / "sixton_gpad"
# the QPs GPAD is measured on: test data, beside the GPAD tests (qp_generators.py) and the MPC's
# tests (qp_data.py: the closed-loop QPs)
sys.path.insert(0, str(GPAD_DIR / "test"))
sys.path.insert(0, str(REPO / "ros_ws" / "src" / "sixton_mpc" / "test"))
from qp_data import mpc_closed_loop_qps  # noqa: E402  (sixton_mpc/test/qp_data.py)
from qp_generators import paper_random_qp  # noqa: E402  (sixton_gpad/test/qp_generators.py)
from sixton_mpc.controller import MpcController  # noqa: E402
from sixton_mpc.design import SolverSettings  # noqa: E402
from sixton_mpc.formulation import MpcSettings  # noqa: E402

from sixton_bench.c_peers import DAQP_VERSION, PeerError, build_peers  # noqa: E402  (c_peers.py)

EPS = 1e-3
# replays of each closed-loop sequence in the C loop: a step's fastest replay is its cost without
# the host's interruptions (this VM preempts a solve for 100 us and more now and then)
PASSES = 5
# GPAD's speed-up switches and their letters in gpad_bench.c's switch string (p: the exact finish,
# its letter from when it was called polish, kept so that recorded switch strings read the same)
SWITCHES = {"scale_variables": "v", "scale_rows": "r", "remove_duplicates": "d", "jacobi": "j",
            "adaptive_restart": "a", "exact_finish": "p"}


# --- peers ------------------------------------------------------------------------------------
class Peer:
    """setup(H, G) once, then solve(c, b) -> (w, iterations) repeatedly (warm where supported)."""

    warm = False

    def __init__(self, H, G):
        self.H, self.G = H, G


class Osqp(Peer):
    warm = True

    def __init__(self, H, G):
        import osqp
        from scipy import sparse

        super().__init__(H, G)
        self.s = osqp.OSQP()
        self.s.setup(P=sparse.csc_matrix(np.triu(H)), q=np.zeros(len(H)), A=sparse.csc_matrix(G),
                     l=np.full(len(G), -np.inf), u=np.ones(len(G)), eps_abs=EPS, eps_rel=EPS, verbose=False,
                     polishing=False, warm_starting=True)

    def solve(self, c, b):
        self.s.update(q=c, u=b)
        r = self.s.solve(raise_error=False)
        return r.x, r.info.iter


class Daqp(Peer):
    warm = True

    def __init__(self, H, G):
        import daqp

        super().__init__(H, G)
        self.m = daqp.Model()
        self.lower = np.full(len(G), -1e30)
        self.sense = np.zeros(len(G), dtype=np.int32)
        self.ready = False

    def solve(self, c, b):
        if not self.ready:
            self.m.setup(self.H, c, self.G, b, self.lower, self.sense)
            self.ready = True
        else:
            self.m.update(f=c, bupper=b)
        x, _, _, info = self.m.solve()
        return x, info.get("iterations", 0) if isinstance(info, dict) else 0


class Quadprog(Peer):
    def solve(self, c, b):
        import quadprog

        x, _, _, it, *_ = quadprog.solve_qp(self.H, -c, -self.G.T, -b)
        return x, int(it[0])


class ProxQp(Peer):
    warm = True

    def __init__(self, H, G):
        import proxsuite

        super().__init__(H, G)
        self.qp = proxsuite.proxqp.dense.QP(len(H), 0, len(G))
        self.qp.settings.eps_abs = EPS
        self.qp.settings.verbose = False
        self.lower = np.full(len(G), -1e30)
        self.ready = False

    def solve(self, c, b):
        import proxsuite

        if not self.ready:
            self.qp.init(self.H, c, None, None, self.G, self.lower, b)
            self.ready = True
        else:  # (proxsuite 0.8 crashes if update comes before the first solve: it does not here)
            self.qp.update(g=c, u=b)
            self.qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        self.qp.solve()
        return self.qp.results.x, self.qp.results.info.iter


class Clarabel(Peer):
    def __init__(self, H, G):
        import clarabel
        from scipy import sparse

        super().__init__(H, G)
        self.P = sparse.csc_matrix(np.triu(H))
        self.A = sparse.csc_matrix(G)
        self.settings = clarabel.DefaultSettings()
        self.settings.verbose = False
        self.settings.tol_gap_abs = self.settings.tol_gap_rel = self.settings.tol_feas = EPS
        self.cones = [clarabel.NonnegativeConeT(len(G))]

    def solve(self, c, b):
        import clarabel

        s = clarabel.DefaultSolver(self.P, c, self.A, b, self.cones, self.settings).solve()
        return np.array(s.x), s.iterations


class GpadPython(Peer):
    warm = True

    def __init__(self, H, G, **settings):
        import sixton_gpad as gpad

        super().__init__(H, G)
        self.s = gpad.Solver(H, G, eps_g=EPS, eps_v=EPS, max_iter=200_000, **settings)

    def solve(self, c, b):
        w, info = self.s.solve(c.astype(self.s.dtype), b.astype(self.s.dtype))
        return w, info.iterations


PEERS = {"osqp": Osqp, "daqp": Daqp, "quadprog": Quadprog, "proxqp": ProxQp, "clarabel": Clarabel}


def time_solve(solver, c, b, repeats=1, cold_reset=None):
    t0 = time.perf_counter()
    for _ in range(repeats):
        if cold_reset:
            cold_reset()
        _w, it = solver.solve(c, b)
    return (time.perf_counter() - t0) / repeats, it


# --- GPAD's pure C loop ---------------------------------------------------------------------------
def build_c_bench(out: Path) -> Path:
    subprocess.run(["make", "-C", str(GPAD_DIR), f"BUILD={out}", "bench"], check=True, capture_output=True)
    return out


def c_set_times(bench: Path, qps, repeats: int, solver: str = "gpad", program: str = "gpad_bench") -> list[float]:
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        f.write(f"{len(qps)}\n")
        for H, c, G, b in qps:
            f.write(f"{len(c)} {len(b)}\n" + " ".join(f"{v:.17g}" for v in
                                                     np.concatenate([H.ravel(), c, G.ravel(), b, [0.0]])) + "\n")
    out = subprocess.run([str(bench / f"{program}_double"), "set", f.name, str(repeats), str(EPS), solver],
                         capture_output=True, text=True, check=True).stdout
    rows = [line.split() for line in out.splitlines() if line.startswith("qp ")]
    if any(int(r[11]) != 1 for r in rows):
        raise RuntimeError(f"{solver} (C) did not solve every fig. 2 QP: statuses {[int(r[11]) for r in rows]}")
    return [float(r[9]) for r in rows]


def c_seq(bench: Path, H, G, steps, precision: str, warm: bool, switches: str, passes: int = 1,
          solver: str = "gpad", program: str = "gpad_bench", solutions: bool = False):
    """A solver's C loop over a closed loop's QPs: per step (first-pass seconds, iterations, status,
    fastest of ``passes`` replays [s]), and with ``solutions`` the first pass's w per step."""
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        f.write(f"{len(H)} {len(G)}\n" + " ".join(f"{v:.17g}" for v in np.concatenate([H.ravel(), G.ravel()])) + "\n")
        f.write(f"{len(steps)}\n")
        for c, b in steps:
            f.write(" ".join(f"{v:.17g}" for v in np.concatenate([c, b])) + "\n")
    out = subprocess.run([str(bench / f"{program}_{precision}"), "seq", f.name, str(EPS), str(int(warm)),
                          switches, str(passes), solver], capture_output=True, text=True, check=True).stdout
    rows = [line.split() for line in out.splitlines() if line.startswith("step ")]
    result = (np.array([float(r[5]) for r in rows]), np.array([int(r[3]) for r in rows]),
              np.array([int(r[7]) for r in rows]), np.array([float(r[9]) for r in rows]))
    return (*result, np.array([[float(v) for v in r[11:]] for r in rows])) if solutions else result


# --- C against C: GPAD and DAQP's C core in one timing program ---------------------------------
def accuracy_against(H, G, steps, w, w_ref) -> tuple[float, float]:
    """Worst row violation max_i (G w - b)_i / max(1, |b_i|) and worst suboptimality
    (V(w) - V(w_ref)) / max(1, |V(w_ref)|) over the steps; w_ref: DAQP's exact solutions in double."""
    violation, suboptimality = 0.0, -np.inf
    for (c, b), wk, rk in zip(steps, w, w_ref, strict=True):
        violation = max(violation, float(np.max((G @ wk - b) / np.maximum(1.0, np.abs(b)))))
        v, v_ref = 0.5 * wk @ H @ wk + c @ wk, 0.5 * rk @ H @ rk + c @ rk
        suboptimality = max(suboptimality, float((v - v_ref) / max(1.0, abs(v_ref))))
    return violation, suboptimality


def part_c_level(peers: Path, H, G, steps) -> dict:
    """GPAD (the MPC's settings, and without its exact finish) and DAQP 0.11.0 (warm-started through
    its C API as daqp.Model does) in the same C loop, on the same sequence, double and float; every
    step's solution checked against DAQP's in double. Times: each step's fastest of PASSES replays,
    the solvers' replays interleaved."""
    mpc = switch_letters(SolverSettings())
    variants = [("daqp", "-", "DAQP"), ("gpad", mpc, "GPAD"),
                ("gpad", mpc.replace("p", "") or "-", "GPAD without exact finish")]
    rows, ref = {}, None
    for precision in ("double", "float"):
        # the replays interleaved, solver by solver (DAQP, GPAD, ... then again): a slow spell of
        # the host lands on every solver alike instead of on whichever ran during it. Each run
        # replays the sequence twice and keeps a step's faster pass, so no step is timed cold.
        runs = {label: [] for _, _, label in variants}
        for _ in range(PASSES):
            for solver, switches, label in variants:
                runs[label].append(c_seq(peers, H, G, steps, precision, True, switches, 2, solver=solver,
                                         program="peer_bench", solutions=True))
        for solver, switches, label in variants:
            t, it, st, _, w = runs[label][0]
            if any(not np.array_equal(r[1], it) for r in runs[label]):
                raise RuntimeError(f"{label} {precision}: a replay took other iterations than the first")
            best = np.min([r[3] for r in runs[label]], axis=0)
            ref = w if ref is None else ref
            violation, suboptimality = accuracy_against(H, G, steps, w, ref)
            rows[f"{label} {precision}"] = {
                "solver": solver, "precision": precision, "switches": switches, "passes": PASSES,
                **summarize(best, it), "first_pass": summarize(t, it), "not_solved": int(np.sum(st != 1)),
                "max_violation_rel": violation, "max_suboptimality_rel": suboptimality,
                "within_tolerance": bool(violation <= EPS and suboptimality <= EPS)}
    ratios = {}
    for precision in ("double", "float"):
        g, d = rows[f"GPAD {precision}"], rows[f"DAQP {precision}"]
        ratios[precision] = {"median": g["median_us"] / d["median_us"], "p99": g["p99_us"] / d["p99_us"]}
        ratios[precision]["met"] = bool(ratios[precision]["median"] <= 1.0 and ratios[precision]["p99"] <= 2.0
                                        and g["within_tolerance"] and g["not_solved"] == 0)
    print(f"  C level (one program, same {len(steps)} QPs, warm, fastest of {PASSES} interleaved replays per step):")
    print(f"{'solver':>28} | {'median us':>9} {'p99 us':>8} {'max us':>8} | {'med it':>6} {'p99 it':>6} "
          f"{'max it':>6} | {'viol':>8} {'subopt':>8}")
    for name, r in rows.items():
        unsolved = f"  ({r['not_solved']} not solved)" if r["not_solved"] else ""
        print(f"{name:>28} | {r['median_us']:9.2f} {r['p99_us']:8.2f} {r['max_us']:8.2f} | {r['median_it']:6.0f} "
              f"{r['p99_it']:6.0f} {r['max_it']:6.0f} | {r['max_violation_rel']:8.1e} "
              f"{r['max_suboptimality_rel']:8.1e}{unsolved}", flush=True)
    for precision, q in ratios.items():
        print(f"  GPAD/DAQP {precision}: median {q['median']:.2f} (target <= 1), p99 {q['p99']:.2f} (target <= 2): "
              f"{'met' if q['met'] else 'NOT MET'}")
    return {"rows": rows, "ratios": ratios, "daqp_version": DAQP_VERSION}


# --- the two parts ----------------------------------------------------------------------------
def part_fig2(sizes, bench: Path, peers: Path, qps_per_size=20, repeats=10) -> dict:
    """gpad_c and daqp_c: the C cores in one C program (cold: GPAD's duals reset, DAQP's working
    set emptied before each solve); the rest through their Python bindings."""
    rng = np.random.default_rng(2024)
    results = {name: [] for name in ["gpad_c", "daqp_c", "gpad_python", *PEERS]}
    print(f"\nPart 1 (paper fig. 2): mean time per cold solve [us], {qps_per_size} QPs x {repeats} solves per n")
    print(f"{'n':>4} " + " ".join(f"{k:>12}" for k in results))
    for n in sizes:
        qps = [paper_random_qp(n, rng) for _ in range(qps_per_size)]
        row = {"gpad_c": float(np.mean(c_set_times(peers, qps, repeats, "gpad", "peer_bench"))),
               "daqp_c": float(np.mean(c_set_times(peers, qps, repeats, "daqp", "peer_bench")))}
        for name, cls in [("gpad_python", None), *PEERS.items()]:
            times = []
            for H, c, G, b in qps:
                if name == "gpad_python":
                    solver = GpadPython(H, G, warm_start=False)
                    times.append(time_solve(solver, c, b, repeats, cold_reset=solver.s.reset_duals)[0])
                else:
                    times.append(np.mean([time_solve(cls(H, G), c, b)[0] for _ in range(repeats)]))
            row[name] = float(np.mean(times))
        for k, v in row.items():
            results[k].append(v)
        print(f"{n:4d} " + " ".join(f"{1e6 * row[k]:12.1f}" for k in results), flush=True)
    return {"sizes": list(sizes), "seconds": results}


def summarize(times_s, its):
    return {"median_us": float(np.median(times_s) * 1e6), "p99_us": float(np.percentile(times_s, 99) * 1e6),
            "max_us": float(np.max(times_s) * 1e6), "median_it": float(np.median(its)),
            "p99_it": float(np.percentile(its, 99)), "max_it": float(np.max(its))}


def certified_bound(ncy: int, measured_max_iterations: int) -> dict:
    """GPAD's complexity estimate over the MPC's operating envelope (sixton_mpc/certification.py)
    beside the measured worst case."""
    from sixton_core.vehicle import VehicleParams, default_params_path

    vehicle = VehicleParams.from_yaml(default_params_path())
    row = {}
    for warm in (True, False):
        ctl = MpcController(vehicle, MpcSettings(constraint_horizon=ncy), SolverSettings(warm_start=warm))
        cert = ctl.certificate
        row["warm" if warm else "cold"] = {"iteration_bound": ctl.iteration_bound, "dual_bound": ctl.dual_bound,
                                           "lipschitz": ctl.gpad_solver.lipschitz, "gap_bound": cert.gap_bound,
                                           "slater_slack": cert.slack}
    print(f"certified iteration bound over the operating envelope: warm {row['warm']['iteration_bound']}, "
          f"cold {row['cold']['iteration_bound']} (dual bound {row['warm']['dual_bound']:.4g}, L "
          f"{row['warm']['lipschitz']:.4g}); measured max {measured_max_iterations}")
    row["measured_max_iterations"] = measured_max_iterations
    return row


def part_mpc(bench: Path, peers: Path, seconds: float) -> tuple[dict, dict, dict, dict]:
    out, switch_rows, certified, c_level = {}, {}, {}, {}
    for ncy in (5, 20):
        H, G, steps = None, None, []
        for case in ("nominal", "wind", "battery"):
            H, G, logged = mpc_closed_loop_qps(constraint_horizon=ncy, seconds=seconds, case=case)
            steps += logged
        print(f"\nPart 2: MPC QPs {H.shape[0]} x {G.shape[0]} (Ncy = {ncy}), {len(steps)} steps of 3 closed loops")
        print(f"{'solver':>28} | {'median us':>9} {'p99 us':>8} {'max us':>8} | {'med it':>6} {'p99 it':>6} "
              f"{'max it':>6}")
        rows = {}
        mpc_switches = switch_letters(SolverSettings())
        variants = [("double", True, mpc_switches, ""), ("double", False, mpc_switches, ""),
                    ("float", True, mpc_switches, ""), ("float", False, mpc_switches, ""),
                    ("double", True, "vrdja", " all switches"), ("double", True, "-", " raw")]
        for precision, warm, switches, label in variants:
            t, it, st, best = c_seq(bench, H, G, steps, precision, warm, switches, passes=PASSES)
            name = f"gpad C {precision} {'warm' if warm else 'cold'}{label}"
            rows[name] = {**summarize(t, it), "not_solved": int(np.sum(st != 1)), "switches": switches,
                          "best_of_passes": {"passes": PASSES, **summarize(best, it)}}
        g = GpadPython(H, G, **{k: getattr(SolverSettings(), k) for k in SWITCHES})
        res = [time_solve(g, c, b) for c, b in steps]
        rows["gpad python double warm"] = summarize([r[0] for r in res], [r[1] for r in res])
        for name, cls in PEERS.items():
            solver = cls(H, G)
            res = [time_solve(solver, c, b) for c, b in steps]
            rows[f"{name} ({'warm' if cls.warm else 'cold'})"] = summarize([r[0] for r in res], [r[1] for r in res])
        for name, r in rows.items():
            extra = f"  ({r['not_solved']} not solved)" if r.get("not_solved") else ""
            print(f"{name:>28} | {r['median_us']:9.1f} {r['p99_us']:8.1f} {r['max_us']:8.1f} | {r['median_it']:6.0f} "
                  f"{r['p99_it']:6.0f} {r['max_it']:6.0f}{extra}", flush=True)
        print(f"  best of {PASSES} replays of the sequence per step (the host's interruptions removed; the same "
              "iterations every pass):")
        for name, r in rows.items():
            if "best_of_passes" in r:
                q = r["best_of_passes"]
                print(f"{name:>28} | {q['median_us']:9.1f} {q['p99_us']:8.1f} {q['max_us']:8.1f} |", flush=True)
        out[f"{H.shape[0]}x{G.shape[0]}"] = rows
        c_level[f"{H.shape[0]}x{G.shape[0]}"] = part_c_level(peers, H, G, steps)
        certified[f"{H.shape[0]}x{G.shape[0]}"] = certified_bound(ncy, int(rows["gpad C double warm"]["max_it"]))
        switch_rows[f"{H.shape[0]}x{G.shape[0]}"] = part_switches(H, G, steps)
    return out, switch_rows, certified, c_level


def switch_letters(settings) -> str:
    """The bench's switch string (gpad_bench.c) of a SolverSettings."""
    return "".join(letter for name, letter in SWITCHES.items() if getattr(settings, name)) or "-"


def part_switches(H, G, steps) -> dict:
    """Which speed-up pays off on these QPs: warm-started iterations (the same in C and through
    the extension) with all switches, each one turned off alone, none, and each one on alone."""
    import sixton_gpad as gpad

    all_on = {k: True for k in SWITCHES}
    cases = {"all": all_on, **{f"all but {k}": {**all_on, k: False} for k in SWITCHES},
             "none": {k: False for k in SWITCHES}, **{f"{k} only": {**{j: False for j in SWITCHES}, k: True}
                                                     for k in SWITCHES},
             "MPC settings": {k: getattr(SolverSettings(), k) for k in SWITCHES}}
    print(f"\n  GPAD warm-started iterations per switch setting ({len(steps)} QPs)")
    print(f"{'switches':>28} | {'median':>6} {'p99':>6} {'max':>6} {'mean':>6}")
    rows = {}
    for name, settings in cases.items():
        solver = gpad.Solver(H, G, eps_g=EPS, eps_v=EPS, max_iter=20_000, **settings)
        its = np.array([solver.solve(c, b)[1].iterations for c, b in steps])
        rows[name] = {"median_it": float(np.median(its)), "p99_it": float(np.percentile(its, 99)),
                      "max_it": float(its.max()), "mean_it": float(its.mean())}
        r = rows[name]
        print(f"{name:>28} | {r['median_it']:6.0f} {r['p99_it']:6.0f} {r['max_it']:6.0f} {r['mean_it']:6.1f}",
              flush=True)
    return rows


def plots(fig2: dict, mpc: dict, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5))
    for name, t in fig2["seconds"].items():
        ax.loglog(fig2["sizes"], np.array(t) * 1e6, "o-", label=name)
    ax.set_xlabel("n (variables); 2n constraints")
    ax.set_ylabel("time per solve [us]")
    ax.set_title("Random QPs of the paper's fig. 2 generator, cold starts")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "fig2_solver_times.png", dpi=90)
    plt.close(fig)
    fig, axes = plt.subplots(1, len(mpc), figsize=(7 * len(mpc), 6))
    for ax, (size, rows) in zip(np.atleast_1d(axes), mpc.items(), strict=True):
        names = list(rows)
        med = [rows[n]["median_us"] for n in names]
        p99 = [rows[n]["p99_us"] for n in names]
        y = np.arange(len(names))
        ax.barh(y - 0.2, med, 0.4, label="median")
        ax.barh(y + 0.2, p99, 0.4, label="p99")
        ax.set_yticks(y, names, fontsize=7)
        ax.set_xscale("log")
        ax.set_xlabel("time per solve [us]")
        ax.set_title(f"MPC QPs {size}")
        ax.legend()
    fig.tight_layout()
    fig.savefig(out / "mpc_qp_times.png", dpi=90)


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--sizes", type=int, nargs="*", default=[2, 4, 8, 16, 32, 64, 128])
    parser.add_argument("--seconds", type=float, default=10.0, help="seconds of each closed loop logged")
    parser.add_argument("--quick", action="store_true", help="small sweep and short loops (a smoke run)")
    args = parser.parse_args()
    if args.quick:
        args.sizes, args.seconds = [2, 8, 32], 2.0
    out = Path(args.out)
    out.mkdir(exist_ok=True)
    bench = build_c_bench(out / "c_build")
    try:
        peers = build_peers(out / "c_build", out / "c_peers")
    except PeerError as exc:
        print(f"bench_solvers: {exc}")
        return 1
    fig2 = part_fig2(args.sizes, bench, peers)
    mpc, switches, certified, c_level = part_mpc(bench, peers, args.seconds)
    harness.write_json(out / "solvers.json", {"fig2": fig2, "mpc": mpc, "mpc_switches": switches,
                                                    "mpc_certified": certified, "c_level": c_level}, indent=2)
    plots(fig2, mpc, out)
    print(f"\nwrote {out / 'fig2_solver_times.png'}, {out / 'mpc_qp_times.png'}, {out / 'solvers.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
