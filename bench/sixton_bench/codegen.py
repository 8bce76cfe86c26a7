#!/usr/bin/env python3
"""Benchmark: the generated MPC step (sixton_mpc/codegen.py) on the paper's Cortex-A8 and on x86.

For each configuration (profile, precision, exact finish, constraint horizon) and each paper scenario:
the law (the same step built for this host) flies the scenario in process and its inputs (state,
reference, voltage, plan) and commands are recorded; the generated step replays those inputs
(sixton_mpc/step/step_replay.c)
1. natively on x86, 5 passes, the whole step timed per step (fastest pass);
2. built for the Beagleboard-xM's Cortex-A8 (arm-linux-gnueabihf-gcc -O3 -mcpu=cortex-a8
   -mfpu=neon -mfloat-abi=hard, IEEE arithmetic: the exact certificate needs it, so not the
   paper's -ffast-math) under qemu-arm, its executed instructions counted per step
   (bench/sixton_bench/qemu_count.py: qemu 7.2 `-d in_asm,exec,nochain`, block sizes summed).
Both replays' commands and iteration counts are checked against the in-process law's.

Instruction counts become a time range on a 1 GHz Cortex-A8: low = 0.9 cycles per instruction
(TI's Cortex-A8 figure: average CPI 0.9 over 150+ benchmarks,
processors.wiki.ti.com/index.php/Cortex-A8_Features); high = 2 cycles per integer/load/store
instruction and 10 per VFP arithmetic instruction (an assumption, not a datasheet figure: the
A8's VFP unit is not pipelined, and this build's scalar float runs on the VFP). The executed mix
is reported so other CPIs can be applied. Code and data sizes: arm-linux-gnueabihf-size; the
deepest stack: GCC's -fcallgraph-info=su call graph from sixton_mpc_step (libm's frames not
included). Writes bench_out/codegen.json and bench_out/codegen_instructions.png.

  scripts/bench_codegen.py [--scenarios nominal_mpc ...] [--configs flight_float ...]
"""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from sixton_bench import harness

REPO = harness.REPO
PAPER_SCENARIOS = ["nominal_mpc", "wind_mpc", "battery_mpc", "aggressive_wind_mpc", "aggressive_battery_mpc"]
# name: (MPC parameter overrides, scenarios ("paper": all five), what it is, shaper overrides)
PAPER_GPAD = {"profile": "paper", "precision": "float", "exact_finish": False}
CONFIGS = {
    "flight_double": ({"profile": "flight"}, "paper", "the node's default, double", {}),
    "flight_float": ({"profile": "flight", "precision": "float"}, "paper", "the node's default, float", {}),
    "paper_float": ({"profile": "paper", "precision": "float"}, "paper", "paper profile, float, exact finish on", {}),
    "paper_gpad_float": (PAPER_GPAD, "paper", "paper profile, float, the paper's GPAD (no exact finish), slew-shaped "
                                              "reference: vs its 1.76 ms at 42 iterations", {}),
    "paper_gpad_float_unshaped": (PAPER_GPAD, ["nominal_mpc"], "as above, eq. 7 unshaped: vs its 11.76 ms at 340 "
                                                               "iterations", {"mode": "off"}),
    "paper_343_gpad_float": ({**PAPER_GPAD, "constraint_horizon": 20}, ["nominal_mpc"],
                             "as paper_gpad_float with Ncy = N = 20 (343 rows): vs its 47.76 ms", {}),
}
ARM_CC = "arm-linux-gnueabihf-gcc"
ARM_AR = "arm-linux-gnueabihf-ar"
ARM_FLAGS = ["-O3", "-mcpu=cortex-a8", "-mfpu=neon", "-mfloat-abi=hard"]
HOST_FLAGS = ["-O3"]
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
CPI_LOW, CPI_HIGH_INTEGER, CYCLES_HIGH_VFP, CLOCK_HZ = 0.9, 2.0, 10.0, 1e9
PAPER_MS = {"paper_gpad_float": 1.76, "paper_gpad_float_unshaped": 11.76, "paper_343_gpad_float": 47.76}


