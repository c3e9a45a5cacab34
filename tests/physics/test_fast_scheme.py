"""The missions' integrator (Dormand-Prince at 5e-4 s) against the reference of Table 7 (ode5 at 1e-4 s).

Documented tolerances (docs/model.md): on a 10 s free run without contact the states agree to 1e-8;
on a grasp with contact the trajectories agree to 0.05 rad and 2 mm over the first 0.5 s, and over 5 s
the grasp holds in both, the object ends within 5 mm and the mean fingertip force within 2%. Friction at
the fingertips makes the grasp sensitive to any perturbation (1e-9 m on the vehicle's position changes
the joint angles by about 0.02 rad within 1 s), so later differences are compared as outcomes.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.physics.test_dynamics import random_state
from tests.support.physics import grasp_model, make_model

FAST = {"scheme": "dormand_prince5", "step": 5e-4}
REFERENCE = {"scheme": "dormand_prince5", "step": 1e-4}


def free_run(integrator: dict) -> np.ndarray:
    model = make_model(contacts=False, object_enabled=False, **integrator)
    random_state(model, np.random.default_rng(11), speed=0.3)
    thrust, effort = np.array([20.0, 20.0, 5.0, 30.0, 30.0, -10.0]), np.r_[np.full(7, 0.3), np.full(6, 0.002)]
    model.set_commands(thrust, effort)
    model.core.set_actuator_state(thrust, effort)
    states = []
    for _ in range(100):
        model.advance(0.1)
        states.append(np.r_[model.core.q(), model.core.v()])
    return np.array(states)


def grasp_run(integrator: dict) -> tuple[np.ndarray, np.ndarray, int]:
    model, scenario = grasp_model(**integrator)
    states, forces = [], []
    for _ in range(500):
        scenario.control()
        model.advance(0.01)
        states.append(np.r_[model.core.q(), model.object_state().position])
        forces.append(np.linalg.norm(model.fingertip_wrenches()[:, :3], axis=1))
    in_contact = sum(1 for c in model.contacts() if c.body_b == "object")
    return np.array(states), np.array(forces), in_contact


def test_free_run_agrees_with_the_reference() -> None:
    assert np.abs(free_run(FAST) - free_run(REFERENCE)).max() < 1e-8


@pytest.fixture(scope="module")
def grasps() -> tuple:
    return grasp_run(REFERENCE), grasp_run(FAST)


def test_grasp_trajectories_agree_over_the_first_half_second(grasps: tuple) -> None:
    (reference, _, _), (fast, _, _) = grasps
    difference = np.abs(fast[:50] - reference[:50])
    assert difference[:, :3].max() < 2e-3  # vehicle position [m]
    assert difference[:, 7:20].max() < 0.05  # joints [rad]
    assert difference[:, 20:].max() < 2e-3  # object position [m]


def test_grasp_outcome_agrees_over_five_seconds(grasps: tuple) -> None:
    (reference, reference_forces, reference_contacts), (fast, fast_forces, fast_contacts) = grasps
    assert reference_contacts == fast_contacts == 3
    assert np.abs(fast[-1, 20:] - reference[-1, 20:]).max() < 5e-3
    assert fast_forces.mean() == pytest.approx(reference_forces.mean(), rel=0.02)
