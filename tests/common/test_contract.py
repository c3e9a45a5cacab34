"""The contract's names (iauv_common.contract) against the message definitions and the robot the
simulator describes: one home for each name, tested equal to its copies."""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree

from iauv_common import contract
from iauv_common.contract import ENDED_PHASES, Phase

from iauv_msgs.msg import MissionPhase
from iauv_sim.description.urdf_builder import build_robot_description
from tests.support import configuration


def test_the_phase_enum_is_the_mission_phase_message() -> None:
    constants = {
        name: getattr(MissionPhase, name) for name in dir(MissionPhase) if name.isupper() and name != "SLOT_TYPES"
    }
    assert constants == {phase.name: phase.value for phase in Phase}
    assert set(ENDED_PHASES) == {Phase.COMPLETED, Phase.ABORTED}


def robot_description() -> str:
    return build_robot_description(configuration.robot()).urdf


def test_the_joint_and_frame_names_are_those_of_the_robots_description() -> None:
    tree = ElementTree.fromstring(robot_description())
    movable = [j.get("name") for j in tree.iter("joint") if j.get("type") != "fixed"]
    assert sorted(movable) == sorted(contract.ACTUATED_JOINTS)
    links = {link.get("name") for link in tree.findall("link")}
    for frame in (
        contract.BASE_LINK,
        contract.ARM_BASE,
        contract.ARM_FLANGE,
        contract.HAND,
        contract.PALM,
        contract.CAMERA_OPTICAL,
        *contract.SENSOR_FRAMES,
        *contract.FINGERTIP_FRAMES,
        *contract.DISTAL_FRAMES,
        *(contract.finger_base_frame(f) for f in contract.FINGERS),
    ):
        assert frame in links, frame


def test_topic_names_are_relative_except_the_global_ones() -> None:
    names = [v for k, v in vars(contract).items() if k.isupper() and isinstance(v, str) and "/" in v]
    assert {n for n in names if n.startswith("/")} == {
        contract.NAMESPACE,
        contract.CLOCK,
        contract.TF,
        contract.TF_STATIC,
    }
    assert tuple(f"gripper/{f}/wrench" for f in contract.FINGERS) == contract.WRENCH_TOPICS