def record(scenario_name: str, overrides: dict, shaper: dict | None = None
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, object]:
    """(inputs (steps, 18 + 8 plan_steps: step_replay.c's layout), the law's commands (steps, 6),
    its solver's work (steps, 2: GPAD iterations, exact-finish row changes), law) of one flight."""
    import dataclasses

    from sixton_core.vehicle import load_vehicle
    from sixton_orchestration import inprocess
    from sixton_orchestration import scenario as scenarios

    scenario, vehicle = scenarios.load(scenario_name), load_vehicle()
    if shaper:
        scenario = dataclasses.replace(scenario, shaper={**scenario.shaper, **shaper})
    law = inprocess.build_law(scenario, vehicle, overrides)
    rows, commands, solver_work = [], [], []

    class Recorder:
        def __getattr__(self, name):
            return getattr(law, name)

        def step(self, x, r, battery_voltage_v=None, plan=None):
            result = law.step(x, r, battery_voltage_v=battery_voltage_v, plan=plan)
            steps = law.plan_steps   # the rows the step reads (step_replay.c's input layout)
            planned = plan is not None and steps > 0
            rows.append(np.concatenate([x, r, [np.nan if battery_voltage_v is None else battery_voltage_v,
                                               float(planned)],
                                        *((p[:steps].ravel() for p in plan) if planned else
                                          (np.zeros(4 * steps), np.zeros(4 * steps)))]))
            commands.append(result.mv)
            solver_work.append((result.iterations, result.exact_finish_steps))
            return result

    inprocess.fly(scenario, vehicle=vehicle, law=Recorder())
    return np.array(rows), np.array(commands), np.array(solver_work, dtype=float).reshape(-1, 2), law


def build(source_dir: Path, cc: str, flags: list[str], precision: str, out: Path, extra: list[str]) -> Path:
    """step_replay of a generated bundle, built in ``out``: GPAD's core as ``libgpad.a`` (one
    object per source: sixton_gpad.C_SOURCES), the step and the driver as objects of their own
    (qemu_count.replay_groups and the sizes read them so)."""
    import sixton_gpad

    define = ["-DGPAD_FLOAT"] if precision == "float" else []

    def compile_one(name: str) -> Path:
        obj = out / f"{Path(name).stem}.o"
        subprocess.run([cc, *STRICT, *flags, *define, *extra, "-I", str(source_dir), "-c", str(source_dir / name),
                        "-o", str(obj)], check=True, cwd=out)
        return obj

    core = [compile_one(name) for name in sixton_gpad.C_SOURCES]
    ar = ARM_AR if cc == ARM_CC else "ar"
    subprocess.run([ar, "rcs", str(out / GPAD_LIBRARY), *map(str, core)], check=True, cwd=out)
    objects = [compile_one("sixton_mpc_step.c"), compile_one("step_replay.c")]
    program = out / "step_replay"
    subprocess.run([cc, *flags, *([f for f in extra if f == "-static"]), *map(str, objects), str(out / GPAD_LIBRARY),
                    "-o", str(program), "-lm"], check=True, cwd=out)
    return program


GPAD_LIBRARY = "libgpad.a"   # build()'s archive of GPAD's core

# step_replay's output row: mv[6], iterations, status, failsafe, ns, exact-finish row changes
REPLAY_COLUMNS = 11
WORK_COLUMNS = [6, 10]


def replay(program: Path, passes: int, inputs: np.ndarray, work: Path) -> np.ndarray:
    """step_replay's output rows (mv[6], iterations, status, failsafe, ns, exact-finish row
    changes) for ``inputs``."""
    (work / "in.bin").write_bytes(np.ascontiguousarray(inputs, dtype=np.float64).tobytes())
    subprocess.run([str(program), str(work / "in.bin"), str(work / "out.bin"), str(passes)], check=True)
    return np.fromfile(work / "out.bin", dtype=np.float64).reshape(-1, REPLAY_COLUMNS)


def agreement(out: np.ndarray, commands: np.ndarray, solver_work: np.ndarray, half_range: np.ndarray) -> dict:
    gap = np.abs(out[:, :6] - commands) / half_range
    same = np.all(out[:, WORK_COLUMNS] == solver_work, axis=1)   # iterations and exact-finish row changes
    return {"max_command_difference_rel": float(gap.max()),
            "iterations_equal_share": float(np.mean(same)),
            "iterations_differ_steps": int(np.sum(~same))}


def section_sizes(obj: Path) -> dict:
    text = subprocess.run(["arm-linux-gnueabihf-size", "-A", str(obj)], capture_output=True, text=True,
                          check=True).stdout
    sizes = {}
    for line in text.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            key = parts[0][1:].split(".")[0]     # .rodata.cst8 -> rodata
            if key in ("text", "rodata", "data", "bss"):
                sizes[key] = sizes.get(key, 0) + int(parts[1])
    return sizes


