"""Validation of the commands of the contract (docs/interfaces.md, "Stack -> simulator"). Pure.

A bad command is rejected as a whole and never reaches the physics: non-finite values, a wrong
length, an unknown, missing or repeated joint name, names and efforts of different lengths.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


class Fault(enum.Enum):
    NON_FINITE = "non-finite value"
    WRONG_LENGTH = "wrong length"
    UNKNOWN_JOINT = "unknown joint name"
    MISSING_JOINT = "missing joint"
    REPEATED_JOINT = "repeated joint name"
    LENGTH_MISMATCH = "names and efforts of different lengths"


@dataclass(frozen=True)
class Verdict:
    """A valid command in the simulator's order, or the fault that rejects it."""

    values: NDArray[np.float64] | None
    fault: Fault | None
    detail: str = ""


def validate_thrust(data: Sequence[float], count: int) -> Verdict:
    """Thrusters: exactly `count` finite forces [N]."""
    if len(data) != count:
        return Verdict(None, Fault.WRONG_LENGTH, f"{len(data)} values for {count} thrusters")
    values = np.asarray(data, dtype=float)
    if not np.all(np.isfinite(values)):
        return Verdict(None, Fault.NON_FINITE, f"{values.tolist()}")
    return Verdict(values, None)


def validate_efforts(names: Sequence[str], efforts: Sequence[float], joints: Sequence[str]) -> Verdict:
    """Arm or gripper: every joint of `joints` once, by name, with a finite effort [N m]."""
    if len(names) != len(efforts):
        return Verdict(None, Fault.LENGTH_MISMATCH, f"{len(names)} names, {len(efforts)} efforts")
    unknown = [n for n in names if n not in joints]
    if unknown:
        return Verdict(None, Fault.UNKNOWN_JOINT, ", ".join(unknown))
    if len(set(names)) != len(names):
        return Verdict(None, Fault.REPEATED_JOINT, ", ".join(sorted({n for n in names if list(names).count(n) > 1})))
    if len(names) != len(joints):
        missing = [j for j in joints if j not in names]
        return Verdict(None, Fault.MISSING_JOINT if missing else Fault.WRONG_LENGTH, ", ".join(missing))
    if not all(math.isfinite(float(e)) for e in efforts):
        return Verdict(None, Fault.NON_FINITE, f"{list(efforts)}")
    order = {name: index for index, name in enumerate(names)}
    return Verdict(np.array([float(efforts[order[j]]) for j in joints]), None)
