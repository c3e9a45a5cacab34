"""The arm's joint PIDs (eq 32): gains from the joint-space inertia, the floor, the saturation, the
integral's bound, and what the whole M(q) buys over its diagonal: every mode of the joints at the
designed bandwidth, and a loop that a control period of actuation delay leaves stable (two at 1.5 Hz,
one at the default 2 Hz)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from iauv_common.robot_model import RobotModel

from iauv_control.joint_control import JointPid, JointPidGains, gain_inertia
from tests.support.configuration import control, robot, robot_model

PERIOD = 0.01  # [s]
GAINS = JointPidGains(
    bandwidth=1.5,
    damping_ratio=0.8,
    integral_ratio=0.25,
    integral_limit=30.0,
    armature=0.0,
    inertia_floor=(0.0, 0.3),
    inertia="matrix",
)


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return robot_model()


def arm_inertia(model: RobotModel, arm: np.ndarray) -> np.ndarray:
    """M(q) of the arm's joints at joint angles `arm` [rad] (the vehicle at rest) [kg m^2]."""
    q = model.with_arm(model.configuration({}), np.asarray(arm, dtype=float))
    return model.mass_matrix(q)[np.ix_(model.arm_v, model.arm_v)]


POSES = {  # [rad]: the rest pose, the arm reaching out and down, a folded wrist
    "rest": control().arm.rest,
    "reaching": [1.61, 0.96, -1.57, 0.35, 2.85, 0.66, -2.89],
    "folded": [0.0, 0.6, 0.3, 1.9, -0.4, 1.2, 0.5],
}


@pytest.mark.parametrize("inertia", ["matrix", "diagonal"])
def test_gains_scale_with_inertia_and_respect_the_floor_and_saturation(inertia: str) -> None:
    """With an uncoupled (diagonal) M both kinds of gains are the same: kp = J w^2, ki = ratio kp w."""
    gains = dataclasses.replace(GAINS, inertia=inertia)
    pid = JointPid(gains, np.array([50.0, 50.0]), PERIOD)
    omega = 2.0 * np.pi * 1.5
    torque = pid.effort(np.diag([2.0, 0.01]), np.array([0.01, 0.01]), np.zeros(2))
    # the first period's integral adds error * dt * ki; the second joint's 0.01 kg m^2 is raised to 0.3
    expected = np.array([2.0, 0.3]) * omega**2 * 0.01 * (1.0 + 0.25 * omega * 0.01)
    assert torque == pytest.approx(expected, rel=1e-9)
    assert np.all(np.abs(pid.effort(np.eye(2), np.array([10.0, -10.0]), np.zeros(2))) <= 50.0)
    bounded = JointPid(gains, np.array([1e6, 1e6]), PERIOD)
    for _ in range(10000):
        bounded.effort(np.diag([2.0, 2.0]), np.array([1.0, 1.0]), np.zeros(2))
    ki = 0.25 * np.array([2.0, 2.0]) * omega**3
    assert ki * bounded.integral == pytest.approx([30.0, 30.0])  # the integral holds at most its limit


def test_the_gain_inertia_is_m_with_the_armature_and_the_floor_on_its_diagonal() -> None:
    mass = np.array([[2.0, 0.5], [0.5, 0.1]])
    gains = dataclasses.replace(GAINS, armature=0.05)
    assert gain_inertia(mass, gains) == pytest.approx(np.array([[2.05, 0.5], [0.5, 0.3]]))
    assert gain_inertia(mass, dataclasses.replace(gains, inertia="diagonal")) == pytest.approx(np.diag([2.05, 0.3]))


def closed_loop_modes(mass: np.ndarray, gains: JointPidGains) -> np.ndarray:
    """Eigenvalues [1/s] of the rigid arm M qddot = tau under the PD part of the PIDs."""
    plant = mass + gains.armature * np.eye(len(mass))
    j, omega = gain_inertia(mass, gains), 2.0 * np.pi * gains.bandwidth
    stiffness = np.linalg.solve(plant, omega**2 * j)
    damping = np.linalg.solve(plant, 2.0 * gains.damping_ratio * omega * j)
    n = len(mass)
    return np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-stiffness, -damping]]))


