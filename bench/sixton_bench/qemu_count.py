"""Executed ARM instructions per step of a program under qemu-arm (scripts/bench_codegen.py).

qemu-arm 7.2 logs, with ``-d in_asm,exec,nochain``, every translation block once when it is
translated (``IN:`` and one line per guest instruction) and every execution of a block (``Trace``
with the block's guest PC and symbol; ``nochain`` makes every execution pass through the logger).
The instructions executed are the sum, over the executed blocks, of each block's instruction
count as last translated. The log is split into steps at each execution of the marker function
(step_replay.c's ``step_boundary``: each entry into it, not each of its blocks).
``singlestep_counts`` is the cross-check: with
``-singlestep -d nochain,exec`` every block is one instruction, so the count is the number of
``Trace`` lines (tests/test_codegen_target.py compares the two on a short sequence).

Per block the counter also keeps the floating-point arithmetic instructions by precision (f32,
f64: VFP ``vadd``, ``vmul``, ``vdiv``, ``vsqrt``, ... with an ``.f32``/``.f64`` suffix) and which
symbol the block belongs to, so that a step's instructions split by function group.
"""
from __future__ import annotations

import os
import re
import subprocess
import tempfile
from collections import defaultdict
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

VFP_ARITHMETIC = ("vadd", "vsub", "vmul", "vnmul", "vmla", "vmls", "vnmla", "vnmls", "vfma", "vfms", "vdiv",
                  "vsqrt", "vabs", "vneg", "vcmp", "vcmpe", "vcvt")
_TRACE = re.compile(rb"^Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\] ?(\S*)$")
_INSN = re.compile(rb"^0x([0-9a-f]+):\s+(?:[0-9a-f]{4,8}\s)+\s*(\S+)")


@dataclass
class StepCounts:
    """Per step (between two markers): instructions, FP arithmetic by precision, and by group."""

    instructions: list = field(default_factory=list)
    fp32: list = field(default_factory=list)
    fp64: list = field(default_factory=list)
    by_group: list = field(default_factory=list)   # {group: instructions} per step


def _block_counts(lines: list[bytes]) -> tuple[int, int, int]:
    count = fp32 = fp64 = 0
    for line in lines:
        match = _INSN.match(line)
        if not match:
            continue
        count += 1
        mnemonic = match.group(2).decode()
        base = mnemonic.split(".")[0]
        if base in VFP_ARITHMETIC:
            if ".f64" in mnemonic or mnemonic.endswith("f64"):
                fp64 += 1
            elif ".f32" in mnemonic:
                fp32 += 1
    return count, fp32, fp64


def parse_log(stream, marker: str, group_of) -> StepCounts:
    """StepCounts of a ``-d in_asm,exec,nochain`` log read from ``stream`` (binary, line by line);
    ``group_of(symbol)`` names the group of a symbol; the instructions before the first marker
    and after the last are dropped."""
    blocks: dict[int, tuple[int, int, int]] = {}
    out = StepCounts()
    marker_b = marker.encode()
    current = None                       # [instructions, fp32, fp64, {group: n}] of the open step
    pending: list[bytes] | None = None   # lines of the block being translated
    pending_pc = None
    groups: dict[bytes, str] = {}
    previous = b""
    for line in stream:
        line = line.rstrip(b"\n")
        if pending is not None:
            if line.startswith(b"0x"):
                if pending_pc is None:
                    pending_pc = int(line[2:line.index(b":")], 16)
                pending.append(line)
                continue
            blocks[pending_pc] = _block_counts(pending)
            pending, pending_pc = None, None
        if line.startswith(b"Trace"):
            match = _TRACE.match(line)
            if match is None:
                continue
            symbol = match.group(2)
            entering, previous = symbol == marker_b and previous != marker_b, symbol
            if symbol == marker_b:
                if not entering:         # the marker's later blocks (one per instruction with -singlestep)
                    continue
                if current is not None:
                    out.instructions.append(current[0])
                    out.fp32.append(current[1])
                    out.fp64.append(current[2])
                    out.by_group.append(dict(current[3]))
                current = [0, 0, 0, defaultdict(int)]
                continue
            if current is None:
                continue
            group = groups.get(symbol)
            if group is None:
                group = groups[symbol] = group_of(symbol.decode())
            if group is None:            # the driver's own code (main, libc I/O): not the step
                continue
            n, f32, f64 = blocks[int(match.group(1), 16)]
            current[0] += n
            current[1] += f32
            current[2] += f64
            current[3][group] += n
        elif line.startswith(b"IN:"):
            pending = []
    return out


@contextmanager
def _qemu_log(program: Path, args: list[str], options: list[str], qemu: str):
    """The log of ``program args`` under ``qemu -cpu cortex-a8 OPTIONS``, read from a FIFO as it is
    written (no multi-GB file); a failed program raises once the log is read."""
    with tempfile.TemporaryDirectory() as tmp:
        fifo = Path(tmp) / "qemu.log"
        os.mkfifo(fifo)
        proc = subprocess.Popen([qemu, "-cpu", "cortex-a8", *options, "-D", str(fifo), str(program), *args],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        with open(fifo, "rb", buffering=1 << 22) as stream:
            yield stream
        _, err = proc.communicate()
        if proc.returncode != 0:
            raise RuntimeError(f"{program} under {qemu} failed ({proc.returncode}): {err.decode()[-500:]}")


def count_steps(program: Path, args: list[str], marker: str, group_of, qemu: str = "qemu-arm") -> StepCounts:
    """Run ``program args`` under qemu with the block log piped into parse_log."""
    with _qemu_log(program, args, ["-d", "in_asm,exec,nochain"], qemu) as stream:
        return parse_log(stream, marker, group_of)


def singlestep_counts(program: Path, args: list[str], marker: str, group_of, qemu: str = "qemu-arm") -> list[int]:
    """Instructions per step from ``-singlestep -d nochain,exec`` (one Trace line per instruction)."""
    steps, current, previous = [], None, ""
    with _qemu_log(program, args, ["-singlestep", "-d", "nochain,exec"], qemu) as stream:
        for line in stream:
            match = _TRACE.match(line.rstrip(b"\n"))
            if match is None:
                continue
            symbol = match.group(2).decode()
            entering, previous = symbol == marker and previous != marker, symbol
            if symbol == marker:
                if entering and current is not None:
                    steps.append(current)
                if entering:
                    current = 0
            elif current is not None and group_of(symbol) is not None:
                current += 1
    return steps


def replay_groups(build_dir: Path, nm: str = "arm-linux-gnueabihf-nm"):
    """group_of for a step_replay build in ``build_dir`` (bench_codegen.build): "gpad", "step",
    "libm/libc" by the object (GPAD: its archive) that defines a symbol, None for the replay
    driver's own code (not counted)."""
    groups = symbol_groups({"gpad": build_dir / "libgpad.a", "step": build_dir / "sixton_mpc_step.o",
                            "driver": build_dir / "step_replay.o"}, nm)

    def group_of(symbol: str):
        group = groups.get(symbol, "libm/libc")
        return None if group == "driver" else group

    return group_of


def symbol_groups(objects: dict[str, Path], nm: str = "arm-linux-gnueabihf-nm") -> dict[str, str]:
    """{symbol: group} of the text symbols defined in each group's object file."""
    out = {}
    for group, obj in objects.items():
        listing = subprocess.run([nm, "--defined-only", str(obj)], capture_output=True, text=True, check=True).stdout
        for line in listing.splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[1] in "tTW":
                out[parts[2]] = group
    return out
