"""The robot as the stack sees it: Pinocchio on the URDF received on `robot_description`. Pure.

Never imports the simulator: everything comes from the URDF string. Frames follow the contract
(docs/interfaces.md): arm_base is D-H frame <0>, arm_flange D-H frame <7>; the model's root is
base_link (the vehicle's pose comes from navigation, not from the model).
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from iauv_common.contract import (
    ARM_BASE,
    ARM_FLANGE,
    ARM_JOINTS,
    CAMERA_OPTICAL,
    FINGER_JOINTS,
    FINGERS,
    PALM,
    SENSOR_FRAMES,
    distal_frame,
    finger_base_frame,
    fingertip_frame,
)

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Buoyancy:
    """What the water holds up: the fluid's density and each body's displaced volume, read off the
    description's `<buoyancy>` element (docs/interfaces.md, "Robot description")."""

    fluid_density: float  # [kg/m^3]
    links: tuple[str, ...]
    volumes: Array  # displaced volume of each link [m^3]
    centres: Array  # N x 3 centre of buoyancy of each link in its link's frame [m]


@dataclass(frozen=True)
class FingerGeometry:
    """The planar two-phalanx finger (Table 5) and where it sits on the palm, read off the URDF."""

    proximal_length: float  # a8 [m]
    distal_length: float  # a9 [m]
    tip_angle: float  # rotation of the fingertip frame from the second phalanx about z [rad]
    hand_radius: float  # distance of the finger bases from the hand's axis [m]
    base_in_palm: list[pin.SE3]  # frame 7 of each finger in the palm frame


