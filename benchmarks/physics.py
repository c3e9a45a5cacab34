"""Real-time factor of the full multibody model: vehicle, arm, hand closed on the object, object on the
floor (issue target: RTF >= 1.0 at the reference configuration, ode5 at 1e-4 s, on one core)."""

from __future__ import annotations

import resource
import time

from tests.support.physics import grasp_model

SIMULATED = 5.0  # [s]
TICK = 0.01  # stub controller period [s]


def real_time_factor(scheme: str, step: float) -> tuple[float, int]:
    model, scenario = grasp_model(scheme=scheme, step=step)
    scenario.run(0.2)  # settle the grasp
    start = time.perf_counter()
    scenario.run(SIMULATED, TICK)
    elapsed = time.perf_counter() - start
    contacts = sum(1 for c in model.contacts() if c.body_b == "object")
    return SIMULATED / elapsed, contacts


def run() -> dict[str, float]:
    reference, reference_contacts = real_time_factor("dormand_prince5", 1e-4)
    fast, fast_contacts = real_time_factor("dormand_prince5", 5e-4)
    return {
        "physics RTF, reference (ode5, 1e-4 s) [x]": reference,
        "physics RTF, missions (ode5, 5e-4 s) [x]": fast,
        "fingertips on the object at the end, reference [of 3]": float(reference_contacts),
        "fingertips on the object at the end, missions [of 3]": float(fast_contacts),
        "peak resident memory [MiB]": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }
