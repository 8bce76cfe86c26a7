"""The generated MPC step on the paper's Cortex-A8 (qemu-arm), as scripts/bench_codegen.py runs
it: the ARM build's commands and iteration counts equal the host build's on a recorded flight, and
the per-step instruction counter (bench/sixton_bench/qemu_count.py, block sizes summed) equals qemu's
one-instruction-per-block count on the same steps."""
import os
import shutil
import subprocess

import numpy as np
import pytest
from sixton_bench import codegen as bench_codegen
from sixton_bench import qemu_count

ARM_MISSING = [t for t in ("arm-linux-gnueabihf-gcc", "qemu-arm", "arm-linux-gnueabihf-nm") if shutil.which(t) is None]
STEPS = 60   # the first 0.6 s: take-off, the landed phase, the first solver iterations


@pytest.fixture(scope="module")
def arm_step(tmp_path_factory):
    if ARM_MISSING:   # under CI a missing toolchain fails: a skip there would prove nothing
        (pytest.fail if os.environ.get("CI") == "true" else pytest.skip)(
            f"ARM toolchain absent ({ARM_MISSING}); scripts/setup_test_tools.sh installs it")
    from sixton_mpc.codegen import generate

    work = tmp_path_factory.mktemp("codegen_target")
    inputs, commands, solver_work, law = bench_codegen.record("aggressive_wind_mpc", {"precision": "float"})
    source = generate(law, work / "src")
    build_dir = work / "arm"
    build_dir.mkdir()
    arm = bench_codegen.build(source, bench_codegen.ARM_CC, bench_codegen.ARM_FLAGS, "float", build_dir,
                              ["-fcallgraph-info=su", "-static"])
    (work / "in.bin").write_bytes(np.ascontiguousarray(inputs[:STEPS]).tobytes())
    group_of = qemu_count.replay_groups(build_dir)
    return work, source, arm, group_of, commands[:STEPS], solver_work[:STEPS], law


def test_the_cortex_a8_step_answers_as_the_python_law(arm_step):
    work, _, arm, group_of, commands, solver_work, law = arm_step
    counts = qemu_count.count_steps(arm, [str(work / "in.bin"), str(work / "out.bin"), "0"], "step_boundary", group_of)
    out = np.fromfile(work / "out.bin").reshape(-1, bench_codegen.REPLAY_COLUMNS)
    assert len(out) == STEPS and len(counts.instructions) == STEPS + 1   # the set-up, then one per step
    counts.instructions = counts.instructions[1:]
    assert np.max(np.abs(out[:, :6] - commands) / law.model.mv_half_range) <= 1e-3
    assert np.array_equal(out[:, bench_codegen.WORK_COLUMNS], solver_work)   # iterations, exact-finish changes
    # the cold first step builds its working set row by row, the others reuse the last step's:
    # more row changes cost more instructions, so the counter sees the solver's work
    changes = solver_work[:, 1]
    assert changes.max() > 2 * np.median(changes)
    instructions = np.array(counts.instructions)
    assert instructions[changes == changes.max()].min() > np.median(instructions)


def test_block_counts_equal_single_step_counts(arm_step):
    work, _, arm, group_of, *_ = arm_step
    args = [str(work / "in.bin"), str(work / "out_single.bin"), "0"]
    blocks = qemu_count.count_steps(arm, args, "step_boundary", group_of)
    single = qemu_count.singlestep_counts(arm, args, "step_boundary", group_of)
    assert len(single) == STEPS + 1
    assert blocks.instructions == single
    assert min(single) > 1000


def test_the_generated_bundle_builds_with_its_own_makefile(arm_step):
    _, source, *_ = arm_step
    for target in ("all", "arm"):
        done = subprocess.run(["make", "-C", str(source), target], capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout + done.stderr
    assert (source / "step_replay_arm").is_file() and (source / "libsixton_mpc_step.a").is_file()


def test_the_step_and_gpad_call_no_allocator(arm_step):
    work, *_ = arm_step
    for obj in ("sixton_mpc_step.o", bench_codegen.GPAD_LIBRARY):
        undefined = subprocess.run(["arm-linux-gnueabihf-nm", "-u", str(work / "arm" / obj)], capture_output=True,
                                   text=True, check=True).stdout.split()
        assert not {"malloc", "calloc", "realloc", "free"} & set(undefined), (obj, undefined)
        assert undefined, obj   # the listing is real: libm and memset/memcpy are named


def test_deepest_stack_follows_the_call_graph(arm_step):
    work, *_ = arm_step
    stack, chain = bench_codegen.deepest_stack(sorted((work / "arm").glob("*.ci")))
    assert chain[0] == "sixton_mpc_step" and "gpad_solve" in chain
    assert 256 < stack < 64 * 1024
