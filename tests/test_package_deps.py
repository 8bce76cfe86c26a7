"""One home per thing, checked (issue #33, item 7): the Sixton packages' Python modules (ros_ws/src/
sixton_*/sixton_*, tests and setup.py apart), read with ast (nothing is imported or executed),
- import no cycle, module to module or package to package;
- import exactly what their package.xml declares to run with (<depend>, <exec_depend>): every
  third-party or sibling package imported is declared, and every declared one is imported (a
  rosdep key python3-numpy is the import numpy, a ROS package is imported by its name);
- read no other package's private names: no private module (a dotted part starting with '_'),
  no ``from x import _name``, no ``x._name`` on a name imported from another package.
Each check is a function of the source tree; a test plants each violation in a tree of its own
and sees the check name it."""
from __future__ import annotations

import ast
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from testenv import REPO

SRC = REPO / "ros_ws" / "src"
STDLIB = set(sys.stdlib_module_names)
# rosdep keys of Python libraries whose import name is not the key without "python3-" and "-pip"
# (a PyPI-only key), dashes as underscores
KEY_IMPORTS = {"python3-yaml": "yaml", "python3-mcap-ros2-support-pip": "mcap_ros2", "python3-rerun-sdk-pip": "rerun"}


def packages(src: Path = SRC) -> list[str]:
    return sorted(p.name for p in src.iterdir() if (p / "package.xml").is_file())


def python_packages(src: Path = SRC) -> list[str]:
    return [p for p in packages(src) if (src / p / p).is_dir()]


def import_name(key: str) -> str:
    """The top-level import of a package.xml dependency: a rosdep key python3-X or python3-X-pip
    is X's import (KEY_IMPORTS where it differs), a ROS package its own name."""
    if key in KEY_IMPORTS:
        return KEY_IMPORTS[key]
    if not key.startswith("python3-"):
        return key
    return key.removeprefix("python3-").removesuffix("-pip").replace("-", "_")


def declared(package: str, src: Path = SRC) -> dict[str, str]:
    """{import name: package.xml key} of what the package declares to run with."""
    root = ET.parse(src / package / "package.xml").getroot()
    keys = [e.text.strip() for tag in ("depend", "exec_depend") for e in root.iter(tag)]
    return {import_name(k): k for k in keys}


def modules(package: str, src: Path = SRC) -> dict[str, Path]:
    """{dotted module name: file} of the package's Python modules (a package's is its __init__)."""
    out = {}
    for path in sorted((src / package / package).rglob("*.py")):
        parts = list(path.relative_to(src / package).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _is_guard(test: ast.expr, name: str) -> bool:
    """``if TYPE_CHECKING`` / ``if typing.TYPE_CHECKING`` (name TYPE_CHECKING) or ``if __name__ == "__main__"``."""
    if name == "TYPE_CHECKING":
        return (isinstance(test, ast.Name) and test.id == name) or (isinstance(test, ast.Attribute)
                                                                   and test.attr == name)
    return (isinstance(test, ast.Compare) and isinstance(test.left, ast.Name) and test.left.id == "__name__"
            and len(test.comparators) == 1 and isinstance(test.comparators[0], ast.Constant)
            and test.comparators[0].value == "__main__")


def imports(module: str, path: Path, skip_main: bool = False) -> list[tuple[str, list[str], int]]:
    """(absolute module imported from, [names imported from it], line) of every import the module
    runs, wherever it stands (a function's too); ``import a.b`` is ("a.b", [], line). Imports for
    type checkers only (``if TYPE_CHECKING:``) are left out, and with ``skip_main`` the body of
    ``if __name__ == "__main__":`` (run as a script, as another module than this one)."""
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    out = []

    def visit(node):
        if isinstance(node, ast.If) and (_is_guard(node.test, "TYPE_CHECKING")
                                         or (skip_main and _is_guard(node.test, "__main__"))):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            out.extend((a.name, [], node.lineno) for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package[:len(package) - (node.level - 1)]
                base = ".".join(up + ([base] if base else []))
            out.append((base, [a.name for a in node.names], node.lineno))
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text()))
    return out


