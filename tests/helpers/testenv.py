"""Paths and process helpers shared by the integration tests."""
from __future__ import annotations

import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
HELPERS = REPO / "tests" / "helpers"


def child_env(**extra: str) -> dict[str, str]:
    """Environment for a child Python process that can import the test helpers."""
    env = {**os.environ, **extra}
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(HELPERS), os.environ.get("PYTHONPATH")]))
    return env


def helper_command(script: str, *args: str) -> list[str]:
    """Command line running tests/helpers/<script> with this interpreter."""
    return [sys.executable, str(HELPERS / script), *args]


def require(available: bool, what: str) -> None:
    """A test that needs a tool, root or a capability: under CI (CI=true) its absence fails the
    test naming it (a skipped test proves nothing there); elsewhere it skips, saying how to get it."""
    import pytest

    if not available:
        if os.environ.get("CI") == "true":
            pytest.fail(f"required under CI, missing: {what}")
        pytest.skip(what)
