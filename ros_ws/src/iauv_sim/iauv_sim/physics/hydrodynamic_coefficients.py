"""Hydrodynamic coefficients of the I-AUV's bodies from their shapes.

The paper obtained the vehicle's coefficients by CFD and does not list them; these formulas derive
them from the vehicle's dimensions (Table 1) and the links' (Tables 3-5), and the parameter file
config/iauv.yaml holds the resulting values beside their derivations. Every coefficient is returned
in the body's hydrodynamic frame (origin at the centre of the displaced volume, x along the body's
major axis), ordered as Fossen's nu = [u, v, w, p, q, r]: added masses [kg, kg, kg, kg m^2 x3],
damping [N/(m/s), ..., N m/(rad/s)] (linear) and [N/(m/s)^2, ..., N m/(rad/s)^2] (quadratic).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.special import elliprd

Vector6 = NDArray[np.float64]


def ellipsoid_shape_factors(a: float, b: float, c: float) -> tuple[float, float, float]:
    """Lamb's integrals alpha0, beta0, gamma0 of an ellipsoid (Fossen 1994, section 2.4.1).

    alpha0 = a b c int_0^inf dl / ((a^2 + l) Delta(l)), Delta = sqrt((a^2+l)(b^2+l)(c^2+l)), and beta0,
    gamma0 alike with b^2, c^2; they sum to 2. Each integral is 2/3 of Carlson's symmetric elliptic
    integral R_D (DLMF 19.16.5) with the semi-axis of its own direction last: alpha0 = 2/3 a b c
    R_D(b^2, c^2, a^2). (scipy.integrate's quadrature, used before, cost the simulator 0.3 s of
    start-up to import; the closed form agrees with it to 4e-13.)

    Args:
        a, b, c: semi-axes along x, y, z [m].
    """
    scale = 2.0 / 3.0 * a * b * c
    a2, b2, c2 = a * a, b * b, c * c
    return (
        scale * float(elliprd(b2, c2, a2)),
        scale * float(elliprd(c2, a2, b2)),
        scale * float(elliprd(a2, b2, c2)),
    )


def ellipsoid_added_mass(a: float, b: float, c: float, rho: float) -> Vector6:
    """Added mass of an ellipsoid, diag(-X_udot, -Y_vdot, -Z_wdot, -K_pdot, -M_qdot, -N_rdot).

    Fossen (1994), section 2.4.1, after Imlay (1961) and Lamb (1932):
    X_udot = -alpha0/(2 - alpha0) m_f with m_f = rho 4/3 pi a b c (and Y, Z alike), and
    K_pdot = -m_f/5 (b^2-c^2)^2 (gamma0-beta0) / (2(b^2-c^2) + (b^2+c^2)(beta0-gamma0)), M, N cyclic.
    Returned positive (the magnitudes that enter M_A).

    Args:
        a, b, c: semi-axes along x, y, z [m]; must be distinct for the rotational terms.
        rho: fluid density [kg/m^3].
    """
    alpha0, beta0, gamma0 = ellipsoid_shape_factors(a, b, c)
    m_fluid = rho * 4.0 / 3.0 * math.pi * a * b * c

    def rotational(p2: float, q2: float, fp: float, fq: float) -> float:
        return m_fluid / 5.0 * (p2 - q2) ** 2 * (fq - fp) / (2.0 * (p2 - q2) + (p2 + q2) * (fp - fq))

    return np.array(
        [
            alpha0 / (2.0 - alpha0) * m_fluid,
            beta0 / (2.0 - beta0) * m_fluid,
            gamma0 / (2.0 - gamma0) * m_fluid,
            rotational(b * b, c * c, beta0, gamma0),
            rotational(c * c, a * a, gamma0, alpha0),
            rotational(a * a, b * b, alpha0, beta0),
        ]
    )


def box_quadratic_damping(
    length: float, breadth: float, height: float, rho: float, cd_x: float, cd_y: float, cd_z: float, cd_rot: float
) -> Vector6:
    """Quadratic drag of a box moving along and rotating about its axes.

    Translation: X_|u|u = rho/2 Cd_x (B H), Y_|v|v = rho/2 Cd_y (L H), Z_|w|w = rho/2 Cd_z (L B)
    (Fossen 2011, eq 6.124, quadratic drag rho/2 Cd A |u| u). Rotation by strip theory over the faces:
    a face strip at distance s moves at omega s, so its moment is rho/2 Cd w |omega s| omega s s ds, and
    K_|p|p = rho/2 Cd L ((B/2)^4 + (H/2)^4) / 2, M_|q|q = rho/2 Cd B ((L/2)^4 + (H/2)^4) / 2,
    N_|r|r = rho/2 Cd H ((L/2)^4 + (B/2)^4) / 2.

    Args:
        length, breadth, height: L (x), B (y), H (z) [m].
        rho: fluid density [kg/m^3].
        cd_x, cd_y, cd_z, cd_rot: drag coefficients [-].
    """
    half = 0.5 * rho
    quarter = lambda s: (0.5 * s) ** 4  # noqa: E731
    return np.array(
        [
            half * cd_x * breadth * height,
            half * cd_y * length * height,
            half * cd_z * length * breadth,
            half * cd_rot * length * (quarter(breadth) + quarter(height)) / 2.0,
            half * cd_rot * breadth * (quarter(length) + quarter(height)) / 2.0,
            half * cd_rot * height * (quarter(length) + quarter(breadth)) / 2.0,
        ]
    )


def cylinder_added_mass(radius: float, length: float, rho: float) -> Vector6:
    """Added mass of a slender cylinder with its axis along x.

    Strip theory (Fossen 2011, section 6.3.3; Newman 1977, 4.13): each cross-section of a circular
    cylinder has the added mass rho pi r^2 per unit length (Ca = 1), so
    Y_vdot = Z_wdot = rho pi r^2 L and M_qdot = N_rdot = rho pi r^2 L^3 / 12; K_pdot = 0 (a circle
    rotating about its centre displaces no fluid). Axial: the sphere of the same radius, 2/3 rho pi r^3.

    Args:
        radius: r [m]; length: L [m]; rho: fluid density [kg/m^3].
    """
    area = math.pi * radius * radius
    transverse = rho * area * length
    rotational = rho * area * length**3 / 12.0
    axial = 2.0 / 3.0 * rho * math.pi * radius**3
    return np.array([axial, transverse, transverse, 0.0, rotational, rotational])


def cylinder_quadratic_damping(radius: float, length: float, rho: float, cd_cross: float, cd_axial: float) -> Vector6:
    """Quadratic drag of a cylinder with its axis along x.

    Cross-flow: rho/2 Cd (2 r L) (Fossen 2011, 6.4.2, cross-flow drag); axial: rho/2 Cd_ax pi r^2;
    pitch and yaw by strip theory, int_{-L/2}^{L/2} rho/2 Cd 2r |omega s| omega s s ds = rho/2 Cd 2r L^4/32;
    roll: 0 (skin friction only, in the linear term).

    Args:
        radius: r [m]; length: L [m]; rho: fluid density [kg/m^3];
        cd_cross, cd_axial: drag coefficients [-].
    """
    half = 0.5 * rho
    cross = half * cd_cross * 2.0 * radius * length
    rotational = half * cd_cross * 2.0 * radius * length**4 / 32.0
    return np.array([half * cd_axial * math.pi * radius * radius, cross, cross, 0.0, rotational, rotational])


def linearised_damping(quadratic: Vector6, reference_speed: float, roll_floor: float = 0.0) -> Vector6:
    """Linear damping equal to the quadratic drag linearised at a reference speed: D_l = D_q |u_ref|.

    So that motion near rest decays exponentially rather than as 1/t (Fossen 2011, 6.4). A zero
    quadratic term (a cylinder's roll) gets roll_floor.

    Args:
        quadratic: quadratic damping [N/(m/s)^2 ..., N m/(rad/s)^2].
        reference_speed: [m/s] and [rad/s].
        roll_floor: linear damping used where the quadratic term is zero [N m s/rad].
    """
    linear = np.asarray(quadratic, dtype=float) * reference_speed
    linear[linear == 0.0] = roll_floor
    return linear


def cylinder_roll_skin_friction(radius: float, length: float, rho: float, reference_speed: float) -> float:
    """Linear roll damping of a cylinder spinning about its axis, from turbulent skin friction.

    Wall shear rho/2 Cf (omega r)^2 with Cf = 0.005 (flat-plate value at Re ~ 1e4-1e5, Hoerner 1965,
    ch. 2), linearised at omega_ref = reference_speed: moment = rho/2 Cf (2 pi r L) r^3 omega_ref omega.

    Args:
        radius: r [m]; length: L [m]; rho: density [kg/m^3]; reference_speed: omega_ref [rad/s].
    """
    skin_friction = 0.005
    return 0.5 * rho * skin_friction * 2.0 * math.pi * radius * length * radius**3 * reference_speed
