"""The robot as the controllers see it: Pinocchio on the URDF received on `robot_description`.

Never imports the simulator: everything comes from the URDF string and the controllers' parameters.
Frames follow the contract (docs/interfaces.md): arm_base is D-H frame <0>, arm_flange D-H frame <7>.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Array = NDArray[np.float64]
ARM_JOINTS = [f"arm_joint_{k}" for k in range(1, 8)]
FINGERS = ["finger_1", "finger_2", "finger_3"]
FINGER_JOINTS = [f"{finger}_joint_{k}" for finger in FINGERS for k in (1, 2)]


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
        for frame in ("arm_base", "arm_flange", "palm", "camera_optical", *[f"{f}_tip" for f in FINGERS]):
            if not self.model.existFrame(frame):
                raise ValueError(f"robot_description has no frame {frame}")
        self.q_index = {
            name: self.model.joints[self.model.getJointId(name)].idx_q for name in ARM_JOINTS + FINGER_JOINTS
        }
        self.v_index = {
            name: self.model.joints[self.model.getJointId(name)].idx_v for name in ARM_JOINTS + FINGER_JOINTS
        }
        self.arm_v = [self.v_index[n] for n in ARM_JOINTS]
        self.frames = {
            name: self.model.getFrameId(name) for name in ("arm_base", "arm_flange", "palm", "camera_optical")
        }
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()
        self.effort_limit = self.model.effortLimit.copy()
        self.fingers = self._finger_geometry()
        pin.framesForwardKinematics(self.model, self.data, pin.neutral(self.model))
        self.base_to_arm = self.data.oMf[self.frames["arm_base"]].copy()  # arm_base in base_link (fixed)
        self.flange_to_palm = self.data.oMf[self.frames["arm_flange"]].actInv(self.data.oMf[self.frames["palm"]])

    def _finger_geometry(self) -> FingerGeometry:
        model, data = self.model, self.data
        q = pin.neutral(model)
        pin.framesForwardKinematics(model, data, q)
        palm = data.oMf[model.getFrameId("palm")]
        bases = [palm.actInv(data.oMf[model.getFrameId(f"{f}_base")]) for f in FINGERS]
        proximal = float(np.linalg.norm(model.jointPlacements[model.getJointId("finger_1_joint_2")].translation))
        distal_frame = model.frames[model.getFrameId("finger_1_distal")]
        distal = float(np.linalg.norm(distal_frame.placement.translation))
        tip = model.frames[model.getFrameId("finger_1_tip")].placement.rotation
        return FingerGeometry(
            proximal_length=proximal,
            distal_length=distal,
            tip_angle=float(np.arctan2(tip[1, 0], tip[0, 0])),
            hand_radius=float(np.linalg.norm(bases[0].translation)),
            base_in_palm=bases,
        )

    # -- configuration ---------------------------------------------------------------------------
    def configuration(self, positions: dict[str, float]) -> Array:
        q = pin.neutral(self.model)
        for name, value in positions.items():
            if name in self.q_index:
                q[self.q_index[name]] = value
        return q

    def arm_positions(self, q: Array) -> Array:
        return np.array([q[self.q_index[n]] for n in ARM_JOINTS])

    def with_arm(self, q: Array, arm: Array) -> Array:
        q = q.copy()
        for name, value in zip(ARM_JOINTS, arm, strict=True):
            q[self.q_index[name]] = value
        return q

    # -- kinematics in arm_base ------------------------------------------------------------------
    def placement(self, q: Array, frame: str) -> pin.SE3:
        """Placement of `frame` in arm_base."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.base_to_arm.actInv(self.data.oMf[self.model.getFrameId(frame)])

    def placement_in_base(self, q: Array, frame: str) -> pin.SE3:
        """Placement of `frame` in base_link."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.model.getFrameId(frame)].copy()

    def arm_jacobian(self, q: Array, frame: str = "arm_flange") -> Array:
        """6x7 geometric Jacobian of `frame` w.r.t. the arm joints, [v; w] in arm_base axes at the
        frame's origin (eq 7)."""
        fid = self.model.getFrameId(frame)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        jacobian = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)[:, self.arm_v]
        rotation = self.base_to_arm.rotation.T
        return np.vstack([rotation @ jacobian[:3], rotation @ jacobian[3:]])

    def manipulability(self, q: Array, frame: str = "arm_flange") -> float:
        """sqrt(det(J J^T)) of the arm (Yoshikawa)."""
        jacobian = self.arm_jacobian(q, frame)
        return float(np.sqrt(max(np.linalg.det(jacobian @ jacobian.T), 0.0)))

    # -- joint-space dynamics --------------------------------------------------------------------
    def mass_matrix(self, q: Array) -> Array:
        mass = pin.crba(self.model, self.data, q)
        return np.triu(mass) + np.triu(mass, 1).T

    def bias(self, q: Array, v: Array, gravity: Array) -> Array:
        """n(q, v) = C(q, v) v + g(q) with gravity `gravity` expressed in base_link [m/s^2]."""
        self.model.gravity.linear = gravity
        return pin.nonLinearEffects(self.model, self.data, q, v)
