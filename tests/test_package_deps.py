"""One home per thing: every Sixton package imports only packages its package.xml declares, and
none imports another's private modules (a name starting with '_')."""
import ast
import xml.etree.ElementTree as ET

import pytest
from testenv import REPO

SRC = REPO / "ros_ws" / "src"
PACKAGES = sorted(p.name for p in SRC.iterdir() if (p / "package.xml").is_file())
PYTHON_PACKAGES = [p for p in PACKAGES if (SRC / p / p).is_dir()]
# import names of the ROS packages a Sixton package may depend on, by their package.xml names
ROS_IMPORTS = {"rclpy", "rcl_interfaces", "rosgraph_msgs", "std_msgs", "lifecycle_msgs", "geometry_msgs",
               "ament_index_python", "builtin_interfaces", *PACKAGES}


def declared(package: str) -> set[str]:
    root = ET.parse(SRC / package / "package.xml").getroot()
    return {e.text.strip() for tag in ("depend", "exec_depend", "build_depend") for e in root.iter(tag)}


def imported(package: str) -> dict[str, set[str]]:
    """{imported top-level ROS/Sixton package: {file, ...}} of the package's modules (tests excluded)."""
    out: dict[str, set[str]] = {}
    for path in (SRC / package / package).rglob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            for name in names:
                top = name.split(".")[0]
                if top in ROS_IMPORTS and top != package:
                    out.setdefault(top, set()).add(path.name)
    return out


@pytest.mark.parametrize("package", PYTHON_PACKAGES)
def test_every_import_of_another_package_is_declared(package):
    missing = {top: files for top, files in imported(package).items() if top not in declared(package)}
    assert not missing, f"{package} imports undeclared packages: {missing}"


@pytest.mark.parametrize("package", PYTHON_PACKAGES)
def test_no_package_imports_another_packages_private_modules(package):
    private = []
    for path in (SRC / package / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                parts = node.module.split(".")
                if parts[0] in PACKAGES and parts[0] != package and any(p.startswith("_") for p in parts[1:]):
                    private.append((path.name, node.module))
    assert not private, private


def test_the_controllers_do_not_import_each_other():
    assert "sixton_mpc" not in imported("sixton_baseline"), imported("sixton_baseline").get("sixton_mpc")
    assert "sixton_baseline" not in imported("sixton_mpc"), imported("sixton_mpc").get("sixton_baseline")
