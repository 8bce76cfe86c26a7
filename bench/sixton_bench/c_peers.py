"""The C cores of GPAD's peers, fetched as their pinned source distributions and built beside
GPAD in one C timing program (ros_ws/src/sixton_gpad/Makefile, target `peers`), so that
scripts/bench_solvers.py measures every solver at the same level: C against C, the same QPs,
one run (issue #18).

  python -m sixton_bench.c_peers [--cache DIR]     fetch, check, build; print the programs' paths

DAQP 0.11.0 (MIT): its PyPI sdist carries the C core in csrc/. OSQP 1.1.3's sdist holds no C
sources: its CMakeLists.txt fetches the core from github.com (FetchContent), which this machine
cannot reach, so OSQP is measured through its Python binding only (labelled so).
"""
from __future__ import annotations

import argparse
import hashlib
import subprocess
import sys
import tarfile
import urllib.request
from pathlib import Path

from sixton_bench import harness

REPO = harness.REPO
GPAD_DIR = REPO / "ros_ws" / "src" / "sixton_gpad"
DAQP_VERSION = "0.11.0"
DAQP_URL = ("https://files.pythonhosted.org/packages/c2/5d/6ae925a74c02e68a1356a49261dc42af98fa1cda75c16428e49cb7b1f0f9/"
            f"daqp-{DAQP_VERSION}.tar.gz")
DAQP_SHA256 = "2f27baf18d2acca14186498e651b34e0bed455627e777d3fd8ba655e7e40f920"


class PeerError(RuntimeError):
    pass


def fetch_daqp(cache: Path) -> Path:
    """DAQP's source tree in `cache` (downloaded once, its SHA-256 checked every time)."""
    cache.mkdir(parents=True, exist_ok=True)
    archive = cache / f"daqp-{DAQP_VERSION}.tar.gz"
    if not archive.exists():
        print(f"[c_peers] fetching DAQP {DAQP_VERSION} source distribution", file=sys.stderr)
        try:
            with urllib.request.urlopen(DAQP_URL, timeout=120) as response:
                data = response.read()
        except OSError as exc:
            raise PeerError(f"cannot fetch {DAQP_URL}: {exc}") from exc
        archive.write_bytes(data)
    digest = hashlib.sha256(archive.read_bytes()).hexdigest()
    if digest != DAQP_SHA256:
        archive.unlink()
        raise PeerError(f"{archive.name}: SHA-256 {digest}, expected {DAQP_SHA256} (removed; fetch again)")
    tree = cache / f"daqp-{DAQP_VERSION}"
    if not (tree / "csrc" / "src").is_dir():
        with tarfile.open(archive) as tar:
            tar.extractall(cache, filter="data")
    return tree


def build_peers(build: Path, cache: Path) -> Path:
    """Build peer_bench_double and peer_bench_float (GPAD and DAQP) into `build`."""
    daqp = fetch_daqp(cache)
    run = subprocess.run(["make", "-C", str(GPAD_DIR), f"BUILD={build}", f"DAQP_DIR={daqp}", "peers"],
                         capture_output=True, text=True)
    if run.returncode != 0:
        raise PeerError(f"building the C peers failed:\n{run.stdout[-2000:]}{run.stderr[-2000:]}")
    return build


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cache", type=Path, default=REPO / "bench_out" / "c_peers")
    parser.add_argument("--build", type=Path, default=REPO / "bench_out" / "c_build")
    args = parser.parse_args()
    try:
        build = build_peers(args.build.resolve(), args.cache.resolve())
    except PeerError as exc:
        print(f"c_peers: {exc}", file=sys.stderr)
        return 1
    for name in ("peer_bench_double", "peer_bench_float"):
        print(build / name)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