def imported(package: str, src: Path = SRC) -> dict[str, set[str]]:
    """{top-level package imported (not the standard library's, not its own): {file, ...}}."""
    out: dict[str, set[str]] = {}
    for module, path in modules(package, src).items():
        for name, _, _ in imports(module, path):
            top = name.split(".")[0]
            if top != package and top not in STDLIB:
                out.setdefault(top, set()).add(path.name)
    return out


def undeclared_imports(package: str, src: Path = SRC) -> dict[str, set[str]]:
    return {top: files for top, files in imported(package, src).items() if top not in declared(package, src)}


def unused_declarations(package: str, src: Path = SRC) -> list[str]:
    used = imported(package, src)
    return sorted(key for name, key in declared(package, src).items() if name not in used)


def private_reads(package: str, src: Path = SRC) -> list[str]:
    """Where the package reads another Sixton package's private names: a private module imported,
    ``from x import _name``, or ``name._attr`` on a name imported from another package."""
    siblings = set(packages(src)) - {package}
    found = []
    for module, path in modules(package, src).items():
        where = path.relative_to(src)
        foreign: set[str] = set()        # names bound to another package's modules or objects
        for name, names, line in imports(module, path):
            parts = name.split(".")
            if parts[0] not in siblings:
                continue
            if any(p.startswith("_") for p in parts[1:]):
                found.append(f"{where}:{line}: private module {name}")
            found.extend(f"{where}:{line}: from {name} import {n}" for n in names if n.startswith("_"))
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):          # the names ``import x.y [as z]`` binds
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.split(".")[0] in siblings:
                        foreign.add(a.asname or a.name.split(".")[0])
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module \
                    and node.module.split(".")[0] in siblings:
                foreign.update(a.asname or a.name for a in node.names)
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
                base = node.value
                while isinstance(base, ast.Attribute):
                    base = base.value
                if isinstance(base, ast.Name) and base.id in foreign:
                    found.append(f"{where}:{node.lineno}: {ast.unparse(node)}")
    return found


def import_graph(src: Path = SRC) -> dict[str, set[str]]:
    """{module: {Sixton module it imports}} over every Sixton package's modules (``from a import
    b`` is an edge to a.b where that is a module, else to a; a script's ``__main__`` block left
    out)."""
    every = {m: p for package in python_packages(src) for m, p in modules(package, src).items()}

    def resolve(name: str) -> str | None:
        while name and name not in every:
            name = name.rpartition(".")[0]
        return name or None

    graph: dict[str, set[str]] = {m: set() for m in every}
    for module, path in every.items():
        for name, names, _ in imports(module, path, skip_main=True):
            for target in [resolve(f"{name}.{n}") for n in names if n != "*"] or [resolve(name)]:
                if target and target != module:
                    graph[module].add(target)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The graph's cycles: each strongly connected component of more than one node (Tarjan),
    sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []

    def connect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return sorted(found)


def package_graph(src: Path = SRC) -> dict[str, set[str]]:
    """{package: {Sixton package its modules import}}."""
    out: dict[str, set[str]] = {p: set() for p in python_packages(src)}
    for module, targets in import_graph(src).items():
        out[module.split(".")[0]] |= {t.split(".")[0] for t in targets} - {module.split(".")[0]}
    return out


PYTHON_PACKAGES = python_packages()


def test_the_modules_import_no_cycle():
    found = cycles(import_graph())
    assert not found, f"modules importing each other, round a cycle: {found}"


def test_the_packages_import_each_other_without_a_cycle():
    found = cycles(package_graph())
    assert not found, f"packages importing each other, round a cycle: {found}"


@pytest.mark.parametrize("package", PYTHON_PACKAGES)
def test_every_import_of_another_package_is_declared(package):
    missing = undeclared_imports(package)
    assert not missing, f"{package} imports undeclared packages: {missing}"


@pytest.mark.parametrize("package", PYTHON_PACKAGES)
def test_every_declared_dependency_is_imported(package):
    unused = unused_declarations(package)
    assert not unused, f"{package}'s package.xml declares what none of its modules imports: {unused}"


