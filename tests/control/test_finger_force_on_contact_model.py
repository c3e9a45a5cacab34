"""The finger force/position regulator (eqs 24-27) on the simulator's contact model: the hand closed on
the object (tests/support/physics.py), each finger driven by iauv_control's FingerForceController with
the gripper controller's gains, reading the model's fingertip force sensors, the setpoint raised from
the touch force over squeeze_time as the gripper controller does once all fingers touch. Each finger
reaches the setpoint within 5% and no contact force ever exceeds the limit. (A step of the setpoint
from 0 to 15 N instead overshoots to 21 N, which is why the controller ramps it.)"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.contract import FINGER_JOINTS, FINGERS
from iauv_common.robot_model import RobotModel

from iauv_control import finger_kinematics as fk
from iauv_control.finger_control import FingerForceController
from iauv_control.trajectory import blend
from tests.support import configuration
from tests.support.physics import grasp_model

PERIOD = 0.01  # [s] the controllers' tick


@pytest.mark.parametrize("setpoint", [5.0, 15.0])  # 15 N: the configured setpoint
def test_each_finger_reaches_its_force_setpoint_within_five_percent_and_never_the_limit(setpoint: float) -> None:
    control = configuration.control()
    settings = control.gripper
    gravity = np.array([0.0, 0.0, -control.vehicle.gravity])
    model, scenario = grasp_model()
    robot = RobotModel(model.description.urdf)
    gains = settings.finger_gains(robot.finger_effort_limit)
    controllers = [FingerForceController(robot.fingers, gains) for _ in FINGERS]
    q0 = model.joint_positions()
    targets, approach = [], []
    for k in range(3):
        angles = q0[7 + 2 * k : 9 + 2 * k]
        direction = fk.fingertip_angle(angles, robot.fingers)
        unit = np.array([np.cos(direction), np.sin(direction)])
        approach.append(unit)
        targets.append(fk.fingertip_position(angles, robot.fingers) + settings.reach_beyond * unit)
    forces, peak = [], 0.0
    touch, squeeze = settings.touch_force, settings.squeeze_time
    for tick in range(300):  # 3 s
        lam, _ = blend(tick * PERIOD, squeeze)
        wanted = lam * touch + (1.0 - lam) * setpoint
        positions, rates = model.joint_positions(), model.joint_velocities()
        names = {n: float(positions[7 + i]) for i, n in enumerate(FINGER_JOINTS)}
        q = robot.configuration(names)
        v = np.zeros(robot.model.nv)
        for i, name in enumerate(FINGER_JOINTS):
            v[robot.v_index[name]] = rates[7 + i]
        mass, bias = robot.mass_matrix(q), robot.bias(q, v, gravity)
        wrenches = model.fingertip_wrenches()
        torques = []
        for k in range(3):
            index = [robot.v_index[FINGER_JOINTS[2 * k]], robot.v_index[FINGER_JOINTS[2 * k + 1]]]
            angles, angle_rates = positions[7 + 2 * k : 9 + 2 * k], rates[7 + 2 * k : 9 + 2 * k]
            sensed = pin.exp3(np.array([0.0, 0.0, fk.fingertip_angle(angles, robot.fingers)])) @ wrenches[k][:3]
            command = controllers[k].update(
                angles,
                angle_rates,
                mass[np.ix_(index, index)] + np.eye(2) * settings.armature,
                bias[index],
                targets[k],
                np.zeros(2),
                np.zeros(2),
                approach[k],
                wanted,
                sensed[:2],
                PERIOD,
            )
            torques.append(command.torque)
        scenario.finger_torques = np.concatenate(torques) + 0.02 * model.joint_velocities()[7:]
        scenario.control()
        model.advance(PERIOD)
        normal = {c.body_a: c.normal_force for c in model.contacts() if c.body_a.startswith("finger_")}
        forces.append([normal.get(f"{finger}_tip", 0.0) for finger in FINGERS])
        peak = max(peak, *forces[-1])
    forces = np.array(forces)
    settled = forces[-50:].mean(axis=0)  # the last half second
    print(f"setpoint {setpoint} N: settled normal forces {settled} N, peak {peak:.2f} N")
    assert np.all(np.abs(settled - setpoint) <= 0.05 * setpoint)
    assert peak <= settings.force_limit
