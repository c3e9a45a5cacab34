"""The compiled multibody core against independent computations and physical laws."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from iauv_sim.physics.model import RigidBodyState
from tests.support.physics import IDENTITY, ZERO3, at_rest, make_model, robot_parameters


def python_model(model) -> tuple[pin.Model, pin.Data]:
    """Pinocchio (Python bindings) on the same URDF, with the same armature."""
    reference = pin.buildModelFromXML(model.description.urdf, pin.JointModelFreeFlyer())
    for name, armature in zip(model.joint_names, model.core_parameters.actuators.armature, strict=True):
        reference.armature[reference.joints[reference.getJointId(name)].idx_v] = armature
    return reference, reference.createData()


def random_state(model, rng: np.random.Generator, speed: float = 0.3) -> None:
    quaternion = pin.Quaternion(rng.normal(size=4)).normalized()
    vehicle = RigidBodyState(
        rng.normal(size=3) * 0.1, quaternion.coeffs().copy(), rng.normal(size=3) * speed, rng.normal(size=3) * speed
    )
    n = len(model.joint_names)
    model.set_state(vehicle, rng.uniform(-1.5, 1.5, n), rng.normal(size=n) * speed, at_rest([5.0, 5.0, 5.0]))


def test_mass_matrix_is_rigid_body_plus_armature_plus_added_mass() -> None:
    model = make_model(contacts=False, object_enabled=False)
    reference, data = python_model(model)
    rng = np.random.default_rng(1)
    for _ in range(20):
        random_state(model, rng)
        q = model.core.q()
        expected = pin.crba(reference, data, q).copy()
        expected = np.triu(expected) + np.triu(expected, 1).T
        pin.computeJointJacobians(reference, data, q)
        for body, parameters in zip(model.description.hydro_bodies, model.core_parameters.hydro_bodies, strict=True):
            frame = reference.frames[reference.getBodyId(body.link)]
            placement = frame.placement * pin.SE3(body.origin)
            jacobian = placement.toActionMatrixInverse() @ pin.getJointJacobian(
                reference, data, frame.parentJoint, pin.LOCAL
            )
            expected += jacobian.T @ np.diag(parameters.added_mass) @ jacobian
        actual = model.core.mass_matrix()
        assert np.abs(actual - expected).max() < 1e-10 * np.abs(expected).max()


def test_forward_dynamics_without_fluid_matches_pinocchio_aba() -> None:
    model = make_model(contacts=False, object_enabled=False, hydrodynamics=False, buoyancy=False)
    reference, data = python_model(model)
    reference.gravity.linear = np.array([0.0, 0.0, -model.robot.gravity])
    rng = np.random.default_rng(2)
    hmatrix = model.core.propeller_matrix()
    damping = np.concatenate([[model.robot.arm.joint_damping] * 7, [model.robot.gripper.joint_damping] * 6])
    for _ in range(20):
        random_state(model, rng)
        thrust, effort = rng.uniform(-50, 50, 6), rng.uniform(-1.0, 1.0, 13)
        model.core.set_actuator_state(thrust, effort)
        tau = np.concatenate([hmatrix @ thrust, effort - damping * model.joint_velocities()])
        expected = pin.aba(reference, data, model.core.q(), model.core.v(), tau)
        assert np.abs(model.core.acceleration() - expected).max() < 1e-9 * max(1.0, np.abs(expected).max())


def vehicle_alone(robot: dict | None = None, **options: object):
    return make_model(robot, manipulator=False, object_enabled=False, contacts=False, **options)


def test_a_body_with_zero_net_buoyancy_stays_put() -> None:
    robot = robot_parameters()
    robot["vehicle"]["buoyancy_ratio"] = 1.0
    robot["vehicle"]["centre_of_buoyancy"] = [0.0, 0.0, 0.0]
    model = vehicle_alone(robot)
    model.set_state(at_rest())
    model.advance(10.0)
    state = model.vehicle_state()
    assert np.linalg.norm(state.position) < 1e-9
    assert (
        np.linalg.norm(pin.log3(pin.Quaternion(state.orientation[3], *state.orientation[:3]).toRotationMatrix())) < 1e-9
    )


def test_the_vehicle_alone_rises_at_the_terminal_speed_of_its_excess_buoyancy() -> None:
    robot = robot_parameters()
    model = vehicle_alone(robot)
    model.set_state(at_rest())
    model.advance(30.0)
    vehicle = robot["vehicle"]
    excess = (vehicle["buoyancy_ratio"] - 1.0) * vehicle["mass"] * robot["gravity"]
    linear, quadratic = vehicle["linear_damping"][2], vehicle["quadratic_damping"][2]
    terminal = (-linear + math.sqrt(linear**2 + 4.0 * quadratic * excess)) / (2.0 * quadratic)
    state = model.vehicle_state()
    assert state.linear_velocity[2] == pytest.approx(terminal, rel=1e-6)
    assert np.abs(state.linear_velocity[:2]).max() < 1e-9
    assert np.abs(state.angular_velocity).max() < 1e-9


def without_end_stops(robot: dict) -> dict:
    """The joints' end stops are non-smooth and dissipative by design (spring-damper beyond the limit),
    and random states put finger joints past their limits: the tests of the smooth, conservative fluid
    dynamics take them off."""
    for block in (robot["arm"], robot["gripper"]):
        block["stop_stiffness"] = 0.0
        block["stop_damping"] = 0.0
    return robot


def free_motion_model(damping: bool):
    robot = robot_parameters()
    if not damping:
        for block in [
            robot["vehicle"],
            *(robot["hydrodynamics"][k] for k in ("arm_link", "housing", "tube", "hand", "phalanx")),
        ]:
            block["linear_damping"] = [0.0] * 6
            block["quadratic_damping"] = [0.0] * 6
        robot["arm"]["joint_damping"] = 0.0
        robot["gripper"]["joint_damping"] = 0.0
        without_end_stops(robot)
    model = make_model(
        robot, check_coefficients=damping, gravity=False, buoyancy=False, contacts=False, object_enabled=False
    )
    rng = np.random.default_rng(3)
    random_state(model, rng, speed=0.4)
    return model


def test_damping_only_motion_decays_monotonically() -> None:
    model = free_motion_model(damping=True)
    energies = [model.core.kinetic_energy()]
    for _ in range(500):
        model.advance(0.01)
        energies.append(model.core.kinetic_energy())
    assert np.all(np.diff(energies) < 0.0)
    assert energies[-1] < 0.5 * energies[0]


def test_without_damping_the_energy_including_added_mass_is_conserved() -> None:
    """Kirchhoff's equations conserve 1/2 v^T (M_RB + M_A) v: a check of the added-mass Coriolis terms."""
    model = free_motion_model(damping=False)
    start = model.core.kinetic_energy()
    for _ in range(200):
        model.advance(0.01)
    assert model.core.kinetic_energy() == pytest.approx(start, rel=1e-8)


