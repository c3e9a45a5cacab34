"""The documents keep in step with the code: every name of the contract is documented in
docs/interfaces.md, every node names its topics through iauv_common.contract, docs/parameters.md
is what `scripts/iauv docs` generates from the schemas, and every relative link of the documents and
of the shipped campaign reports leads to a file of the repository."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest
from iauv_common import contract

from iauv_tools.environment import REPO
from iauv_tools.parameter_docs import render

INTERFACES = (REPO / "docs" / "interfaces.md").read_text()
SOURCES = [REPO / "ros_ws" / "src", REPO / "scripts" / "iauv_tools"]
CONTRACT_NAMES = sorted(
    value for name, value in vars(contract).items() if name.isupper() and isinstance(value, str) and name != "NAMESPACE"
)


def documented(name: str) -> bool:
    return f"`{name}`" in INTERFACES or f"`{name}," in INTERFACES or f", `{name}`" in INTERFACES


@pytest.mark.parametrize("name", CONTRACT_NAMES)
def test_every_topic_and_frame_name_of_the_contract_is_documented(name: str) -> None:
    assert documented(name), f"docs/interfaces.md does not describe {name!r} (iauv_common.contract)"


def test_the_per_finger_names_are_documented() -> None:
    for name in ("gripper/finger_N/wrench", "finger_N_tip", "finger_N_distal", "finger_N_base"):
        assert documented(name), name
    assert contract.wrench_topic("finger_2") == "gripper/finger_2/wrench"
    assert contract.fingertip_frame("finger_3") == "finger_3_tip"


def test_the_document_states_the_contract_version_the_code_speaks() -> None:
    assert f"version {contract.CONTRACT_VERSION}" in INTERFACES.splitlines()[0].lower() or (
        f"contract version {contract.CONTRACT_VERSION}" in INTERFACES.lower()
    )


def python_files() -> list[Path]:
    return [p for root in SOURCES for p in root.rglob("*.py") if not {"build", "install", "log"} & set(p.parts)]


@pytest.mark.parametrize("path", python_files(), ids=lambda p: str(p.relative_to(REPO)))
def test_nodes_name_their_topics_through_the_contract_module(path: Path) -> None:
    for node in ast.walk(ast.parse(path.read_text())):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr in ("create_publisher", "create_subscription")
            and len(node.args) >= 2
        ):
            topic = node.args[1]
            literal = isinstance(topic, ast.Constant) or (
                isinstance(topic, ast.JoinedStr) and "contract." not in ast.unparse(topic)
            )
            assert not literal, (
                f"{path.relative_to(REPO)}:{node.lineno} names a topic as a literal; use iauv_common.contract"
            )


def test_the_parameter_reference_is_generated_from_the_schemas() -> None:
    committed = (REPO / "docs" / "parameters.md").read_text()
    assert committed == render(), "docs/parameters.md is stale: run scripts/iauv docs"
    assert "| `phases.grip_fraction` | 0.6 |" in committed


DOCUMENTS = [
    REPO / "README.md",
    *sorted((REPO / "docs").glob("*.md")),
    *sorted((REPO / "campaigns" / "reports").glob("*/report.html")),
]
LINK = re.compile(r"\]\(([^)\s]+)\)|(?:href|src)=\"([^\"]+)\"")


def relative_links(text: str) -> list[str]:
    """The link targets of markdown and HTML that name a file (not a URL, not an anchor, not data)."""
    targets = [markdown or attribute for markdown, attribute in LINK.findall(text)]
    return [t for t in targets if not re.match(r"^[a-z]+:", t) and not t.startswith("#")]


def test_a_link_finder_that_finds_links() -> None:
    text = '[a](docs/x.md) [b](https://x.org) <a href="runs/0001">1</a> <img src="data:image/png;base64,AA">'
    assert relative_links(text) == ["docs/x.md", "runs/0001"]


@pytest.mark.parametrize("document", DOCUMENTS, ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_leads_to_a_file_of_the_repository(document: Path) -> None:
    """A published campaign report names its runs without links: their folders stay where the
    campaign ran (scripts/iauv campaign-report --publish)."""
    dead = [t for t in relative_links(document.read_text()) if not (document.parent / t.split("#")[0]).exists()]
    assert not dead, f"{document.relative_to(REPO)} links to what the repository does not hold: {dead}"
