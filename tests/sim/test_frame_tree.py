"""The robot's frame tree for /tf (iauv_sim.frame_tree): one edge per URDF joint, a tree, and joint
transforms that agree with the URDF's own joint origins and axes at any configuration."""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.contract import ACTUATED_JOINTS, BASE_LINK

from iauv_sim.frame_tree import edge_transforms, joint_edges, links_of
from tests.support.physics import at_rest, make_model


def urdf_joint_motion(joint: ElementTree.Element, angle: float) -> np.ndarray:
    """origin(xyz, rpy) @ rotation(axis, angle): what robot_state_publisher computes for a joint."""
    origin = joint.find("origin")
    xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
    axis_element = joint.find("axis")
    axis = np.zeros(3) if axis_element is None else np.array([float(v) for v in axis_element.get("xyz").split()])
    transform = np.eye(4)
    transform[:3, :3] = pin.rpy.rpyToMatrix(*rpy) @ pin.exp3(axis * angle)
    transform[:3, 3] = xyz
    return transform


def test_every_link_but_the_root_has_one_parent_and_the_actuated_joints_are_the_moving_edges() -> None:
    model = make_model()
    edges = joint_edges(model.description.urdf)
    links = links_of(edges)
    assert links[0] == BASE_LINK
    assert sorted(e.child for e in edges) == sorted(links[1:])
    root = ElementTree.fromstring(model.description.urdf)
    moving = [j.get("name") for j in root.iter("joint") if j.get("type") != "fixed"]
    assert sorted(moving) == sorted(ACTUATED_JOINTS)
    assert sum(not e.fixed for e in edges) == len(ACTUATED_JOINTS)


def test_a_urdf_link_with_two_parents_is_refused() -> None:
    urdf = """<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
      <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"""
    with pytest.raises(ValueError, match="two parent"):
        joint_edges(urdf)


def test_joint_transforms_are_the_urdf_origin_times_the_joint_rotation_and_compose_to_the_placements() -> None:
    model = make_model()
    rng = np.random.default_rng(4)
    vehicle = at_rest(np.array([1.0, -2.0, -3.0]))
    vehicle.orientation[:] = pin.Quaternion(pin.exp3(rng.normal(size=3) * 0.3)).coeffs()
    angles = rng.uniform(-0.8, 0.8, size=len(model.joint_names))
    model.set_state(vehicle, angles)
    edges = joint_edges(model.description.urdf)
    links = links_of(edges)
    placements = dict(zip(links, model.core.frame_placements(list(links)), strict=True))
    transforms = edge_transforms(edges, placements)
    joints = {j.find("child").get("link"): j for j in ElementTree.fromstring(model.description.urdf).iter("joint")}
    angle_of = dict(zip(model.joint_names, angles, strict=True))
    for edge, transform in zip(edges, transforms, strict=True):
        joint = joints[edge.child]
        expected = urdf_joint_motion(joint, 0.0 if edge.fixed else angle_of[joint.get("name")])
        np.testing.assert_allclose(transform, expected, atol=1e-9, err_msg=joint.get("name"))
        np.testing.assert_allclose(placements[edge.parent] @ transform, placements[edge.child], atol=1e-9)
