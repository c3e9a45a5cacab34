"""The contact model (paper eqs 11-20, Table 6) against hand-computed geometry and forces."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iauv_sim.physics import _core
from tests.support.configuration import robot

R_C, HALF, R_F = 0.025, 0.03, 0.0075  # Table 8 cylinder, our fingertip radius
IDENTITY3 = np.eye(3)


@pytest.fixture(scope="module")
def parameters() -> _core.ContactParameters:
    contact = _core.ContactParameters()
    for key, value in robot().contact.model_dump().items():
        setattr(contact, key, value)
    return contact


def rotation_y(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def test_table6_values_are_the_robots_contact_parameters(parameters: _core.ContactParameters) -> None:
    assert (parameters.stiffness, parameters.damping) == (10000.0, 100.0)
    assert (parameters.static_friction, parameters.kinetic_friction, parameters.friction_curve) == (0.5, 0.3, 5.0)


def test_lateral_contact_eq12(parameters: _core.ContactParameters) -> None:
    g = _core.fingertip_cylinder_geometry([0.03, 0.0, 0.01], [-1.0, 0.0, 0.0], [0, 0, 0], IDENTITY3, R_C, HALF, R_F)
    assert g.active and g.kind == _core.ContactKind.LATERAL
    assert g.distance == pytest.approx(0.03 - R_C - R_F)  # eq 12: -2.5 mm
    assert g.normal == pytest.approx([1.0, 0.0, 0.0])
    assert g.point_b == pytest.approx([R_C, 0.0, 0.01])  # eq 15: [0 0 z] + r_c N
    assert g.point_a == pytest.approx([R_C - 0.0025, 0.0, 0.01])  # cont_f = cont_c + D N


def test_lateral_contact_in_a_rotated_and_translated_cylinder() -> None:
    rotation = rotation_y(math.pi / 2)  # axis along world x
    centre = np.array([1.0, 2.0, 3.0])
    local = np.array([0.0, 0.029, -0.02])
    g = _core.fingertip_cylinder_geometry(centre + rotation @ local, [0.0, -1.0, 0.0], centre, rotation, R_C, HALF, R_F)
    assert g.active and g.kind == _core.ContactKind.LATERAL
    assert g.distance == pytest.approx(0.029 - R_C - R_F)
    assert g.normal == pytest.approx([0.0, 1.0, 0.0], abs=1e-12)
    assert g.point_b == pytest.approx(centre + rotation @ np.array([0.0, R_C, -0.02]))


def test_edge_contact_eqs13_14() -> None:
    h = 0.004
    o9 = [0.028, 0.0, HALF + h]
    g = _core.fingertip_cylinder_geometry(o9, [-1.0, 0.0, -1.0], [0, 0, 0], IDENTITY3, R_C, HALF, R_F)
    a = R_F - math.sqrt(R_F**2 - h**2)  # eq 13, the sagitta
    assert g.active and g.kind == _core.ContactKind.EDGE
    assert g.distance == pytest.approx(0.028 - R_C - R_F + a)  # eq 14
    assert g.normal == pytest.approx([1.0, 0.0, 0.0])
    assert g.point_b == pytest.approx([R_C, 0.0, HALF])  # the rim point


def test_edge_meets_lateral_continuously_at_the_base_plane() -> None:
    below = _core.fingertip_cylinder_geometry([0.03, 0, HALF - 1e-9], [-1, 0, 0], [0, 0, 0], IDENTITY3, R_C, HALF, R_F)
    above = _core.fingertip_cylinder_geometry([0.03, 0, HALF + 1e-9], [-1, 0, 0], [0, 0, 0], IDENTITY3, R_C, HALF, R_F)
    assert below.kind == _core.ContactKind.LATERAL and above.kind == _core.ContactKind.EDGE
    assert below.distance == pytest.approx(above.distance, abs=1e-9)


def test_base_contact_and_out_of_reach() -> None:
    g = _core.fingertip_cylinder_geometry([0.01, 0.0, HALF + 0.005], [0, 0, -1], [0, 0, 0], IDENTITY3, R_C, HALF, R_F)
    assert g.active and g.kind == _core.ContactKind.BASE
    assert g.distance == pytest.approx(0.005 - R_F)
    assert g.normal == pytest.approx([0.0, 0.0, 1.0])
    far = _core.fingertip_cylinder_geometry(
        [0.01, 0.0, HALF + R_F + 1e-6], [0, 0, -1], [0, 0, 0], IDENTITY3, R_C, HALF, R_F
    )
    assert not far.active


def test_the_fingertip_must_see_the_cylinder_figure11() -> None:
    o9 = [0.03, 0.0, 0.0]
    facing = _core.fingertip_cylinder_geometry(o9, [-1.0, 0.0, 0.0], [0, 0, 0], IDENTITY3, R_C, HALF, R_F)
    sideways = _core.fingertip_cylinder_geometry(o9, [0.0, 0.0, -1.0], [0, 0, 0], IDENTITY3, R_C, HALF, R_F)
    away = _core.fingertip_cylinder_geometry(o9, [1.0, 0.0, -0.1], [0, 0, 0], IDENTITY3, R_C, HALF, R_F)
    assert facing.active and sideways.active  # dot(x9, -N) >= 0
    assert not away.active


def test_standing_object_on_the_floor_presses_its_base_centre() -> None:
    g = _core.cylinder_floor_geometry([0.5, 0.2, HALF - 0.001], IDENTITY3, R_C, HALF, 0.0, 16)
    assert g.active and g.kind == _core.ContactKind.FLOOR_BASE
    assert g.distance == pytest.approx(-0.001)
    assert g.point_b == pytest.approx([0.5, 0.2, 0.0], abs=1e-12)
    assert g.normal == pytest.approx([0.0, 0.0, 1.0])


def test_a_tilted_object_presses_its_lower_rim() -> None:
    slight = rotation_y(0.01)
    g = _core.cylinder_floor_geometry([0.0, 0.0, HALF - 0.001], slight, R_C, HALF, 0.0, 16)
    assert g.kind == _core.ContactKind.FLOOR_BASE
    assert g.point_b[0] > 1e-4  # R_y(+0.01) lowers the +x side of the base, which takes more load
    tilted = rotation_y(math.pi / 4)
    lowest = -(HALF * math.cos(math.pi / 4) + R_C * math.sin(math.pi / 4))
    g = _core.cylinder_floor_geometry([0.0, 0.0, -lowest - 0.001], tilted, R_C, HALF, 0.0, 16)
    assert g.active and g.kind == _core.ContactKind.FLOOR_EDGE
    assert g.distance == pytest.approx(-0.001)
    corner = tilted @ np.array([R_C, 0.0, -HALF])
    assert g.point_b[:2] == pytest.approx(corner[:2], abs=1e-12)


def test_fingertip_on_the_floor() -> None:
    g = _core.sphere_floor_geometry([0.1, 0.2, -0.995], R_F, -1.0)
    assert g.active and g.kind == _core.ContactKind.FLOOR_SPHERE
    assert g.distance == pytest.approx(0.005 - R_F)
    assert g.point_b == pytest.approx([0.1, 0.2, -1.0])


def test_normal_force_eq18_never_pulls(parameters: _core.ContactParameters) -> None:
    assert _core.normal_force(-0.001, 0.0, parameters) == pytest.approx(10.0)  # k_n D
    assert _core.normal_force(-0.001, -0.02, parameters) == pytest.approx(10.0 + 2.0)  # approaching: + c_n s_N
    assert _core.normal_force(-0.001, 0.2, parameters) == 0.0  # separating fast: zero, not negative
    assert _core.normal_force(0.001, 0.0, parameters) == 0.0


def test_friction_curve_eq19(parameters: _core.ContactParameters) -> None:
    for speed in (0.0, 0.05, 0.2, 1.0):
        expected = 0.3 + 0.2 * math.exp(-5.0 * speed)
        assert _core.friction_coefficient(speed, parameters) == pytest.approx(expected)
    assert _core.friction_coefficient(0.0, parameters) == pytest.approx(0.5)  # mu_s at rest
    assert _core.friction_coefficient(10.0, parameters) == pytest.approx(0.3, abs=1e-12)  # mu_k when sliding fast


@pytest.mark.parametrize("speed", [0.001, 0.02, 0.2, 1.0])
def test_steady_sliding_friction_is_eq20(parameters: _core.ContactParameters, speed: float) -> None:
    """At the LuGre steady state z = s / r, r = min(sigma0 |s| / g(s), r_max), the bristles stop and
    F = -mu(s) f_N s/|s| (eq 20). Below the rate cap r_max, z = g s / (sigma0 |s|) exactly; above it (fast
    sliding, here 1 m/s) the deflection exceeds g / sigma0 and the force saturates at the same value."""
    normal = np.array([0.0, 0.0, 1.0])
    sliding = np.array([speed * 0.6, speed * 0.8, 0.0])
    fn = 12.0
    mu = _core.friction_coefficient(speed, parameters)
    rate = min(parameters.bristle_stiffness * speed / (mu * fn), parameters.maximum_bristle_rate)
    steady = sliding / rate
    result = _core.lugre_friction(steady, sliding, normal, fn, parameters)
    assert np.linalg.norm(result.bristle_rate) < 1e-12
    assert np.asarray(result.force) == pytest.approx(-mu * fn * sliding / speed, rel=1e-12)


def test_sliding_from_rest_converges_to_eq20(parameters: _core.ContactParameters) -> None:
    normal = np.array([0.0, 0.0, 1.0])
    sliding = np.array([0.12, -0.16, 0.0])
    fn, speed = 12.0, 0.2
    bristle = np.zeros(3)
    for _ in range(20000):  # 0.2 s of explicit Euler at 1e-5 s
        bristle = bristle + 1e-5 * np.asarray(
            _core.lugre_friction(bristle, sliding, normal, fn, parameters).bristle_rate
        )
    mu = _core.friction_coefficient(speed, parameters)
    force = _core.lugre_friction(bristle, sliding, normal, fn, parameters).force
    assert np.asarray(force) == pytest.approx(-mu * fn * sliding / speed, rel=1e-6)


def test_small_sliding_gives_a_finite_slope_not_chattering(parameters: _core.ContactParameters) -> None:
    """Near zero sliding the friction force is continuous in the bristle deflection (a spring)."""
    normal = np.array([0.0, 0.0, 1.0])
    deflections = np.linspace(-1e-5, 1e-5, 11)
    forces = [
        _core.lugre_friction(np.array([d, 0.0, 0.0]), np.zeros(3), normal, 10.0, parameters).force[0]
        for d in deflections
    ]
    assert forces == pytest.approx(-parameters.bristle_stiffness * deflections)
