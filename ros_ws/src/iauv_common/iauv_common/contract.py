"""The names of the simulator <-> stack contract (docs/interfaces.md): one home for every topic, frame,
joint and phase name. Pure.

Topic names are relative to the namespace the caller gives the nodes (`/iauv` in missions); the
names that start with `/` are global. `tests/workspace/test_docs.py` checks that each is documented
and that no node names a topic other than through this module.
"""

from __future__ import annotations

import enum

CONTRACT_VERSION = 2  # docs/interfaces.md, "Versions"
NAMESPACE = "/iauv"  # the namespace missions give every node

# -- joints and fingers (Tables 2 and 5) -----------------------------------------------------------
ARM_JOINTS: tuple[str, ...] = tuple(f"arm_joint_{k}" for k in range(1, 8))
FINGERS: tuple[str, ...] = ("finger_1", "finger_2", "finger_3")  # finger_1 is the thumb
FINGER_JOINTS: tuple[str, ...] = tuple(f"{finger}_joint_{k}" for finger in FINGERS for k in (1, 2))
ACTUATED_JOINTS: tuple[str, ...] = ARM_JOINTS + FINGER_JOINTS

# -- frames ----------------------------------------------------------------------------------------
WORLD = "world"  # inertial, ENU, origin at the vehicle's initial centre of gravity
WORLD_NED = "world_ned"
ODOM = "odom"  # REP-105: the frame of navigation/odom_local, equal to world at start
BASE_LINK = "base_link"  # vehicle body, FLU, at the centre of gravity
BASE_LINK_FRD = "base_link_frd"
ARM_BASE = "arm_base"  # D-H frame <0> of Table 2
ARM_FLANGE = "arm_flange"  # D-H frame <7>
HAND = "hand"
PALM = "palm"
CAMERA_OPTICAL = "camera_optical"
IMU_FRAME = "imu_link"
DVL_FRAME = "dvl_link"
PRESSURE_FRAME = "pressure_link"
GPS_FRAME = "gps_link"
OBJECT = "object"
GROUND_TRUTH_BASE = "ground_truth/base_link"  # the simulator's true vehicle pose beside navigation's base_link
SEA_FLOOR = "sea_floor"  # body name of the floor in ground_truth/contacts


def fingertip_frame(finger: str) -> str:
    """The fingertip end-effector frame of a finger (rotated 45 deg from the second phalanx)."""
    return f"{finger}_tip"


def finger_base_frame(finger: str) -> str:
    """Frame 7 of a finger: on the palm's rim, x along the hand's axis, z its joint axes."""
    return f"{finger}_base"


def distal_frame(finger: str) -> str:
    """D-H frame 9 of a finger: the centre of its fingertip sphere."""
    return f"{finger}_distal"


def thruster_frame(index: int) -> str:
    """The frame of thruster `index` (0-based, the order of the thrust commands): thruster_1, ..."""
    return f"thruster_{index + 1}"


FINGERTIP_FRAMES: tuple[str, ...] = tuple(fingertip_frame(f) for f in FINGERS)
DISTAL_FRAMES: tuple[str, ...] = tuple(distal_frame(f) for f in FINGERS)
SENSOR_FRAMES: tuple[str, ...] = (IMU_FRAME, DVL_FRAME, PRESSURE_FRAME, GPS_FRAME)

# -- simulator -> stack ----------------------------------------------------------------------------
GPS = "gps/fix"
PRESSURE = "pressure"
IMU = "imu/data"
DVL = "dvl/twist"
IMAGE = "camera/image_raw"
CAMERA_INFO = "camera/camera_info"
JOINT_STATES = "joint_states"  # the tick
ROBOT_DESCRIPTION = "robot_description"
SIMULATOR_INFO = "simulator/info"  # contract v2: version, stepping, session
DIAGNOSTICS = "diagnostics"
FINAL_DIAGNOSTICS_KEY = "final"  # "true" on the simulator's last diagnostics, as it stops (contract v2)
SCENE_MARKERS = "scene/markers"
CLOCK = "/clock"
TF = "/tf"
TF_STATIC = "/tf_static"


def wrench_topic(finger: str) -> str:
    """The fingertip force sensor of a finger."""
    return f"gripper/{finger}/wrench"


WRENCH_TOPICS: tuple[str, ...] = tuple(wrench_topic(f) for f in FINGERS)

# Ground truth: evaluation, plots and tests only; no perception, estimation or control node reads it.
GROUND_TRUTH_ODOM = "ground_truth/odom"
GROUND_TRUTH_OBJECT = "ground_truth/object"
GROUND_TRUTH_CONTACTS = "ground_truth/contacts"
GROUND_TRUTH_TOPICS: tuple[str, ...] = (GROUND_TRUTH_ODOM, GROUND_TRUTH_OBJECT, GROUND_TRUTH_CONTACTS)

# -- stack -> simulator ----------------------------------------------------------------------------
THRUST_COMMAND = "thrusters/command"  # v1: std_msgs/Float64MultiArray, unstamped
THRUST_COMMAND_STAMPED = "thrusters/command_stamped"  # v2: iauv_msgs/ThrusterCommand, stamped with its tick
ARM_COMMAND = "arm/command"
GRIPPER_COMMAND = "gripper/command"
COMMAND_TOPICS: tuple[str, ...] = (THRUST_COMMAND, ARM_COMMAND, GRIPPER_COMMAND)  # what a tick waits for

# -- start-up handshake (contract v2) --------------------------------------------------------------
ROS_HOUSEKEEPING = ("/rosout", "/parameter_events")  # every node publishes them; recorders leave them out
NODE_READY = "stack/node_ready"  # each participant's iauv_msgs/Readiness, latched
STACK_READY = "stack/ready"  # the sequencer's verdict over every participant, latched

# -- the stack's own topics ------------------------------------------------------------------------
NAVIGATION_ODOM = "navigation/odom"
NAVIGATION_ODOM_LOCAL = "navigation/odom_local"
OBJECT_POSE = "perception/object_pose"
PERCEPTION_STATUS = "perception/status"
GRASP_PLAN_OBJECT = "grasp/plan_object"
GRASP_PLAN = "grasp/plan"
VEHICLE_REFERENCE = "control/vehicle_reference"
ARM_STATE = "control/arm_state"
GRIPPER_STATE = "control/gripper_state"
MISSION_PHASE = "mission/phase"
MISSION_ABORT = "mission/abort"  # std_msgs/String: abort now, with this reason (the orchestrator's safe abort)


class Phase(enum.IntEnum):
    """The mission's phases (paper, "Task description"); the values of iauv_msgs/MissionPhase."""

    IDLE = 0
    NAVIGATION = 1
    TRACKING = 2
    POSITIONING = 3
    GRASPING = 4
    LIFTING = 5
    COMPLETED = 6
    ABORTED = 7


ENDED_PHASES = (Phase.COMPLETED, Phase.ABORTED)
