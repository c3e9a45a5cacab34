"""Parallel force/position regulation of one finger (eqs 24-27, after Chiaverini, Siciliano & Villani 1994).

u = B y + n + J^T h_e                                                             (eq 24)
y = J^-1 M_df^-1 (M_df Xdd_d + K_df Xd~ + K_pf X~ + X_f - M_df Jdot qdot)         (eq 25)
X_f = C_f f~,  C_f = K_ff + K_if int dtau                                         (eqs 26-27)
with X~ = X_d - X the fingertip position error in the finger's plane, f~ = f_d - f_e the force error
along the approach axis, h_e the force the fingertip exerts on the object (minus the sensed force).
The force action runs only in contact; the desired force never exceeds the force limit, and the
commanded torques are saturated. Pure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from iauv_common.robot_model import FingerGeometry
from numpy.typing import NDArray

from iauv_control import finger_kinematics as fk

Array = NDArray[np.float64]


@dataclass(frozen=True)
class FingerGains:
    apparent_mass: float  # M_df [kg]
    stiffness: float  # K_pf [N/m]
    damping: float  # K_df [N s/m]
    force_proportional: float  # K_ff [-]
    force_integral: float  # K_if [1/s]
    force_limit: float  # never command more contact force than this [N]
    contact_threshold: float  # sensed force that means contact [N]
    torque_limit: float  # [N m]


@dataclass(frozen=True)
class FingerCommand:
    torque: Array  # [N m] theta8, theta9
    force_measured: float  # f_e [N]
    in_contact: bool


class FingerForceController:
    def __init__(self, geometry: FingerGeometry, gains: FingerGains) -> None:
        self.geometry = geometry
        self.gains = gains
        self.force_integral = 0.0

    def reset(self) -> None:
        self.force_integral = 0.0

    def update(
        self,
        q: Array,
        qdot: Array,
        inertia: Array,
        bias: Array,
        target: Array,
        target_velocity: Array,
        target_acceleration: Array,
        approach: Array,
        force_setpoint: float,
        sensed_force: Array,
        dt: float,
    ) -> FingerCommand:
        """Joint torques for one period.

        Args:
            q, qdot: joint angles [rad] and rates [rad/s] of theta8, theta9.
            inertia: B(q), 2x2 [kg m^2]; bias: n(q, qdot), 2 [N m].
            target, target_velocity, target_acceleration: X_d and its derivatives in the finger's plane
                [m, m/s, m/s^2].
            approach: unit approach axis of the desired fingertip frame, in the plane.
            force_setpoint: f_d along the approach [N] (clamped to the force limit).
            sensed_force: contact force on the fingertip, in the finger's plane [N].
            dt: period [s].
        """
        g, k = self.geometry, self.gains
        position = fk.fingertip_position(q, g)
        jac = fk.jacobian(q, g)
        velocity = jac @ qdot
        h_e = -np.asarray(sensed_force, dtype=float)  # what the finger exerts on the object
        f_e = float(h_e @ approach)
        in_contact = float(np.linalg.norm(sensed_force)) > k.contact_threshold
        x_f = np.zeros(2)
        if in_contact:
            error = min(force_setpoint, k.force_limit) - f_e
            self.force_integral += error * dt
            # anti-windup: the integral alone never asks for more than the force limit
            bound = k.force_limit / max(k.force_integral, 1e-12)
            self.force_integral = float(np.clip(self.force_integral, -bound, bound))
            x_f = (k.force_proportional * error + k.force_integral * self.force_integral) * approach
        else:
            self.force_integral = 0.0
        m = k.apparent_mass
        command = (
            m * np.asarray(target_acceleration)
            + k.damping * (np.asarray(target_velocity) - velocity)
            + k.stiffness * (np.asarray(target) - position)
            + x_f
            - m * fk.jacobian_rate_times_velocity(q, qdot, g)
        ) / m
        # J^-1 by damped least squares near the straight finger
        y = jac.T @ np.linalg.solve(jac @ jac.T + 1e-6 * np.eye(2), command)
        torque = inertia @ y + bias + jac.T @ h_e
        return FingerCommand(np.clip(torque, -k.torque_limit, k.torque_limit), f_e, in_contact)