def test_momentum_is_conserved_without_fluid_and_gravity() -> None:
    model = make_model(
        without_end_stops(robot_parameters()),
        hydrodynamics=False,
        gravity=False,
        buoyancy=False,
        contacts=False,
        object_enabled=False,
    )
    reference, data = python_model(model)
    rng = np.random.default_rng(4)
    random_state(model, rng)

    def momentum() -> np.ndarray:
        return pin.computeCentroidalMomentum(reference, data, model.core.q(), model.core.v()).vector.copy()

    start = momentum()
    for tick in range(300):
        effort = 0.5 * np.sin(0.05 * tick + np.arange(13))  # internal joint torques only
        model.set_commands(np.zeros(6), effort)
        model.advance(0.01)
    assert np.abs(momentum() - start).max() < 1e-9 * max(1.0, np.abs(start).max())


def test_added_mass_lowers_the_acceleration_by_the_predicted_ratio() -> None:
    robot = robot_parameters()
    robot["vehicle"]["centre_of_buoyancy"] = [0.0, 0.0, 0.0]
    vehicle = robot["vehicle"]
    rigid = np.concatenate([[vehicle["mass"]] * 3, vehicle["inertia"]])
    added = np.asarray(vehicle["added_mass"])
    for axis in range(6):
        wrench = np.zeros(6)
        wrench[axis] = 10.0
        accelerations = []
        for added_mass in (True, False):
            model = vehicle_alone(robot, gravity=False, buoyancy=False, added_mass=added_mass)
            model.set_state(at_rest())
            thrust = np.linalg.solve(model.core.propeller_matrix(), wrench)
            model.core.set_actuator_state(thrust, np.zeros(0))
            accelerations.append(model.core.acceleration()[axis])
        assert accelerations[0] / accelerations[1] == pytest.approx(
            rigid[axis] / (rigid[axis] + added[axis]), rel=1e-12
        )