def deepest_stack(ci_files: list[Path], root: str = "sixton_mpc_step") -> tuple[int, list[str]]:
    """Bytes of the deepest static call chain from ``root`` in GCC's .ci call graphs."""
    frame, edges = {}, {}
    for path in ci_files:
        for line in path.read_text().splitlines():
            node = re.match(r'node: \{ title: "([^"]+)" label: "[^"]*\\n(\d+) bytes', line)
            if node:
                frame[node.group(1)] = int(node.group(2))
            edge = re.match(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', line)
            if edge:
                edges.setdefault(edge.group(1), set()).add(edge.group(2))

    def walk(name, seen):
        if name in seen:
            raise RuntimeError(f"recursion through {name}: no static stack bound")
        below = [walk(callee, seen | {name}) for callee in edges.get(name, ())]
        best = max(below, default=(0, []))
        return frame.get(name, 0) + best[0], [name, *best[1]]

    total, chain = walk(root, frozenset())
    return total, [name.rsplit(":", 1)[-1] for name in chain]   # "path/x.c:solve_prepare" -> "solve_prepare"


def stats(values) -> dict:
    v = np.asarray(values, dtype=float)
    return {"median": float(np.median(v)), "p99": float(np.percentile(v, 99)), "max": float(v.max())}


def a8_time_range(instructions: np.ndarray, fp_instructions: np.ndarray) -> dict:
    """Stats of the 1 GHz Cortex-A8 time [ms] per step at the module docstring's low and high CPI."""
    high_cycles = CPI_HIGH_INTEGER * (instructions - fp_instructions) + CYCLES_HIGH_VFP * fp_instructions
    return {"a8_ms_low": stats(instructions * CPI_LOW / CLOCK_HZ * 1e3),
            "a8_ms_high": stats(high_cycles / CLOCK_HZ * 1e3)}


def run_config(name: str, scenarios: list[str], work: Path) -> dict:
    from sixton_mpc.codegen import generate

    from sixton_bench.qemu_count import StepCounts, count_steps, replay_groups

    overrides, _, what, shaper = CONFIGS[name]
    flights = {s: record(s, overrides, shaper) for s in scenarios}
    law = next(iter(flights.values()))[3]
    source = generate(law, work / name / "src")
    precision = law.solver_settings.precision
    host_dir = work / name / "host"
    host_dir.mkdir(parents=True, exist_ok=True)
    host = build(source, "cc", HOST_FLAGS, precision, host_dir, [])
    arm_dir = work / name / "arm"
    arm_dir.mkdir(parents=True, exist_ok=True)
    arm = build(source, ARM_CC, ARM_FLAGS, precision, arm_dir, ["-fstack-usage", "-fcallgraph-info=su", "-static"])
    group_of = replay_groups(arm_dir)
    per_scenario, all_instr, all_fp32, all_fp64, all_time, all_iters, all_finish, split = {}, [], [], [], [], [], [], {}
    for scenario, (inputs, commands, solver_work, flight_law) in flights.items():
        half = flight_law.model.mv_half_range
        t0 = time.time()
        native = replay(host, 5, inputs, host_dir)
        counts = count_steps(arm, [str(host_dir / "in.bin"), str(arm_dir / "out.bin"), "0"], "step_boundary", group_of)
        target = np.fromfile(arm_dir / "out.bin", dtype=np.float64).reshape(-1, REPLAY_COLUMNS)
        if len(counts.instructions) != len(inputs) + 1:
            raise RuntimeError(f"{name}/{scenario}: {len(counts.instructions)} counted parts for set-up + "
                               f"{len(inputs)} steps")
        setup_instructions = counts.instructions[0]   # sixton_mpc_init: GPAD's set-up from the generated data
        counts = StepCounts(counts.instructions[1:], counts.fp32[1:], counts.fp64[1:], counts.by_group[1:])
        instr = np.array(counts.instructions)
        per_scenario[scenario] = {
            "steps": len(inputs), "setup_instructions": setup_instructions, "iterations": stats(solver_work[:, 0]),
            "polish_steps": stats(solver_work[:, 1]),
            "instructions": stats(instr), "x86_step_us": stats(native[:, 9] / 1e3),
            **a8_time_range(instr, np.array(counts.fp32) + np.array(counts.fp64)),
            "x86_vs_python": agreement(native, commands, solver_work, half),
            "a8_vs_python": agreement(target, commands, solver_work, half),
        }
        all_instr += counts.instructions
        all_fp32 += counts.fp32
        all_fp64 += counts.fp64
        all_time += list(native[:, 9] / 1e3)
        all_iters += list(solver_work[:, 0])
        all_finish += list(solver_work[:, 1])
        for step in counts.by_group:
            for group, n in step.items():
                split[group] = split.get(group, 0) + n
        print(f"  {name:22s} {scenario:24s} instructions median/p99/max "
              f"{np.median(instr):9.0f} {np.percentile(instr, 99):9.0f} {instr.max():9.0f}  "
              f"x86 {np.median(native[:, 9]) / 1e3:6.2f} us  ({time.time() - t0:.0f} s)", flush=True)
    instr = np.array(all_instr)
    fp32, fp64 = np.array(all_fp32), np.array(all_fp64)
    sizes = {"gpad": section_sizes(arm_dir / GPAD_LIBRARY), "step": section_sizes(arm_dir / "sixton_mpc_step.o"),
             "context_bytes": section_sizes(arm_dir / "step_replay.o").get("bss", 0)}
    stack, chain = deepest_stack(sorted(arm_dir.glob("*.ci")))
    total = sum(split.values())
    return {"what": what, "overrides": overrides, "precision": precision, "n_var": law.qp.n_var, "n_con": law.qp.n_con,
            "scenarios": per_scenario, "iterations": stats(all_iters), "polish_steps": stats(all_finish),
            "instructions": stats(instr),
            "fp32_share": float(fp32.sum() / instr.sum()), "fp64_share": float(fp64.sum() / instr.sum()),
            "instruction_split": {g: n / total for g, n in sorted(split.items())},
            **a8_time_range(instr, fp32 + fp64), "x86_step_us": stats(all_time), "sizes": sizes,
            "stack_bytes": stack, "stack_chain": chain,
            "setup_instructions": max(s["setup_instructions"] for s in per_scenario.values()),
            "paper_ms": PAPER_MS.get(name)}


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--configs", nargs="*", default=list(CONFIGS), choices=list(CONFIGS))
    parser.add_argument("--scenarios", nargs="*", default=None, help="override every configuration's scenarios")
    args = parser.parse_args()
    missing = [tool for tool in (ARM_CC, "qemu-arm", "arm-linux-gnueabihf-size", "arm-linux-gnueabihf-nm", "cc")
               if shutil.which(tool) is None]
    if missing:
        print(f"bench_codegen: missing {missing}: scripts/setup_test_tools.sh installs the ARM toolchain and qemu",
              file=sys.stderr)
        return 2
    out = Path(args.out)
    work = out / "codegen"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    results = {}
    for name in args.configs:
        scenarios = args.scenarios or (PAPER_SCENARIOS if CONFIGS[name][1] == "paper" else CONFIGS[name][1])
        results[name] = run_config(name, scenarios, work)
    meta = {"qemu": subprocess.run(["qemu-arm", "--version"], capture_output=True, text=True).stdout.splitlines()[0],
            "arm_cc": subprocess.run([ARM_CC, "--version"], capture_output=True, text=True).stdout.splitlines()[0],
            "arm_flags": ARM_FLAGS, "host_flags": HOST_FLAGS, "cpi_low": CPI_LOW, "cpi_high_integer": CPI_HIGH_INTEGER,
            "cycles_high_vfp": CYCLES_HIGH_VFP, "clock_hz": CLOCK_HZ}
    harness.write_json(out / "codegen.json", {"meta": meta, "configs": results})
    print(f"\n{'configuration':22s} {'rows':>4} | {'iterations p50/p99/max':>22} | "
          f"{'A8 instructions p50/p99/max':>28} |"
          f" {'A8 1 GHz ms p50 / p99 / max (low-high)':>40} | paper ms | x86 us p50/p99")
    for name, r in results.items():
        i, lo, hi = r["instructions"], r["a8_ms_low"], r["a8_ms_high"]
        it, x86 = r["iterations"], r["x86_step_us"]
        print(f"{name:22s} {r['n_con']:4d} | {it['median']:6.0f} {it['p99']:6.0f} {it['max']:6.0f}     | "
              f"{i['median']:8.0f} {i['p99']:8.0f} {i['max']:9.0f} | "
              f"{lo['median']:.3f}-{hi['median']:.3f} / {lo['p99']:.3f}-{hi['p99']:.3f} / "
              f"{lo['max']:.2f}-{hi['max']:.2f} |"
              f" {r['paper_ms'] or '-'} | {x86['median']:.1f} {x86['p99']:.1f}")
    plot(results, out / "codegen_instructions.png")
    print(f"\nwrote {out / 'codegen.json'} and {out / 'codegen_instructions.png'}")
    return 0


def plot(results: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    names = list(results)
    data = [[r["instructions"]["median"], r["instructions"]["p99"], r["instructions"]["max"]]
            for r in results.values()]
    x = np.arange(len(names))
    for k, label in enumerate(("median", "p99", "max")):
        ax.bar(x + (k - 1) * 0.27, [d[k] for d in data], 0.27, label=label)
    ax.set_yscale("log")
    ax.set_xticks(x, names, rotation=20, ha="right")
    ax.set_ylabel("ARM instructions per MPC step (qemu-arm)")
    ax.set_title("Generated MPC step on the Cortex-A8: executed instructions per step")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    sys.exit(main())