@pytest.mark.parametrize("package", PYTHON_PACKAGES)
def test_no_package_reads_another_packages_private_names(package):
    found = private_reads(package)
    assert not found, found


def test_the_controllers_do_not_import_each_other():
    assert "sixton_mpc" not in imported("sixton_baseline"), imported("sixton_baseline").get("sixton_mpc")
    assert "sixton_baseline" not in imported("sixton_mpc"), imported("sixton_mpc").get("sixton_baseline")


@pytest.mark.parametrize("controller", ["sixton_mpc", "sixton_baseline"])
def test_the_controllers_do_not_depend_on_the_simulator(controller):
    # the vehicle model they linearise is sixton_core's (issue #33, item 4)
    assert "sixton_sim" not in imported(controller), imported(controller).get("sixton_sim")
    assert "sixton_sim" not in declared(controller)


PACKAGE_XML = """<?xml version="1.0"?>
<package format="3">
  <name>{name}</name>
  {deps}
  <test_depend>python3-pytest</test_depend>
  <export><build_type>ament_python</build_type></export>
</package>
"""


def _tree(root: Path, files: dict[str, str], deps: dict[str, list[str]]) -> Path:
    for package, keys in deps.items():
        (root / package / package).mkdir(parents=True)
        (root / package / package / "__init__.py").write_text("")
        (root / package / "package.xml").write_text(PACKAGE_XML.format(
            name=package, deps="\n  ".join(f"<exec_depend>{k}</exec_depend>" for k in keys)))
    for name, text in files.items():
        (root / name).write_text(text)
    return root


def test_each_check_names_what_was_planted(tmp_path):
    src = _tree(tmp_path, {
        "sx_a/sx_a/low.py": "import numpy\nimport yaml\nfrom sx_b import high\n",
        "sx_a/sx_a/lazy.py": "def f():\n    from . import low\n    return low\n",
        "sx_a/sx_a/typed.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import scipy\n",
        "sx_b/sx_b/high.py": ("import sx_a.lazy as lz\nfrom sx_a.low import _hidden\nfrom sx_a import low\n"
                              "from sx_a._impl import x\nimport sx_a.low\n"
                              "def g():\n    return low._cache, lz.f, sx_a.low._state\n"
                              "if __name__ == '__main__':\n    from sx_a import typed\n"),
        "sx_b/sx_b/fine.py": "import math\nfrom . import high\nfrom .high import g\n",
    }, {"sx_a": ["python3-numpy", "python3-scipy", "sx_b"], "sx_b": ["sx_a", "rclpy"]})
    # cycles: sx_a.low <-> sx_b.high (a function's import counts; the __main__ block does not)
    assert cycles(import_graph(src)) == [["sx_a.lazy", "sx_a.low", "sx_b.high"]]
    assert cycles(package_graph(src)) == [["sx_a", "sx_b"]]
    assert "sx_a.typed" not in import_graph(src)["sx_b.high"]
    assert cycles({"a": {"b"}, "b": {"c"}, "c": set()}) == []
    # declarations: yaml imported, not declared; scipy declared, only a type checker's import;
    # rclpy declared, never imported
    assert undeclared_imports("sx_a", src) == {"yaml": {"low.py"}}
    assert unused_declarations("sx_a", src) == ["python3-scipy"]
    assert unused_declarations("sx_b", src) == ["rclpy"] and undeclared_imports("sx_b", src) == {}
    # private names of another package
    assert private_reads("sx_b", src) == [
        "sx_b/sx_b/high.py:2: from sx_a.low import _hidden",
        "sx_b/sx_b/high.py:4: private module sx_a._impl",
        "sx_b/sx_b/high.py:7: low._cache",
        "sx_b/sx_b/high.py:7: sx_a.low._state",
    ]
    assert private_reads("sx_a", src) == []


def test_rosdep_keys_map_to_their_imports():
    assert [import_name(k) for k in ("python3-numpy", "python3-yaml", "python3-mcap-ros2-support-pip",
                                     "python3-osqp-pip", "rclpy", "sixton_core")] == \
        ["numpy", "yaml", "mcap_ros2", "osqp", "rclpy", "sixton_core"]