@pytest.mark.parametrize("pose", sorted(POSES))
def test_matrix_gains_close_every_mode_of_the_joints_at_the_designed_bandwidth(model: RobotModel, pose: str) -> None:
    """Without the floor, every mode of the seven coupled joints has the designed bandwidth
    (arm.joint_bandwidth, 2 Hz) and damping 0.8; the diagonal's gains put the coupled modes far from it
    (the fastest above three times it)."""
    gains = dataclasses.replace(control().arm.joint_gains(), inertia_floor=(0.0,) * 7)
    assert (gains.bandwidth, gains.damping_ratio) == (2.0, 0.8)
    mass = arm_inertia(model, POSES[pose])
    modes = closed_loop_modes(mass, gains)
    assert np.abs(modes) / (2.0 * np.pi) == pytest.approx(np.full(14, 2.0), rel=1e-6)
    assert -modes.real / np.abs(modes) == pytest.approx(np.full(14, 0.8), rel=1e-6)
    diagonal = closed_loop_modes(mass, dataclasses.replace(gains, inertia="diagonal"))
    assert np.max(np.abs(diagonal)) / (2.0 * np.pi) > 3.0 * 2.0


def delayed_loop_error(mass: np.ndarray, gains: JointPidGains, delay: int, seconds: float = 4.0) -> float:
    """The largest joint error [rad] over the last second of `seconds` in which the rigid arm (its M(q),
    the rotors' armature, the drives' viscous friction) starts 0.01 rad off its reference on every joint
    and each period's torque acts `delay` periods after the state it was computed from."""
    plant = mass + gains.armature * np.eye(7)
    friction = robot().arm.joint_damping  # [N m s/rad]
    pid = JointPid(gains, np.full(7, np.inf), PERIOD)
    x, v, line, errors = np.full(7, 0.01), np.zeros(7), [], []
    substeps = 10
    for _ in range(round(seconds / PERIOD)):
        line.append(pid.effort(mass, -x, -v))
        torque = line[max(len(line) - 1 - delay, 0)]
        for _ in range(substeps):
            v = v + PERIOD / substeps * np.linalg.solve(plant, torque - friction * v)
            x = x + PERIOD / substeps * v
        errors.append(float(np.max(np.abs(x))))
    return max(errors[-round(1.0 / PERIOD) :])


@pytest.mark.parametrize("delay", [0, 1])
@pytest.mark.parametrize("pose", sorted(POSES))
def test_matrix_gains_keep_the_joints_stable_under_actuation_delay(model: RobotModel, pose: str, delay: int) -> None:
    """The shipped gains (with the wrist roll's floor): an error of 0.01 rad on every joint has fallen
    below a tenth of itself within 3 s, also when each torque acts a period late."""
    gains = control().arm.joint_gains()
    assert gains.inertia == "matrix"
    assert delayed_loop_error(arm_inertia(model, POSES[pose]), gains, delay) < 0.001


@pytest.mark.parametrize("pose", sorted(POSES))
def test_two_periods_of_delay_are_held_by_1_5_hz_joints_and_not_by_the_2_hz_default(
    model: RobotModel, pose: str
) -> None:
    """What the 2 Hz default gives up (docs/results.md, "What limits it"): with each torque two periods
    late the rigid arm settles at 1.5 Hz and diverges at 2 Hz: the wrist roll's floor (0.3 kg m^2, four
    times the 0.07 kg m^2 the joint moves with its rotor) makes its loop the fastest, and without the
    floor 2 Hz holds two periods too. The fingers' force loop already held only one period, so a grasp
    held one period of latency before and does now."""
    shipped = control().arm.joint_gains()
    assert shipped.bandwidth == 2.0
    mass = arm_inertia(model, POSES[pose])
    assert delayed_loop_error(mass, dataclasses.replace(shipped, bandwidth=1.5), 2) < 0.001
    assert delayed_loop_error(mass, shipped, 2) > 0.01
