"""iauv_sim.commands: the validation of the contract's commands."""

from __future__ import annotations

import pytest

from iauv_sim.commands import Fault, validate_efforts, validate_thrust

JOINTS = ("a", "b", "c")


def test_valid_commands_are_reordered_to_the_simulators_order() -> None:
    verdict = validate_efforts(["c", "a", "b"], [3.0, 1.0, 2.0], JOINTS)
    assert verdict.fault is None and verdict.values.tolist() == [1.0, 2.0, 3.0]
    assert validate_thrust([1.0] * 6, 6).values.tolist() == [1.0] * 6


@pytest.mark.parametrize(
    ("names", "efforts", "fault"),
    [
        (["a", "b", "c"], [1.0, float("nan"), 0.0], Fault.NON_FINITE),
        (["a", "b", "c"], [1.0, float("inf"), 0.0], Fault.NON_FINITE),
        (["a", "b", "x"], [1.0, 2.0, 3.0], Fault.UNKNOWN_JOINT),
        (["a", "b"], [1.0, 2.0], Fault.MISSING_JOINT),
        (["a", "a", "b"], [1.0, 2.0, 3.0], Fault.REPEATED_JOINT),
        (["a", "b", "c"], [1.0, 2.0], Fault.LENGTH_MISMATCH),
    ],
)
def test_bad_effort_commands_are_rejected_with_their_fault(names, efforts, fault) -> None:
    verdict = validate_efforts(names, efforts, JOINTS)
    assert verdict.values is None and verdict.fault is fault


def test_bad_thrust_commands_are_rejected() -> None:
    assert validate_thrust([1.0] * 5, 6).fault is Fault.WRONG_LENGTH
    assert validate_thrust([1.0] * 5 + [float("nan")], 6).fault is Fault.NON_FINITE
