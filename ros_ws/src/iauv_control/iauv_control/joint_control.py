"""The arm's seven joint PIDs (eq 32), with gains scaled by the joint-space inertia. Pure."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class JointPidGains:
    bandwidth: float  # closed-loop natural frequency [Hz]
    damping_ratio: float  # [-]
    integral_ratio: float  # ki = kp * omega * ratio [-]
    integral_limit: float  # torque the integral may hold [N m]
    armature: float  # reflected rotor inertia added to M_ii [kg m^2]
    inertia_floor: tuple[float, ...] = (0.0,) * 7  # per joint, the least inertia the gains assume [kg m^2]


class JointPid:
    """tau = K_pa e + K_da (qdot_r - qdot) + K_ia int(e) (eq 32), per joint, with
    K_pa = J w^2, K_da = 2 zeta J w, K_ia = ratio K_pa w for J = max(M_ii(q) + armature, floor), and
    the torque clipped to the drives' saturation. The floor keeps a joint that moves little inertia (the
    wrist roll) stiff enough against the load it holds (the grasped object hangs off its axis)."""

    def __init__(self, gains: JointPidGains, effort_limit: Array, period: float) -> None:
        if not gains.bandwidth > 0.0 or not gains.damping_ratio > 0.0 or not period > 0.0:
            raise ValueError("bandwidth, damping ratio and period must be positive")
        self.gains, self.effort_limit, self.period = gains, np.asarray(effort_limit, dtype=float), period
        self.integral = np.zeros(len(self.effort_limit))

    def effort(self, inertia: Array, error: Array, rate_error: Array, feedforward: Array | None = None) -> Array:
        """Joint torques [N m] from M_ii [kg m^2], e = q_r - q [rad] and qdot_r - qdot [rad/s], plus an
        optional feedforward torque [N m] (the reference's inertial torque M(q) qddot_r)."""
        g = self.gains
        j = np.maximum(np.asarray(inertia, dtype=float) + g.armature, np.asarray(g.inertia_floor, dtype=float))
        omega = 2.0 * np.pi * g.bandwidth
        kp, kd = j * omega**2, 2.0 * g.damping_ratio * j * omega
        ki = g.integral_ratio * kp * omega
        bound = g.integral_limit / ki if g.integral_ratio > 0.0 else np.zeros_like(kp)
        self.integral = np.clip(self.integral + error * self.period, -bound, bound)
        torque = kp * error + kd * rate_error + ki * self.integral
        if feedforward is not None:
            torque = torque + feedforward
        return np.clip(torque, -self.effort_limit, self.effort_limit)
