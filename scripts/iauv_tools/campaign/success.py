"""Whether a campaign's run succeeded, judged in the world from its metrics (issue 15): the mission
COMPLETED, the object is held at the end and at least the sequencer's `phases.lifted_height` (5 cm)
above where it lay, the vehicle's forward speed never fell below 90% of cruise after the acceleration
(the paper's "never stops nor slows down"), and the fingertip forces stayed within their limit. The
sequencer's COMPLETED alone is not success: it judges the lift from the stack's own estimates at one
moment, and an object can slip out of the hand after it."""

from __future__ import annotations

from typing import Any

from iauv_common.parameter_files import package_defaults

LIFTED_HEIGHT = package_defaults("iauv_mission", "sequencer")["phases"]["lifted_height"]  # [m]
MIN_SPEED_RATIO = 0.9  # of the cruise speed, after the acceleration


def shortfalls(outcome: str | None, metrics: dict[str, Any]) -> list[str]:
    """What keeps a run from success, in words; empty when it succeeded."""
    if outcome != "COMPLETED":
        return [f"ended {outcome or 'without an outcome'}"]
    if not metrics:
        return ["no metrics (no bag to judge it from)"]
    grasp, vehicle = metrics.get("grasp", {}), metrics.get("vehicle", {})
    found = []
    if not grasp.get("held_at_end"):
        found.append("not held at the end")
    lift = grasp.get("lift_at_end")
    if lift is None or not lift >= LIFTED_HEIGHT:
        found.append(f"lifted {100 * lift:.1f} cm < {100 * LIFTED_HEIGHT:.0f} cm" if lift is not None else "no lift")
    ratio = vehicle.get("min_speed_ratio")
    if ratio is None or not ratio >= MIN_SPEED_RATIO:
        found.append(f"forward speed {ratio:.0%} of cruise" if ratio is not None else "no forward speed")
    if not grasp.get("within_force_limit", False):
        found.append("fingertip force over the limit")
    return found