def test_the_object_settles_on_the_floor_at_its_net_weight_over_k_n() -> None:
    model = make_model(floor_z=-1.0)
    model.set_state(at_rest([10.0, 0.0, 0.0]), np.zeros(13), None, at_rest([0.0, 0.0, -1.0 + 0.03]))
    model.advance(3.0)
    (floor,) = [c for c in model.contacts() if c.body_a == "object"]
    obj, robot = model.object, model.robot
    net_weight = (obj.mass - robot.water_density * obj.volume) * robot.gravity
    assert floor.penetration == pytest.approx(net_weight / robot.contact.stiffness, rel=1e-3)
    assert floor.normal_force == pytest.approx(net_weight, rel=1e-3)
    assert np.linalg.norm(model.object_state().linear_velocity) < 1e-6


@pytest.mark.parametrize(
    ("scheme", "order", "speed", "duration", "steps"),
    [
        # Dormand-Prince's small leading error constant needs a livelier motion to show its asymptotic order.
        ("dormand_prince5", 5, 3.0, 0.64, (0.004, 0.002)),
        ("rk4", 4, 0.5, 0.32, (0.01, 0.005)),
        ("heun2", 2, 0.5, 0.32, (0.004, 0.002)),
        ("euler", 1, 0.5, 0.32, (0.002, 0.001)),
    ],
)
def test_integrator_order_of_convergence_on_a_smooth_problem(
    scheme: str, order: int, speed: float, duration: float, steps: tuple[float, float]
) -> None:
    """Smooth problem: the whole robot in water with linear damping, gravity and buoyancy, no contact."""
    robot = without_end_stops(robot_parameters())
    for block in [
        robot["vehicle"],
        *(robot["hydrodynamics"][k] for k in ("arm_link", "housing", "tube", "hand", "phalanx")),
    ]:
        block["quadratic_damping"] = [0.0] * 6  # |v| v is only C1

    def final_state(step: float, method: str) -> np.ndarray:
        model = make_model(
            robot, check_coefficients=False, contacts=False, object_enabled=False, scheme=method, step=step
        )
        random_state(model, np.random.default_rng(5), speed=speed)
        model.advance(duration)
        return np.concatenate([model.core.q(), model.core.v()])

    reference = final_state(1e-4, "dormand_prince5")
    errors = [np.abs(final_state(h, scheme) - reference).max() for h in steps]
    assert math.log2(errors[0] / errors[1]) == pytest.approx(order, abs=0.35), errors


def test_thrust_and_torque_saturate_and_are_rate_limited() -> None:
    model = make_model(contacts=False, object_enabled=False)
    model.set_state(at_rest(), np.zeros(13))
    thrusters, arm = model.robot.thrusters, model.robot.arm
    model.set_commands(np.full(6, 1000.0), np.full(13, -1000.0))
    model.advance(0.01)
    assert model.applied_thrust() == pytest.approx(np.full(6, thrusters.thrust_rate_limit * 0.01))
    assert model.applied_effort()[:7] == pytest.approx(-np.asarray(arm.effort_rate_limit) * 0.01)
    model.advance(1.0)
    assert model.applied_thrust() == pytest.approx(np.full(6, thrusters.max_thrust))
    assert model.applied_effort()[:7] == pytest.approx(-np.asarray(arm.effort_limit))
    assert model.applied_effort()[7:] == pytest.approx(np.full(6, -model.robot.gripper.effort_limit))


def test_a_constant_current_drags_a_neutral_body_as_its_damping_predicts() -> None:
    """Surge relative to the water obeys (m + X_udot) dv_r/dt = -(a + b |v_r|) v_r, whose solution from
    v_r(0) = -V is v_r(t) = -a / ((a / V + b) exp(a t / (m + X_udot)) - b)."""
    robot = robot_parameters()
    robot["vehicle"]["buoyancy_ratio"] = 1.0
    robot["vehicle"]["centre_of_buoyancy"] = [0.0, 0.0, 0.0]
    current = 0.1
    model = vehicle_alone(robot, current=(current, 0.0, 0.0))
    model.set_state(RigidBodyState(ZERO3.copy(), IDENTITY.copy(), ZERO3.copy(), ZERO3.copy()))
    vehicle = robot["vehicle"]
    inertia = vehicle["mass"] + vehicle["added_mass"][0]
    a, b = vehicle["linear_damping"][0], vehicle["quadratic_damping"][0]
    for t in (5.0, 20.0, 60.0):
        model.advance(t - model.time)
        relative = -a / ((a / current + b) * math.exp(a * t / inertia) - b)
        assert model.vehicle_state().linear_velocity == pytest.approx([current + relative, 0.0, 0.0], abs=1e-9)