class RobotModel:
    """Kinematics and joint-space dynamics of the I-AUV from its URDF (fixed base at base_link)."""

    def __init__(self, urdf: str) -> None:
        self.model = pin.buildModelFromXML(urdf)
        self.data = self.model.createData()
        for name in ARM_JOINTS + FINGER_JOINTS:
            if not self.model.existJointName(name):
                raise ValueError(f"robot_description has no joint {name}")
        required = (ARM_BASE, ARM_FLANGE, PALM, CAMERA_OPTICAL, *SENSOR_FRAMES, *map(fingertip_frame, FINGERS))
        for frame in required:
            if not self.model.existFrame(frame):
                raise ValueError(f"robot_description has no frame {frame}")
        joints = ARM_JOINTS + FINGER_JOINTS
        self.q_index = {name: self.model.joints[self.model.getJointId(name)].idx_q for name in joints}
        self.v_index = {name: self.model.joints[self.model.getJointId(name)].idx_v for name in joints}
        self.arm_v = [self.v_index[n] for n in ARM_JOINTS]
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()
        self.effort_limit = self.model.effortLimit.copy()  # per velocity index [N m]
        self.arm_effort_limit = self.effort_limit[self.arm_v]
        self.finger_effort_limit = float(min(self.effort_limit[self.v_index[n]] for n in FINGER_JOINTS))
        self.fingertip_radius = fingertip_radius(urdf)
        self._fk_q: Array | None = None
        neutral = pin.neutral(self.model)
        self._forward(neutral)
        self.base_to_arm = self._world(ARM_BASE).copy()  # arm_base in base_link (fixed)
        self.flange_to_palm = self._world(ARM_FLANGE).actInv(self._world(PALM))
        self.sensor_positions = {frame: self._world(frame).translation.copy() for frame in SENSOR_FRAMES}
        self.fingers = self._finger_geometry()
        self.buoyancy = buoyancy_of(urdf)
        if self.buoyancy is not None:
            for link in self.buoyancy.links:
                if not self.model.existFrame(link):
                    raise ValueError(f"robot_description's <buoyancy> names a link it does not have: {link}")

    def _forward(self, q: Array) -> None:
        """Forward kinematics of every frame at q, skipped when q is the configuration of the last call."""
        if self._fk_q is not None and np.array_equal(self._fk_q, q):
            return
        pin.framesForwardKinematics(self.model, self.data, q)
        self._fk_q = np.array(q, dtype=float)

    def _world(self, frame: str) -> pin.SE3:
        return self.data.oMf[self.model.getFrameId(frame)]

    def _finger_geometry(self) -> FingerGeometry:
        model = self.model
        palm = self._world(PALM)
        bases = [palm.actInv(self._world(finger_base_frame(f))) for f in FINGERS]
        thumb = FINGERS[0]
        proximal = float(np.linalg.norm(model.jointPlacements[model.getJointId(f"{thumb}_joint_2")].translation))
        distal = float(np.linalg.norm(model.frames[model.getFrameId(distal_frame(thumb))].placement.translation))
        tip = model.frames[model.getFrameId(fingertip_frame(thumb))].placement.rotation
        return FingerGeometry(
            proximal_length=proximal,
            distal_length=distal,
            tip_angle=float(np.arctan2(tip[1, 0], tip[0, 0])),
            hand_radius=float(np.linalg.norm(bases[0].translation)),
            base_in_palm=bases,
        )

    # -- configuration ---------------------------------------------------------------------------
    def configuration(self, positions: dict[str, float]) -> Array:
        """The model's configuration from joint positions by name [rad] (others at zero)."""
        q = pin.neutral(self.model)
        for name, value in positions.items():
            index = self.q_index.get(name)
            if index is not None:
                q[index] = value
        return q

    def arm_positions(self, q: Array) -> Array:
        return np.array([q[self.q_index[n]] for n in ARM_JOINTS])

    def with_arm(self, q: Array, arm: Array) -> Array:
        q = q.copy()
        for name, value in zip(ARM_JOINTS, arm, strict=True):
            q[self.q_index[name]] = value
        return q

    # -- kinematics ------------------------------------------------------------------------------
    def placement(self, q: Array, frame: str) -> pin.SE3:
        """Placement of `frame` in arm_base."""
        self._forward(q)
        return self.base_to_arm.actInv(self._world(frame))

    def placement_in_base(self, q: Array, frame: str) -> pin.SE3:
        """Placement of `frame` in base_link."""
        self._forward(q)
        return self._world(frame).copy()

    def arm_jacobian(self, q: Array, frame: str = ARM_FLANGE) -> Array:
        """6x7 geometric Jacobian of `frame` w.r.t. the arm joints, [v; w] in arm_base axes at the
        frame's origin (eq 7)."""
        fid = self.model.getFrameId(frame)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        self._fk_q = np.array(q, dtype=float)
        jacobian = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)[:, self.arm_v]
        rotation = self.base_to_arm.rotation.T
        return np.vstack([rotation @ jacobian[:3], rotation @ jacobian[3:]])

    def manipulability(self, q: Array, frame: str = ARM_FLANGE) -> float:
        """sqrt(det(J J^T)) of the arm (Yoshikawa)."""
        jacobian = self.arm_jacobian(q, frame)
        return float(np.sqrt(max(np.linalg.det(jacobian @ jacobian.T), 0.0)))

    def payload_weight_in_water(self, q: Array, gravity: Array) -> Array:
        """The wrench [f; m] [N, N m] that the weight and the buoyancy of everything base_link carries
        (the arm, the hand, the fingers: every body a joint moves) exert on the vehicle, in base_link
        about its origin, at configuration q [rad] with gravity `gravity` in base_link [m/s^2]: the links'
        gravity terms g^i of eq 8 with their buoyancy, carried to the vehicle, which eq 34 (whose g(eta)
        is the vehicle's own) leaves to the integral action. Static: what the arm's motion adds, and
        an object in hand, are not in it."""
        if self.buoyancy is None:
            raise ValueError("robot_description has no <buoyancy> element: the payload's buoyancy is unknown")
        model, data = self.model, self.data
        pin.centerOfMass(model, data, q, True)  # the joints' placements with the subtrees' masses
        pin.updateFramePlacements(model, data)
        self._fk_q = np.array(q, dtype=float)
        force, moment = np.zeros(3), np.zeros(3)
        for joint in range(1, model.njoints):
            if model.parents[joint] == 0:  # the root of a moving subtree: its mass at its centre of mass
                weight = data.mass[joint] * gravity
                force += weight
                moment += np.cross(data.oMi[joint].act(data.com[joint]), weight)  # com[j]: in joint j's frame
        b = self.buoyancy
        for link, volume, centre in zip(b.links, b.volumes, b.centres, strict=True):
            frame = model.getFrameId(link)
            if model.frames[frame].parentJoint == 0:  # carried by no joint: the vehicle's own (in eq 34's g)
                continue
            lift = -b.fluid_density * volume * gravity
            force += lift
            moment += np.cross(data.oMf[frame].act(centre), lift)
        return np.concatenate([force, moment])

    # -- joint-space dynamics --------------------------------------------------------------------
    def mass_matrix(self, q: Array) -> Array:
        """M(q) of the robot on a fixed base [kg m^2] (eq 8, without the fluid)."""
        mass = pin.crba(self.model, self.data, q)
        return np.triu(mass) + np.triu(mass, 1).T

    def bias(self, q: Array, v: Array, gravity: Array) -> Array:
        """n(q, v) = C(q, v) v + g(q) with gravity `gravity` expressed in base_link [m/s^2]."""
        self.model.gravity.linear = gravity
        return pin.nonLinearEffects(self.model, self.data, q, v)


def fingertip_radius(urdf: str) -> float:
    """The radius of the fingertip sphere [m]: the collision sphere of the thumb's D-H frame 9."""
    for link in ElementTree.fromstring(urdf).findall("link"):  # the robot's links, not <buoyancy>'s
        if link.get("name") == distal_frame(FINGERS[0]):
            sphere = link.find("collision/geometry/sphere")
            if sphere is not None:
                return float(sphere.get("radius"))
    raise ValueError(f"robot_description has no collision sphere on {distal_frame(FINGERS[0])} (the fingertip)")


def buoyancy_of(urdf: str) -> Buoyancy | None:
    """The description's `<buoyancy>` element, or None when it has none (a description of contract
    version 1, or one from another simulator)."""
    element = ElementTree.fromstring(urdf).find("buoyancy")
    if element is None:
        return None
    links = element.findall("link")
    return Buoyancy(
        float(element.get("fluid_density")),
        tuple(link.get("name") for link in links),
        np.array([float(link.get("volume")) for link in links]),
        np.array([[float(v) for v in link.get("centre").split()] for link in links]).reshape(-1, 3),
    )
