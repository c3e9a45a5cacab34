"""The arm's seven joint PIDs (eq 32), with gains scaled by the joint-space inertia. Pure."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
GainInertia = Literal["matrix", "diagonal"]


@dataclass(frozen=True)
class JointPidGains:
    bandwidth: float  # closed-loop natural frequency [Hz]
    damping_ratio: float  # [-]
    integral_ratio: float  # ki = kp * omega * ratio [-]
    integral_limit: float  # torque the integral may hold [N m]
    armature: float  # reflected rotor inertia added to M_ii [kg m^2]
    inertia_floor: tuple[float, ...]  # per joint, the least inertia the gains assume [kg m^2]
    inertia: GainInertia  # the gains from the whole M(q) or from its diagonal only


def gain_inertia(mass: Array, gains: JointPidGains) -> Array:
    """J of the gains [kg m^2]: M(q) plus the armature on its diagonal, each diagonal element raised to
    the joint's floor where it is below it; "diagonal" keeps only the diagonal of that.

    Args:
        mass: the arm's 7 x 7 joint-space inertia M(q) (eq 8) [kg m^2].
    """
    mass = np.asarray(mass, dtype=float)
    diagonal = np.diag(mass) + gains.armature
    raised = np.maximum(diagonal, np.asarray(gains.inertia_floor, dtype=float))
    if gains.inertia == "diagonal":
        return np.diag(raised)
    return mass + np.diag(raised - np.diag(mass))


class JointPid:
    """tau = K_pa e + K_da (qdot_r - qdot) + K_ia int(e) (eq 32) with the matrix gains K_pa = J w^2,
    K_da = 2 zeta w J and K_ia = ratio w^3 J, J = gain_inertia(M(q)), and the torque clipped to the
    drives' saturation.

    With the whole M(q) in J every mode of the joints closes at w with damping zeta (the rigid arm's
    M qddot = tau, each of its modes then obeys the designed second-order loop). With only its diagonal
    (`inertia` "diagonal", each joint's gain from its own M_ii) the coupled modes close elsewhere: at the
    rest pose between 0.9 and 7 Hz for w = 1.5 Hz, and the fastest loses its damping to one control
    period of actuation delay, which every free-running world has (tests/control/test_joint_control.py).
    The floor keeps a joint that moves little inertia (the wrist roll) stiff enough against the load it
    holds (the grasped object hangs off its axis)."""

    def __init__(self, gains: JointPidGains, effort_limit: Array, period: float) -> None:
        if not gains.bandwidth > 0.0 or not gains.damping_ratio > 0.0 or not period > 0.0:
            raise ValueError("bandwidth, damping ratio and period must be positive")
        self.gains, self.effort_limit, self.period = gains, np.asarray(effort_limit, dtype=float), period
        self.integral = np.zeros(len(self.effort_limit))

    def effort(self, mass: Array, error: Array, rate_error: Array, feedforward: Array | None = None) -> Array:
        """Joint torques [N m] from the arm's joint-space inertia M(q) (7 x 7, without the armature)
        [kg m^2], e = q_r - q [rad] and qdot_r - qdot [rad/s], plus an optional feedforward torque
        [N m] (the reference's inertial torque M(q) qddot_r). The integral of each joint is bounded so
        that its own term, ki_ii int(e_i), holds at most integral_limit."""
        g = self.gains
        j = gain_inertia(mass, g)
        own = np.diag(j)  # each joint's own inertia in J
        omega = 2.0 * np.pi * g.bandwidth
        kp, kd = own * omega**2, 2.0 * g.damping_ratio * own * omega
        ki = g.integral_ratio * kp * omega
        bound = g.integral_limit / ki if g.integral_ratio > 0.0 else np.zeros_like(kp)
        self.integral = np.clip(self.integral + error * self.period, -bound, bound)
        if g.inertia == "diagonal":
            torque = kp * error + kd * rate_error + ki * self.integral
        else:
            integral = g.integral_ratio * omega**3 * self.integral
            torque = j @ (omega**2 * error + 2.0 * g.damping_ratio * omega * rate_error + integral)
        if feedforward is not None:
            torque = torque + feedforward
        return np.clip(torque, -self.effort_limit, self.effort_limit)
