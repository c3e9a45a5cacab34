"""The package dependency rule (docs/architecture.md, "Packages"), enforced on every import:

    iauv_msgs  <-  iauv_common  <-  iauv_sim | iauv_perception | iauv_control  <-  iauv_mission  <-  scripts/iauv_tools

Nothing imports sideways (the simulator, perception and control never import each other) or upwards
(no package imports iauv_mission or the tools); the stack's nodes never touch the simulator's ground
truth (only the mission's report, which evaluates a run from its bag, reads it); and each package.xml
declares the packages of the workspace it imports.
"""

from __future__ import annotations

import ast
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest

from iauv_tools.environment import REPO

SRC = REPO / "ros_ws" / "src"
WORKSPACE = ("iauv_msgs", "iauv_common", "iauv_sim", "iauv_perception", "iauv_control", "iauv_mission", "iauv_tools")
ALLOWED = {
    "iauv_common": {"iauv_msgs"},
    "iauv_sim": {"iauv_msgs", "iauv_common"},
    "iauv_perception": {"iauv_msgs", "iauv_common"},
    "iauv_control": {"iauv_msgs", "iauv_common"},
    "iauv_mission": {"iauv_msgs", "iauv_common", "iauv_perception", "iauv_control"},
}
NO_GROUND_TRUTH = ("iauv_perception", "iauv_control", "iauv_mission")
EVALUATION = SRC / "iauv_mission" / "iauv_mission" / "report"  # reads a run's ground truth from its bag


def sources(package: str) -> list[Path]:
    return sorted((SRC / package / package).rglob("*.py"))


def imported_packages(tree: ast.AST) -> set[str]:
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.add(node.module.split(".")[0])
    return found & set(WORKSPACE)


CASES = [(package, path) for package in ALLOWED for path in sources(package)]


@pytest.mark.parametrize("package, path", CASES, ids=[str(p.relative_to(SRC)) for _, p in CASES])
def test_a_module_imports_only_the_packages_below_its_own(package: str, path: Path) -> None:
    wrong = imported_packages(ast.parse(path.read_text())) - ALLOWED[package] - {package}
    assert not wrong, f"{path.relative_to(REPO)} imports {sorted(wrong)}: not below {package}"


def names_ground_truth(tree: ast.AST) -> list[str]:
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and "ground_truth/" in node.value:
            found.append(repr(node.value))
        elif isinstance(node, ast.Attribute) and node.attr.startswith("GROUND_TRUTH"):
            found.append(node.attr)
        elif isinstance(node, ast.ImportFrom):
            found += [a.name for a in node.names if a.name.startswith("GROUND_TRUTH")]
    return found


GROUND_TRUTH_CASES = [p for package in NO_GROUND_TRUTH for p in sources(package) if EVALUATION not in p.parents]


@pytest.mark.parametrize("path", GROUND_TRUTH_CASES, ids=[str(p.relative_to(SRC)) for p in GROUND_TRUTH_CASES])
def test_the_stacks_nodes_never_name_the_simulators_ground_truth(path: Path) -> None:
    assert not names_ground_truth(ast.parse(path.read_text())), f"{path.relative_to(REPO)} reads ground truth"


@pytest.mark.parametrize("package", sorted(ALLOWED))
def test_each_package_declares_the_workspace_packages_it_imports(package: str) -> None:
    manifest = ElementTree.parse(SRC / package / "package.xml").getroot()
    declared = {e.text for tag in ("depend", "exec_depend") for e in manifest.iter(tag)}
    used = set().union(*(imported_packages(ast.parse(p.read_text())) for p in sources(package))) - {package}
    assert used <= declared, f"{package}/package.xml lacks {sorted(used - declared)}"


def test_the_rule_catches_a_sideways_import(tmp_path: Path) -> None:
    """The check itself: perception importing control is found."""
    tree = ast.parse("from iauv_control.vehicle_control import quaternion_to_matrix\nimport numpy\n")
    assert imported_packages(tree) - ALLOWED["iauv_perception"] == {"iauv_control"}
    assert names_ground_truth(ast.parse("from iauv_common.contract import GROUND_TRUTH_ODOM"))
