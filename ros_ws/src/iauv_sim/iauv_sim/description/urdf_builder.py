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

import numpy as np
from iauv_common import contract
from iauv_common.contract import ARM_JOINTS, FINGERS
from iauv_common.geometry import homogeneous, roll_pitch_yaw, rotation_about
from numpy.typing import NDArray

from iauv_sim.config import Robot


def rotation_x(angle: float) -> NDArray[np.float64]:
    return rotation_about("x", angle)


def rotation_y(angle: float) -> NDArray[np.float64]:
    return rotation_about("y", angle)


def rotation_z(angle: float) -> NDArray[np.float64]:
    return rotation_about("z", angle)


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


def axis_x_along(direction: NDArray[np.float64]) -> NDArray[np.float64]:
    """A rotation whose x axis is the unit vector along `direction` (y and z completing it)."""
    x = direction / np.linalg.norm(direction)
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    y = np.cross(helper, x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


def _axis_x_to_z() -> NDArray[np.float64]:
    """Rotation whose x axis is the link's z axis (hydrodynamic frame of a cylinder along a link's z)."""
    return rotation_y(-0.5 * math.pi)


Shape = tuple[str, dict[str, str], NDArray[np.float64]]  # URDF geometry element, attributes, origin


def cylinder(radius: float, length: float, origin: NDArray[np.float64]) -> Shape:
    return "cylinder", {"radius": f"{radius:.17g}", "length": f"{length:.17g}"}, origin


def sphere(radius: float, origin: NDArray[np.float64]) -> Shape:
    return "sphere", {"radius": f"{radius:.17g}"}, origin


def box(size: tuple[float, float, float], origin: NDArray[np.float64]) -> Shape:
    return "box", {"size": " ".join(f"{v:.17g}" for v in size)}, origin


class UrdfWriter:
    """Accumulates links and joints into a URDF document."""

    def __init__(self, name: str) -> None:
        self.root = ElementTree.Element("robot", name=name)

    @staticmethod
    def _origin(parent: ElementTree.Element, transform: NDArray[np.float64]) -> None:
        roll, pitch, yaw = roll_pitch_yaw(transform[:3, :3])
        xyz = transform[:3, 3]
        ElementTree.SubElement(
            parent,
            "origin",
            xyz=" ".join(f"{v:.17g}" for v in xyz),
            rpy=f"{roll:.17g} {pitch:.17g} {yaw:.17g}",
        )

    def _geometry(self, link: ElementTree.Element, kind: str, shape: Shape) -> None:
        name, attributes, origin = shape
        element = ElementTree.SubElement(link, kind)
        self._origin(element, origin)
        ElementTree.SubElement(ElementTree.SubElement(element, "geometry"), name, **attributes)

    def link(
        self,
        name: str,
        mass: float = 0.0,
        com: NDArray[np.float64] | None = None,
        inertia_diagonal: tuple[float, float, float] | None = None,
        shapes: list[Shape] = (),
    ) -> None:
        """A link; each shape is both its visual and its collision geometry."""
        element = ElementTree.SubElement(self.root, "link", name=name)
        if mass > 0.0:
            inertial = ElementTree.SubElement(element, "inertial")
            self._origin(inertial, com if com is not None else np.eye(4))
            ElementTree.SubElement(inertial, "mass", value=f"{mass:.17g}")
            ixx, iyy, izz = inertia_diagonal or (0.0, 0.0, 0.0)
            ElementTree.SubElement(
                inertial, "inertia", ixx=f"{ixx:.17g}", ixy="0", ixz="0", iyy=f"{iyy:.17g}", iyz="0", izz=f"{izz:.17g}"
            )
        for shape in shapes:
            self._geometry(element, "visual", shape)
            self._geometry(element, "collision", shape)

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
        """A joint; revolute ones turn about their z axis with limit = (lower, upper, effort, velocity)."""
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

    def fixed(self, name: str, parent: str, origin: NDArray[np.float64], shapes: list[Shape] = ()) -> None:
        self.link(name, shapes=shapes)
        self.joint(f"{name}_joint", "fixed", parent, name, origin)

    def buoyancy(self, fluid_density: float, bodies: list[HydroBody]) -> None:
        """The `<buoyancy>` element of the contract (docs/interfaces.md, "Robot description"): the fluid's
        density [kg/m^3] and, per body, its displaced volume [m^3] and centre of buoyancy in its link's
        frame [m]. URDF has no element for either; parsers ignore unknown elements."""
        element = ElementTree.SubElement(self.root, "buoyancy", fluid_density=f"{fluid_density:.17g}")
        for body in bodies:
            ElementTree.SubElement(
                element,
                "link",
                name=body.link,
                volume=f"{body.volume:.17g}",
                centre=" ".join(f"{v:.17g}" for v in body.origin[:3, 3]),
            )

    def text(self) -> str:
        ElementTree.indent(self.root)
        return '<?xml version="1.0"?>\n' + ElementTree.tostring(self.root, encoding="unicode") + "\n"


def build_robot_description(robot: Robot, manipulator: bool = True) -> RobotDescription:
    """Generate the I-AUV's URDF from the `robot` parameters of config/iauv.yaml.

    Every body has its visual and collision geometry (box, cylinders, the fingertip spheres) and its
    inertia; revolute joints carry their position, effort and velocity limits and viscous damping. The
    reflected rotor inertia of the drives (URDF has no element for it) and the hydrodynamic
    coefficients are in the same parameters and in docs/model.md.

    Args:
        robot: the robot parameters (lengths [m], masses [kg], inertias [kg m^2], angles [rad]).
        manipulator: False gives the vehicle alone (no arm, no gripper), for tests of its hydrodynamics.
    """
    rho = robot.water_density
    vehicle, arm, gripper, sensors = robot.vehicle, robot.arm, robot.gripper, robot.sensors
    writer = UrdfWriter("iauv")
    bodies: list[HydroBody] = []

    # Vehicle body at its CG (base_link), FLU.
    writer.link(
        contract.BASE_LINK,
        mass=vehicle.mass,
        inertia_diagonal=tuple(vehicle.inertia),
        shapes=[box((vehicle.length, vehicle.breadth, vehicle.height), np.eye(4))],
    )
    vehicle_volume = vehicle.buoyancy_ratio * vehicle.mass / rho
    bodies.append(
        HydroBody(
            "vehicle",
            contract.BASE_LINK,
            "vehicle",
            homogeneous(np.eye(3), vehicle.centre_of_buoyancy),
            vehicle_volume,
        )
    )
    writer.fixed(contract.BASE_LINK_FRD, contract.BASE_LINK, homogeneous(rotation_x(math.pi), [0.0, 0.0, 0.0]))
    mounts = {
        contract.IMU_FRAME: sensors.imu_position,
        contract.DVL_FRAME: sensors.dvl_position,
        contract.PRESSURE_FRAME: sensors.pressure_position,
        contract.GPS_FRAME: sensors.gps_position,
    }
    for frame, position in mounts.items():
        writer.fixed(frame, contract.BASE_LINK, homogeneous(np.eye(3), position))
    # One frame per thruster, in the order of the thrust commands, x along its thrust direction.
    thrusters = robot.thrusters
    for k in range(len(thrusters.positions) // 3):
        direction = np.asarray(thrusters.directions[3 * k : 3 * k + 3], dtype=float)
        writer.fixed(
            contract.thruster_frame(k),
            contract.BASE_LINK,
            homogeneous(axis_x_along(direction), thrusters.positions[3 * k : 3 * k + 3]),
        )

    if not manipulator:
        writer.buoyancy(rho, bodies)
        return RobotDescription(urdf=writer.text(), hydro_bodies=bodies, fingertip_radius=0.0)

    # Arm mount: D-H frame <0>.
    roll, pitch, yaw = arm.mount_rpy
    mount_rotation = rotation_z(yaw) @ rotation_y(pitch) @ rotation_x(roll)
    writer.fixed(contract.ARM_BASE, contract.BASE_LINK, homogeneous(mount_rotation, arm.mount_position))

    link_axial, link_transverse, _ = arm.link_inertia
    housing_axial, housing_transverse = cylinder_inertia(arm.housing_mass, arm.housing_radius, arm.housing_length)
    tube_outer = arm.tube_outer_radius
    tube_inner = tube_outer - arm.tube_wall
    tube_length = arm.dh_d[6]
    tube_mass = arm.tube_density * math.pi * (tube_outer**2 - tube_inner**2) * tube_length
    tube_axial = 0.5 * tube_mass * (tube_outer**2 + tube_inner**2)
    tube_transverse = tube_mass * (3.0 * (tube_outer**2 + tube_inner**2) + tube_length**2) / 12.0
    along_z = _axis_x_to_z()

    parent = contract.ARM_BASE
    previous_fixed = np.eye(4)
    for index in range(7):
        number = index + 1
        link_name = f"arm_link_{number}"
        joint_origin = previous_fixed @ homogeneous(rotation_z(arm.dh_theta_offset[index]), [0.0, 0.0, 0.0])
        span = arm.dh_d[index]
        centre = homogeneous(np.eye(3), [0.0, 0.0, 0.5 * span])
        if number in (3, 5):
            mass, inertia, kind = arm.link_mass, (link_transverse, link_transverse, link_axial), "arm_link"
            volume = math.pi * arm.link_radius**2 * abs(span)
            shape = cylinder(arm.link_radius, abs(span), centre)
        elif number == 7:
            mass, inertia, kind = tube_mass, (tube_transverse, tube_transverse, tube_axial), "tube"
            volume = math.pi * tube_outer**2 * tube_length
            shape = cylinder(tube_outer, tube_length, centre)
        else:
            mass, inertia, kind = arm.housing_mass, (housing_transverse, housing_transverse, housing_axial), "housing"
            volume = math.pi * arm.housing_radius**2 * arm.housing_length
            shape = cylinder(arm.housing_radius, arm.housing_length, centre)
        writer.link(link_name, mass=mass, com=centre, inertia_diagonal=inertia, shapes=[shape])
        limit = arm.position_limit[index]
        writer.joint(
            ARM_JOINTS[index],
            "revolute",
            parent,
            link_name,
            joint_origin,
            limit=(-limit, limit, arm.effort_limit[index], arm.velocity_limit[index]),
            damping=arm.joint_damping,
        )
        bodies.append(HydroBody(link_name, link_name, kind, centre @ homogeneous(along_z, [0, 0, 0]), volume))
        previous_fixed = dh_transform(arm.dh_a[index], arm.dh_alpha[index], arm.dh_d[index], 0.0)
        parent = link_name
    writer.fixed(contract.ARM_FLANGE, "arm_link_7", previous_fixed)

    # Hand: a cylinder along the flange's z axis; the palm at its far face.
    hand_axial, hand_transverse, _ = gripper.hand_inertia
    hand_centre = homogeneous(np.eye(3), [0.0, 0.0, 0.5 * gripper.hand_length])
    writer.link(
        contract.HAND,
        mass=gripper.hand_mass,
        com=hand_centre,
        inertia_diagonal=(hand_transverse, hand_transverse, hand_axial),
        shapes=[cylinder(gripper.hand_radius, gripper.hand_length, hand_centre)],
    )
    # The hand is tied to the flange (D-H frame 7) by a constant transform (section "Arm's reference
    # trajectory generation and control"): a bend of mount_angle about the flange's y axis.
    mount = homogeneous(rotation_y(gripper.mount_angle), [0.0, 0.0, 0.0])
    writer.joint("hand_joint", "fixed", contract.ARM_FLANGE, contract.HAND, mount)
    bodies.append(
        HydroBody(
            contract.HAND,
            contract.HAND,
            "hand",
            hand_centre @ homogeneous(along_z, [0, 0, 0]),
            math.pi * gripper.hand_radius**2 * gripper.hand_length,
        )
    )
    # Palm frame (Figure 15): x_d along the hand's axis outwards, z_d the thumb's joint axis, y_d = z_d x x_d.
    palm_rotation = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    writer.fixed(contract.PALM, contract.HAND, homogeneous(palm_rotation, [0.0, 0.0, gripper.hand_length]))
    camera_rotation = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    writer.fixed(
        contract.CAMERA_OPTICAL, contract.PALM, homogeneous(camera_rotation, [gripper.camera_offset, 0.0, 0.0])
    )

    # Fingers: frame 7 of finger k on the palm's rim at angle phi_k, x along the hand's axis, z the
    # joint axis (tangential), so that a positive theta opens the finger (Table 5, Figure 7).
    length, radius = gripper.phalanx_length, gripper.phalanx_radius
    phalanx_axial, phalanx_transverse, _ = gripper.phalanx_inertia
    phalanx_centre = homogeneous(np.eye(3), [0.5 * length, 0.0, 0.0])
    phalanx_volume = math.pi * radius**2 * length
    along_x = homogeneous(rotation_y(0.5 * math.pi), [0, 0, 0])  # URDF cylinders lie along z
    for finger, angle in zip(FINGERS, gripper.finger_angles, strict=True):
        base = contract.finger_base_frame(finger)
        writer.fixed(
            base,
            contract.PALM,
            homogeneous(
                rotation_x(angle), [0.0, gripper.hand_radius * math.cos(angle), gripper.hand_radius * math.sin(angle)]
            ),
        )
        parent, origin = base, np.eye(4)
        for phalanx in (1, 2):
            link_name = f"{finger}_link_{phalanx}"
            writer.link(
                link_name,
                mass=gripper.phalanx_mass,
                com=phalanx_centre,
                inertia_diagonal=(phalanx_axial, phalanx_transverse, phalanx_transverse),
                shapes=[cylinder(radius, length, phalanx_centre @ along_x)],
            )
            limit = gripper.position_limit[phalanx - 1]
            writer.joint(
                f"{finger}_joint_{phalanx}",
                "revolute",
                parent,
                link_name,
                origin,
                limit=(-limit, limit, gripper.effort_limit, gripper.velocity_limit),
                damping=gripper.joint_damping,
            )
            bodies.append(HydroBody(link_name, link_name, "phalanx", phalanx_centre, phalanx_volume))
            parent, origin = link_name, homogeneous(np.eye(3), [length, 0.0, 0.0])
        # D-H frame 9: the centre of the fingertip sphere (its mass is neglected, as in the paper).
        writer.fixed(
            contract.distal_frame(finger), parent, origin, shapes=[sphere(gripper.fingertip_radius, np.eye(4))]
        )
        writer.fixed(
            contract.fingertip_frame(finger),
            contract.distal_frame(finger),
            homogeneous(rotation_z(gripper.fingertip_frame_angle), [0.0, 0.0, 0.0]),
        )
    writer.buoyancy(rho, bodies)
    return RobotDescription(urdf=writer.text(), hydro_bodies=bodies, fingertip_radius=gripper.fingertip_radius)
