"""The documents keep in step with the code, and the stack keeps to its side of the contract."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from iauv_sim.parameters import flatten, load_config
from iauv_tools.environment import REPO

INTERFACES = (REPO / "docs" / "interfaces.md").read_text()
STACK = [REPO / "ros_ws/src/iauv_perception", REPO / "ros_ws/src/iauv_control", REPO / "scripts/iauv_tools/mission"]
PUBLISHED = re.compile(r"create_publisher\(\s*\w+,\s*f?\"([^\"]+)\"")


def documented(name: str) -> bool:
    return f"`{name}`" in INTERFACES or f"`{name}," in INTERFACES or f", `{name}`" in INTERFACES


@pytest.mark.parametrize("name", sorted(flatten(load_config("scenario"))))
def test_every_simulator_parameter_is_documented(name: str) -> None:
    assert documented(name), f"docs/interfaces.md does not describe the simulator parameter {name}"


def test_the_robot_and_object_parameter_groups_are_documented() -> None:
    assert documented("robot.*") and documented("object.*")


def published_topics() -> set[str]:
    topics = set()
    for root in [REPO / "ros_ws/src/iauv_sim", *STACK]:
        for path in root.rglob("*.py"):
            for topic in PUBLISHED.findall(path.read_text()):
                topics.add(topic.replace("{finger}", "finger_N"))
    return topics


def test_every_topic_our_nodes_publish_is_documented() -> None:
    missing = sorted(t for t in published_topics() if not documented(t))
    assert not missing, f"not in docs/interfaces.md: {missing}"
    assert "navigation/odom_local" in published_topics()


def python_files() -> list[Path]:
    return [p for root in STACK for p in root.rglob("*.py") if "build" not in p.parts]


@pytest.mark.parametrize("path", python_files(), ids=lambda p: str(p.relative_to(REPO)))
def test_perception_control_and_orchestrator_never_touch_the_simulator_or_its_ground_truth(path: Path) -> None:
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            assert not any(a.name.split(".")[0] == "iauv_sim" for a in node.names), f"{path} imports iauv_sim"
        if isinstance(node, ast.ImportFrom):
            assert (node.module or "").split(".")[0] != "iauv_sim", f"{path} imports from iauv_sim"
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            assert "ground_truth/" not in node.value, f"{path} names a ground-truth topic: {node.value!r}"
