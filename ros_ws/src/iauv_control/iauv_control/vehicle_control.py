"""Vehicle control (eqs 1-2, 33-35): six SISO PIDs on the pose error in NED, mapped to body forces.

Fossen's equations live in `world_ned` and `base_link_frd`; the stack's messages are ENU/FLU (REP-103),
so this module converts at its edges. With F = diag(1, -1, -1), a vector in NED/FRD is F times the
same vector in ENU/FLU, and R_nb = F R_wb F. Pure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from iauv_common.geometry import FLIP, kinematic_jacobian, quaternion_to_matrix, roll_pitch_yaw, wrap_angle
from numpy.typing import NDArray

from iauv_control.pid import PidGains, VectorPid
from iauv_control.thruster_allocation import ThrusterAllocation

Array = NDArray[np.float64]


@dataclass(frozen=True)
class VehicleState:
    """Pose in world (ENU) and twist in base_link (FLU), as on navigation/odom."""

    position: Array
    orientation: Array  # quaternion (x, y, z, w)
    linear_velocity: Array
    angular_velocity: Array

    def ned(self) -> tuple[Array, Array]:
        """eta = [x, y, z, phi, theta, psi] in world_ned and nu = [u, v, w, p, q, r] in base_link_frd."""
        rotation = FLIP @ quaternion_to_matrix(self.orientation) @ FLIP
        eta = np.concatenate([FLIP @ self.position, roll_pitch_yaw(rotation)])
        nu = np.concatenate([FLIP @ self.linear_velocity, FLIP @ self.angular_velocity])
        return eta, nu


@dataclass(frozen=True)
class RestoringForces:
    """The vehicle's hydrostatics for the g(eta) compensation of eq 34 (Fossen 2011, eq 4.6)."""

    weight: float  # W = m g [N]
    buoyancy: float  # B = rho V g [N]
    centre_of_gravity: Array  # r_g in base_link_frd [m]
    centre_of_buoyancy: Array  # r_b in base_link_frd [m]

    def g(self, euler: Array) -> Array:
        """Restoring forces and moments g(eta) in base_link_frd (they enter M nu' + ... + g(eta) = tau)."""
        phi, theta, _ = euler
        w, b = self.weight, self.buoyancy
        xg, yg, zg = self.centre_of_gravity
        xb, yb, zb = self.centre_of_buoyancy
        sth, cth, sph, cph = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
        return np.array(
            [
                (w - b) * sth,
                -(w - b) * cth * sph,
                -(w - b) * cth * cph,
                -(yg * w - yb * b) * cth * cph + (zg * w - zb * b) * cth * sph,
                (zg * w - zb * b) * sth + (xg * w - xb * b) * cth * cph,
                -(xg * w - xb * b) * cth * sph - (yg * w - yb * b) * sth,
            ]
        )


class VehicleController:
    """eq 35: tau_PID = Kp e + Kd de/dt + Ki int e on e = eta_d - eta; eq 34: u = J^T tau_PID + g(eta);
    eq 33: S = H^+ u. The paper writes J_b^n tau_PID; generalized forces map with the transpose of the
    velocity Jacobian (eta' = J nu, so tau_body = J^T tau_eta; Fossen 2011, eq 12.96).
    """

    def __init__(self, gains: PidGains, restoring: RestoringForces, allocation: ThrusterAllocation) -> None:
        self.pid = VectorPid(gains)
        self.restoring = restoring
        self.allocation = allocation
        self.saturated = False

    def update(
        self, state: VehicleState, reference: VehicleState, dt: float, payload: Array | None = None
    ) -> tuple[Array, Array]:
        """Thrusts [N] and the body wrench asked for [N, N m] (FLU) for one control period `dt` [s].

        `payload` is the wrench the arm's weight in water exerts on the vehicle [N, N m] (base_link, FLU,
        about its origin; RobotModel.payload_weight_in_water), countered beside g(eta) in eq 34; None
        leaves it to the integral action, as the paper does."""
        eta, nu = state.ned()
        eta_d, nu_d = reference.ned()
        jacobian = kinematic_jacobian(eta[3:])
        error = eta_d - eta
        error[3:] = wrap_angle(error[3:])
        error_rate = kinematic_jacobian(eta_d[3:]) @ nu_d - jacobian @ nu
        tau_eta = self.pid.update(error, error_rate, dt)
        wrench_frd = jacobian.T @ tau_eta + self.restoring.g(eta[3:])
        if payload is not None:
            wrench_frd -= np.concatenate([FLIP @ payload[:3], FLIP @ payload[3:]])
        wrench = np.concatenate([FLIP @ wrench_frd[:3], FLIP @ wrench_frd[3:]])
        thrust, self.saturated = self.allocation.allocate(wrench)
        return thrust, wrench
