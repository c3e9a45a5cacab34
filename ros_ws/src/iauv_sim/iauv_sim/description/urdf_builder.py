"""The URDF of the whole I-AUV, generated from the robot parameters (config/iauv.yaml, `robot`).

Vehicle (Table 1), 7-DOF arm from the D-H parameters of Table 2 with the links of Table 3, hand and
three two-phalanx fingers (Tables 4, 5, Figure 15), fingertip frames rotated 45 deg from the second
phalanx, the camera on the palm, and the sensor frames. Frame and joint names are those of the
simulator <-> stack contract (docs/interfaces.md).

Standard D-H (a, alpha, d, theta) maps to URDF as follows: URDF link arm_link_i is D-H frame i-1
rotated by theta_i about z_{i-1}; joint arm_joint_i sits at the origin of D-H frame i-1 with origin
Rot_z(offset_i) (Table 2's +pi/2 on theta_2), and D-H frame i = arm_link_i * Tz(d_i) Tx(a_i) Rx(alpha_i)
is where the next joint starts; arm_flange is D-H frame 7.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

ARM_JOINTS = [f"arm_joint_{k}" for k in range(1, 8)]
FINGERS = ["finger_1", "finger_2", "finger_3"]
FINGER_JOINTS = [f"{finger}_joint_{k}" for finger in FINGERS for k in (1, 2)]
ACTUATED_JOINTS = ARM_JOINTS + FINGER_JOINTS
FINGERTIP_FRAMES = [f"{finger}_tip" for finger in FINGERS]
DISTAL_FRAMES = [f"{finger}_distal" for finger in FINGERS]


def rotation_x(angle: float) -> NDArray[np.float64]:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_z(angle: float) -> NDArray[np.float64]:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def homogeneous(rotation: NDArray[np.float64], translation: NDArray[np.float64] | list[float]) -> NDArray[np.float64]:
    transform = np.eye(4)
    transform[:3, :3] = rotation
    transform[:3, 3] = translation
    return transform


def dh_transform(a: float, alpha: float, d: float, theta: float) -> NDArray[np.float64]:
    """Standard D-H transform T_i^{i-1} = Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha) (Table 2).

    Args:
        a: link length [m]; alpha: link twist [rad]; d: link offset [m]; theta: joint angle [rad].
    """
    rz = homogeneous(rotation_z(theta), [0.0, 0.0, 0.0])
    tz = homogeneous(np.eye(3), [0.0, 0.0, d])
    tx = homogeneous(np.eye(3), [a, 0.0, 0.0])
    rx = homogeneous(rotation_x(alpha), [0.0, 0.0, 0.0])
    return rz @ tz @ tx @ rx


def rpy_from_matrix(rotation: NDArray[np.float64]) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix."""
    pitch = math.atan2(-rotation[2, 0], math.hypot(rotation[0, 0], rotation[1, 0]))
    if abs(math.cos(pitch)) < 1e-12:
        roll = math.atan2(-rotation[1, 2], rotation[1, 1])
        yaw = 0.0
    else:
        roll = math.atan2(rotation[2, 1], rotation[2, 2])
        yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    return roll, pitch, yaw


def cylinder_inertia(mass: float, radius: float, length: float) -> tuple[float, float]:
    """(axial, transverse) inertia of a solid cylinder about its centre: m r^2/2, m (3 r^2 + L^2)/12."""
    return 0.5 * mass * radius**2, mass * (3.0 * radius**2 + length**2) / 12.0


@dataclass(frozen=True)
class HydroBody:
    """A body on which the simulator applies hydrodynamic and hydrostatic generalized forces (eq 9).

    `origin` is the homogeneous transform from the URDF link frame to the body's hydrodynamic frame
    (centre of the displaced volume, x along the body's major axis); `kind` selects its coefficients
    in the `hydrodynamics` parameters ('vehicle' uses the vehicle's own).
    """

    name: str
    link: str
    kind: str
    origin: NDArray[np.float64]
    volume: float  # displaced volume [m^3]


@dataclass
class RobotDescription:
    """The generated URDF and what the simulator needs beside it."""

    urdf: str
    hydro_bodies: list[HydroBody] = field(default_factory=list)
    fingertip_radius: float = 0.0


def _axis_x_to_z() -> NDArray[np.float64]:
    """Rotation whose x axis is the link's z axis (hydrodynamic frame of a cylinder along a link's z)."""
    return _rotation_y(-0.5 * math.pi)


