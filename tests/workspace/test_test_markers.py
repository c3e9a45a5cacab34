"""Every test module that starts processes or ROS nodes carries the `process` marker, so that
`scripts/iauv test -m "not process"` is a fast inner loop of pure tests (DEVELOPERS.md)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from iauv_tools.environment import REPO

STARTS_PROCESSES = {"subprocess", "rclpy", "tests.support.ros_harness", "tests.support.stack_harness"}
PROCESS_FIXTURES = {"missions", "mission"}


def modules() -> list[Path]:
    return sorted((REPO / "tests").rglob("test_*.py"))


def starts_processes(tree: ast.Module) -> bool:
    for node in ast.walk(tree):
        if isinstance(node, ast.Import) and any(a.name.split(".")[0] in STARTS_PROCESSES for a in node.names):
            return True
        if (
            isinstance(node, ast.ImportFrom)
            and node.module
            and (node.module in STARTS_PROCESSES or node.module.split(".")[0] in STARTS_PROCESSES)
        ):
            return True
        if (
            isinstance(node, ast.FunctionDef)
            and node.name.startswith("test")
            and {a.arg for a in node.args.args} & PROCESS_FIXTURES
        ):
            return True
    return False


def marked_process(tree: ast.Module) -> bool:
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "pytestmark" for t in node.targets):
            return "pytest.mark.process" in ast.unparse(node.value)
    return False


@pytest.mark.parametrize("path", modules(), ids=lambda p: str(p.relative_to(REPO)))
def test_a_module_that_starts_processes_is_marked_process(path: Path) -> None:
    tree = ast.parse(path.read_text())
    if starts_processes(tree):
        assert marked_process(tree), f"{path.relative_to(REPO)} starts processes: add pytestmark = pytest.mark.process"


def test_the_check_recognises_a_process_module() -> None:
    assert starts_processes(ast.parse("import subprocess\n"))
    assert starts_processes(ast.parse("def test_a(missions):\n    pass\n"))
    assert not starts_processes(ast.parse("import numpy\n"))
    assert marked_process(ast.parse("import pytest\npytestmark = [pytest.mark.process, pytest.mark.e2e]\n"))
