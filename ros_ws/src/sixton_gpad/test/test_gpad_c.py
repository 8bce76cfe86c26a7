"""The C core on its own: native double/float builds, no allocation in setup or solve, the
paper's Cortex-A8 build under qemu-arm compared with the x86 result, and its file list."""
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from qp_generators import paper_random_qp, reference_solution

GPAD_DIR = Path(__file__).resolve().parents[1]
N_QPS = 40


@pytest.fixture(scope="module")
def qp_set(tmp_path_factory) -> Path:
    """A fixed QP set in the C test's text format, with reference objectives."""
    rng = np.random.default_rng(2024)
    path = tmp_path_factory.mktemp("gpad") / "qps.txt"
    lines = [str(N_QPS)]
    for _ in range(N_QPS):
        H, c, G, b = paper_random_qp(int(rng.integers(2, 16)), rng)
        f_star = reference_solution(H, c, G, b)[1]
        lines.append(f"{len(c)} {len(b)}")
        lines.append(" ".join(f"{v:.17g}" for v in np.concatenate([H.ravel(), c, G.ravel(), b, [f_star]])))
    path.write_text("\n".join(lines) + "\n")
    return path


def build(tmp_path: Path, *make_args: str) -> Path:
    out = tmp_path / "build"
    result = subprocess.run(["make", "-C", str(GPAD_DIR), f"BUILD={out}", *make_args], capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    return out


def run(command: list[str]) -> list[dict]:
    result = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr
    rows = []
    for line in result.stdout.splitlines():
        if line.startswith("qp "):
            head, _, w = line.partition(" w ")
            f = head.split()
            rows.append({"status": int(f[3]), "iterations": int(f[5]), "objective": float(f[7]),
                         "w": np.array([float(x) for x in w.split()])})
    assert len(rows) == N_QPS
    return rows


def test_native_builds_solve_the_set_without_allocating(qp_set, tmp_path):
    out = build(tmp_path)
    double = run([str(out / "gpad_test_double"), str(qp_set), "1e-6"])
    single = run([str(out / "gpad_test_float"), str(qp_set), "1e-3"])
    for d, s in zip(double, single, strict=True):
        assert d["status"] == s["status"] == 1
        assert np.allclose(d["w"], s["w"], rtol=2e-2, atol=2e-2)


def test_the_listed_c_sources_are_the_core_as_installed():
    """sixton_gpad.C_SOURCES and C_HEADERS (what the generated MPC step's bundle compiles) are every
    C file of src/ and header of include/ and src/, and the installed copies (setup.py) are these."""
    import sixton_gpad

    headers = [*(GPAD_DIR / "include").glob("*.h"), *(GPAD_DIR / "src").glob("*.h")]
    assert sorted(sixton_gpad.C_SOURCES) == sorted(p.name for p in (GPAD_DIR / "src").glob("*.c"))
    assert sorted(sixton_gpad.C_HEADERS) == sorted(p.name for p in headers)
    for source in [*(GPAD_DIR / "src").glob("*.c"), *headers]:
        assert (sixton_gpad.C_SOURCE_DIR / source.name).read_bytes() == source.read_bytes(), \
            f"{source.name}: the installed copy is stale (rebuild: scripts/setup.sh)"


def test_core_object_references_no_allocator(tmp_path):
    out = build(tmp_path, f"{tmp_path / 'build'}/libgpad.a")
    undefined = subprocess.run(["nm", "-u", str(out / "libgpad.a")], capture_output=True, text=True,
                               check=True).stdout.split()
    assert not {"malloc", "calloc", "realloc", "free"} & set(undefined), undefined


def test_allocation_counter_catches_an_allocation(tmp_path):
    # The counter must be able to fail: a core that allocates in solve is caught.
    src = tmp_path / "src"
    shutil.copytree(GPAD_DIR, src, ignore=shutil.ignore_patterns("build", "__pycache__"))
    core = src / "src" / "gpad_iterate.c"
    text = core.read_text().replace("#include <string.h>", "#include <string.h>\n#include <stdlib.h>", 1)
    leak = "    { void *volatile scratch = malloc(16); free(scratch); }\n"
    anchor = "    eps_v = solve_aim_inside(s, s->settings.eps_g, s->settings.eps_v);"
    assert anchor in text, "the planted allocation needs a line of gpad_solve to stand before"
    text = text.replace(anchor, leak + anchor, 1)
    core.write_text(text)
    out = tmp_path / "out"
    subprocess.run(["make", "-C", str(src), f"BUILD={out}", f"{out}/gpad_test_double"], check=True,
                   capture_output=True, timeout=300)
    rng = np.random.default_rng(0)
    H, c, G, b = paper_random_qp(3, rng)
    qp = tmp_path / "one.txt"
    values = " ".join(f"{v:.17g}" for v in np.concatenate([H.ravel(), c, G.ravel(), b, [0.0]]))
    qp.write_text(f"1\n3 6\n{values}\n")
    result = subprocess.run([str(out / "gpad_test_double"), str(qp)], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 1 and "allocation calls" in result.stderr


ARM_MISSING = [t for t in ("arm-linux-gnueabihf-gcc", "qemu-arm") if shutil.which(t) is None]


def test_cortex_a8_build_matches_x86(qp_set, tmp_path):
    if ARM_MISSING:   # under CI a missing toolchain fails the test: a skip there would prove nothing
        (pytest.fail if os.environ.get("CI") == "true" else pytest.skip)(
            f"ARM toolchain absent ({ARM_MISSING}); scripts/setup_test_tools.sh installs "
            "gcc-arm-linux-gnueabihf and qemu-user")
    native = build(tmp_path / "x86")
    arm = build(tmp_path / "arm", "CROSS=arm")
    for precision, eps in (("double", "1e-6"), ("float", "1e-3")):
        x86 = run([str(native / f"gpad_test_{precision}"), str(qp_set), eps])
        a8 = run(["qemu-arm", "-cpu", "cortex-a8", str(arm / f"gpad_test_{precision}_arm"), str(qp_set), eps])
        for x, a in zip(x86, a8, strict=True):
            assert x["status"] == a["status"] == 1
            # -ffast-math reorders sums: same answer to the solver tolerance, not bit for bit
            tol = 1e-4 if precision == "double" else 2e-2
            assert np.allclose(x["w"], a["w"], rtol=tol, atol=tol)
            assert abs(x["objective"] - a["objective"]) <= 10 * float(eps) * max(1, abs(x["objective"]))