class UrdfWriter:
    """Accumulates links and joints into a URDF document."""

    def __init__(self, name: str) -> None:
        self.root = ElementTree.Element("robot", name=name)

    @staticmethod
    def _origin(parent: ElementTree.Element, transform: NDArray[np.float64]) -> None:
        roll, pitch, yaw = rpy_from_matrix(transform[:3, :3])
        xyz = transform[:3, 3]
        ElementTree.SubElement(
            parent,
            "origin",
            xyz=" ".join(f"{v:.17g}" for v in xyz),
            rpy=f"{roll:.17g} {pitch:.17g} {yaw:.17g}",
        )

    def link(
        self,
        name: str,
        mass: float = 0.0,
        com: NDArray[np.float64] | None = None,
        inertia_diagonal: tuple[float, float, float] | None = None,
        visual: tuple[str, dict[str, str], NDArray[np.float64]] | None = None,
    ) -> None:
        element = ElementTree.SubElement(self.root, "link", name=name)
        if mass > 0.0:
            inertial = ElementTree.SubElement(element, "inertial")
            self._origin(inertial, com if com is not None else np.eye(4))
            ElementTree.SubElement(inertial, "mass", value=f"{mass:.17g}")
            ixx, iyy, izz = inertia_diagonal or (0.0, 0.0, 0.0)
            ElementTree.SubElement(
                inertial, "inertia", ixx=f"{ixx:.17g}", ixy="0", ixz="0", iyy=f"{iyy:.17g}", iyz="0", izz=f"{izz:.17g}"
            )
        if visual is not None:
            shape, attributes, origin = visual
            element_visual = ElementTree.SubElement(element, "visual")
            self._origin(element_visual, origin)
            geometry = ElementTree.SubElement(element_visual, "geometry")
            ElementTree.SubElement(geometry, shape, **attributes)

    def joint(
        self,
        name: str,
        kind: str,
        parent: str,
        child: str,
        origin: NDArray[np.float64],
        limit: tuple[float, float, float, float] | None = None,
        damping: float = 0.0,
    ) -> None:
        element = ElementTree.SubElement(self.root, "joint", name=name, type=kind)
        self._origin(element, origin)
        ElementTree.SubElement(element, "parent", link=parent)
        ElementTree.SubElement(element, "child", link=child)
        if kind == "revolute":
            ElementTree.SubElement(element, "axis", xyz="0 0 1")
            lower, upper, effort, velocity = limit or (-math.pi, math.pi, 0.0, 0.0)
            ElementTree.SubElement(
                element,
                "limit",
                lower=f"{lower:.17g}",
                upper=f"{upper:.17g}",
                effort=f"{effort:.17g}",
                velocity=f"{velocity:.17g}",
            )
            ElementTree.SubElement(element, "dynamics", damping=f"{damping:.17g}", friction="0")

    def fixed(self, name: str, parent: str, origin: NDArray[np.float64]) -> None:
        self.link(name)
        self.joint(f"{name}_joint", "fixed", parent, name, origin)

    def text(self) -> str:
        ElementTree.indent(self.root)
        return '<?xml version="1.0"?>\n' + ElementTree.tostring(self.root, encoding="unicode") + "\n"


def cylinder_visual(radius: float, length: float, origin: NDArray[np.float64]) -> tuple[str, dict[str, str], NDArray]:
    return "cylinder", {"radius": f"{radius:.17g}", "length": f"{length:.17g}"}, origin


