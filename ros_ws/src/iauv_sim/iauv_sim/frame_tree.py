"""The robot's frames as tf sees them: one transform per URDF joint, parent link → child link, as
robot_state_publisher derives them from the URDF and joint_states. Pure.

The transforms come from the simulator's own world placements of the links (Pinocchio's forward
kinematics in the compiled core), so the tree composes exactly to the simulated robot: the parent's
placement times the joint transform is the child's placement. Fixed joints never change and go once
on `/tf_static`; the others go on `/tf` (docs/interfaces.md, "Simulator outputs").
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class JointEdge:
    """A URDF joint as an edge of the frame tree."""

    parent: str  # parent link
    child: str  # child link
    fixed: bool


def joint_edges(urdf: str) -> tuple[JointEdge, ...]:
    """Every joint of the URDF, in document order (parents come first in ours, as urdf_builder writes them)."""
    root = ElementTree.fromstring(urdf)
    edges = []
    for joint in root.iter("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            raise ValueError(f"URDF joint {joint.get('name')!r} lacks a parent or a child link")
        edges.append(JointEdge(parent.attrib["link"], child.attrib["link"], joint.get("type") == "fixed"))
    children = [e.child for e in edges]
    if len(set(children)) != len(children):
        raise ValueError("a URDF link has two parent joints: not a tree")
    return tuple(edges)


def links_of(edges: tuple[JointEdge, ...]) -> tuple[str, ...]:
    """Every link the edges name, each once, parents before children."""
    seen: dict[str, None] = {}
    for edge in edges:
        seen.setdefault(edge.parent)
        seen.setdefault(edge.child)
    return tuple(seen)


def edge_transforms(edges: tuple[JointEdge, ...], placements: dict[str, Array]) -> list[Array]:
    """The 4x4 transform of each edge, the child's pose in its parent: inv(world_T_parent) @ world_T_child.

    placements: the 4x4 world placement of each link [m].
    """
    return [(pin.SE3(placements[edge.parent]).actInv(pin.SE3(placements[edge.child]))).homogeneous for edge in edges]
