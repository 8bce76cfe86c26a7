"""Every node executable is installed where `ros2 run <pkg> <exe>` looks for it.

ros2run resolves an executable with ament_index_python: the package's prefix from the ament
resource index, then ``<prefix>/lib/<pkg>/<exe>``, which must be a file with the executable bit.
This test does exactly that lookup for every console script the packages declare.
"""
import ast
import os
from pathlib import Path

import pytest
from ament_index_python.packages import get_package_prefix, get_package_share_directory
from testenv import REPO

PYTHON_PACKAGES = ["sixton_core", "sixton_sim", "sixton_mpc", "sixton_baseline"]


def declared_executables(package: str) -> list[str]:
    """Console-script names in the package's setup.py (read with ast, not executed)."""
    tree = ast.parse((REPO / "ros_ws" / "src" / package / "setup.py").read_text())
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and " = " in node.value \
                and ":" in node.value:
            names.append(node.value.split("=")[0].strip())
    return names


def ros2_run_path(package: str, executable: str) -> Path:
    """The path ros2run.api.get_executable_path would return, or raise like it does."""
    prefix = get_package_prefix(package)
    path = Path(prefix) / "lib" / package / executable
    if not (path.is_file() and os.access(path, os.X_OK)):
        raise FileNotFoundError(f"{package}: no executable {executable} at {path}")
    return path


def test_declared_executables_include_the_simulator():
    assert "sim_node" in declared_executables("sixton_sim")


@pytest.mark.parametrize("package", [*PYTHON_PACKAGES, "sixton_msgs", "sixton_gpad"])
def test_package_is_in_the_ament_index(package):
    share = Path(get_package_share_directory(package))
    assert (share / "package.xml").is_file()


@pytest.mark.parametrize(("package", "executable"),
                         [(p, e) for p in PYTHON_PACKAGES for e in declared_executables(p)])
def test_executable_found_like_ros2_run(package, executable):
    path = ros2_run_path(package, executable)
    assert path.read_text().startswith("#!"), f"{path} has no interpreter line"


def test_lookup_fails_for_an_undeclared_executable():
    with pytest.raises(FileNotFoundError, match="no executable"):
        ros2_run_path("sixton_sim", "no_such_node")