def build_robot_description(robot: dict[str, Any], manipulator: bool = True) -> RobotDescription:
    """Generate the I-AUV's URDF from the `robot` parameters of config/iauv.yaml.

    Args:
        robot: the nested `robot` mapping (lengths [m], masses [kg], inertias [kg m^2], angles [rad]).
        manipulator: False gives the vehicle alone (no arm, no gripper), for tests of its hydrodynamics.
    """
    rho = float(robot["water_density"])
    vehicle, arm, gripper, sensors = robot["vehicle"], robot["arm"], robot["gripper"], robot["sensors"]
    writer = UrdfWriter("iauv")
    bodies: list[HydroBody] = []

    # Vehicle body at its CG (base_link), FLU.
    length, breadth, height = float(vehicle["length"]), float(vehicle["breadth"]), float(vehicle["height"])
    writer.link(
        "base_link",
        mass=float(vehicle["mass"]),
        inertia_diagonal=tuple(float(v) for v in vehicle["inertia"]),
        visual=("box", {"size": f"{length} {breadth} {height}"}, np.eye(4)),
    )
    vehicle_volume = float(vehicle["buoyancy_ratio"]) * float(vehicle["mass"]) / rho
    bodies.append(
        HydroBody(
            "vehicle", "base_link", "vehicle", homogeneous(np.eye(3), vehicle["centre_of_buoyancy"]), vehicle_volume
        )
    )
    writer.fixed("base_link_frd", "base_link", homogeneous(rotation_x(math.pi), [0.0, 0.0, 0.0]))
    for sensor in ("imu", "dvl", "pressure", "gps"):
        writer.fixed(f"{sensor}_link", "base_link", homogeneous(np.eye(3), sensors[f"{sensor}_position"]))

    if not manipulator:
        return RobotDescription(urdf=writer.text(), hydro_bodies=bodies, fingertip_radius=0.0)

    # Arm mount: D-H frame <0>.
    roll, pitch, yaw = (float(v) for v in arm["mount_rpy"])
    mount_rotation = rotation_z(yaw) @ _rotation_y(pitch) @ rotation_x(roll)
    writer.fixed("arm_base", "base_link", homogeneous(mount_rotation, arm["mount_position"]))

    dh_a = [float(v) for v in arm["dh_a"]]
    dh_alpha = [float(v) for v in arm["dh_alpha"]]
    dh_d = [float(v) for v in arm["dh_d"]]
    dh_offset = [float(v) for v in arm["dh_theta_offset"]]
    link_mass, link_radius = float(arm["link_mass"]), float(arm["link_radius"])
    link_axial, link_transverse, _ = (float(v) for v in arm["link_inertia"])
    housing_mass, housing_radius, housing_length = (
        float(arm["housing_mass"]),
        float(arm["housing_radius"]),
        float(arm["housing_length"]),
    )
    housing_axial, housing_transverse = cylinder_inertia(housing_mass, housing_radius, housing_length)
    tube_outer = float(arm["tube_outer_radius"])
    tube_inner = tube_outer - float(arm["tube_wall"])
    tube_length = dh_d[6]
    tube_mass = float(arm["tube_density"]) * math.pi * (tube_outer**2 - tube_inner**2) * tube_length
    tube_axial = 0.5 * tube_mass * (tube_outer**2 + tube_inner**2)
    tube_transverse = tube_mass * (3.0 * (tube_outer**2 + tube_inner**2) + tube_length**2) / 12.0
    along_z = _axis_x_to_z()

    parent = "arm_base"
    previous_fixed = np.eye(4)
    for index in range(7):
        number = index + 1
        link_name = f"arm_link_{number}"
        joint_origin = previous_fixed @ homogeneous(rotation_z(dh_offset[index]), [0.0, 0.0, 0.0])
        span = dh_d[index]
        centre = homogeneous(np.eye(3), [0.0, 0.0, 0.5 * span])
        if number in (3, 5):
            mass, inertia, kind = link_mass, (link_transverse, link_transverse, link_axial), "arm_link"
            volume = math.pi * link_radius**2 * abs(span)
            visual = cylinder_visual(link_radius, abs(span), centre)
        elif number == 7:
            mass, inertia, kind = tube_mass, (tube_transverse, tube_transverse, tube_axial), "tube"
            volume = math.pi * tube_outer**2 * tube_length
            visual = cylinder_visual(tube_outer, tube_length, centre)
        else:
            mass, inertia, kind = housing_mass, (housing_transverse, housing_transverse, housing_axial), "housing"
            volume = math.pi * housing_radius**2 * housing_length
            visual = cylinder_visual(housing_radius, housing_length, centre)
        writer.link(link_name, mass=mass, com=centre, inertia_diagonal=inertia, visual=visual)
        limit = float(arm["position_limit"][index])
        writer.joint(
            ARM_JOINTS[index],
            "revolute",
            parent,
            link_name,
            joint_origin,
            limit=(-limit, limit, float(arm["effort_limit"][index]), 2.0),
            damping=float(arm["joint_damping"]),
        )
        bodies.append(HydroBody(link_name, link_name, kind, centre @ homogeneous(along_z, [0, 0, 0]), volume))
        previous_fixed = dh_transform(dh_a[index], dh_alpha[index], dh_d[index], 0.0)
        parent = link_name
    writer.fixed("arm_flange", "arm_link_7", previous_fixed)

    # Hand: a cylinder along the flange's z axis; the palm at its far face.
    hand_radius, hand_length = float(gripper["hand_radius"]), float(gripper["hand_length"])
    hand_axial, hand_transverse, _ = (float(v) for v in gripper["hand_inertia"])
    hand_centre = homogeneous(np.eye(3), [0.0, 0.0, 0.5 * hand_length])
    writer.link(
        "hand",
        mass=float(gripper["hand_mass"]),
        com=hand_centre,
        inertia_diagonal=(hand_transverse, hand_transverse, hand_axial),
        visual=cylinder_visual(hand_radius, hand_length, hand_centre),
    )
    # The hand is tied to the flange (D-H frame 7) by a constant transform (section "Arm's reference
    # trajectory generation and control"): a bend of mount_angle about the flange's y axis.
    mount = homogeneous(_rotation_y(float(gripper["mount_angle"])), [0.0, 0.0, 0.0])
    writer.joint("hand_joint", "fixed", "arm_flange", "hand", mount)
    bodies.append(
        HydroBody(
            "hand",
            "hand",
            "hand",
            hand_centre @ homogeneous(along_z, [0, 0, 0]),
            math.pi * hand_radius**2 * hand_length,
        )
    )
    # Palm frame (Figure 15): x_d along the hand's axis outwards, z_d the thumb's joint axis, y_d = z_d x x_d.
    palm_rotation = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    writer.fixed("palm", "hand", homogeneous(palm_rotation, [0.0, 0.0, hand_length]))
    camera_rotation = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    writer.fixed("camera_optical", "palm", homogeneous(camera_rotation, [float(gripper["camera_offset"]), 0.0, 0.0]))

    # Fingers: frame 7 of finger k on the palm's rim at angle phi_k, x along the hand's axis, z the
    # joint axis (tangential), so that a positive theta opens the finger (Table 5, Figure 7).
    phalanx_length, phalanx_radius = float(gripper["phalanx_length"]), float(gripper["phalanx_radius"])
    phalanx_mass = float(gripper["phalanx_mass"])
    phalanx_axial, phalanx_transverse, _ = (float(v) for v in gripper["phalanx_inertia"])
    phalanx_centre = homogeneous(np.eye(3), [0.5 * phalanx_length, 0.0, 0.0])
    phalanx_volume = math.pi * phalanx_radius**2 * phalanx_length
    along_x_visual = homogeneous(_rotation_y(0.5 * math.pi), [0, 0, 0])  # URDF cylinders lie along z
    finger_limits = [float(v) for v in gripper["position_limit"]]
    for finger, angle in zip(FINGERS, gripper["finger_angles"], strict=True):
        angle = float(angle)
        base = f"{finger}_base"
        writer.fixed(
            base,
            "palm",
            homogeneous(rotation_x(angle), [0.0, hand_radius * math.cos(angle), hand_radius * math.sin(angle)]),
        )
        parent, origin = base, np.eye(4)
        for phalanx in (1, 2):
            link_name = f"{finger}_link_{phalanx}"
            writer.link(
                link_name,
                mass=phalanx_mass,
                com=phalanx_centre,
                inertia_diagonal=(phalanx_axial, phalanx_transverse, phalanx_transverse),
                visual=cylinder_visual(phalanx_radius, phalanx_length, phalanx_centre @ along_x_visual),
            )
            limit = finger_limits[phalanx - 1]
            writer.joint(
                f"{finger}_joint_{phalanx}",
                "revolute",
                parent,
                link_name,
                origin,
                limit=(-limit, limit, float(gripper["effort_limit"]), 6.0),
                damping=float(gripper["joint_damping"]),
            )
            bodies.append(HydroBody(link_name, link_name, "phalanx", phalanx_centre, phalanx_volume))
            parent, origin = link_name, homogeneous(np.eye(3), [phalanx_length, 0.0, 0.0])
        writer.fixed(f"{finger}_distal", parent, origin)
        writer.fixed(
            f"{finger}_tip",
            f"{finger}_distal",
            homogeneous(rotation_z(float(gripper["fingertip_frame_angle"])), [0.0, 0.0, 0.0]),
        )
    return RobotDescription(
        urdf=writer.text(), hydro_bodies=bodies, fingertip_radius=float(gripper["fingertip_radius"])
    )


def _rotation_y(angle: float) -> NDArray[np.float64]:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
