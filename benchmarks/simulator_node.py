"""The simulator node against the bare physics, and the camera's render time.

Issue targets: with nothing else running, the node's real-time factor within 20% of the bare physics
(same scenario, same integrator), one camera frame in <= 10 ms. The node free-runs (realtime stepping
with an unbounded factor, no controller to wait for) publishing every sensor, ground truth and markers.
"""

from __future__ import annotations

import time

import numpy as np

from iauv_sim.physics.model import IAUVModel
from iauv_sim.scenario import build_scenario, place_initial_state
from tests.support.configuration import object_model, robot, simulator
from tests.support.ros_harness import harness

SIMULATED = 5.0  # [s]


def bare_physics(step: float) -> float:
    settings = simulator(physics={"step": step})
    obj = object_model()
    scenario = build_scenario(settings.scenario, settings.physics, obj)
    model = IAUVModel(robot(), obj, scenario.physics)
    place_initial_state(model, scenario)
    model.advance(0.5)
    start = time.perf_counter()
    for _ in range(round(SIMULATED / 0.01)):
        model.advance(0.01)
    return SIMULATED / (time.perf_counter() - start)


def node(step: float) -> tuple[float, list[float]]:
    with harness() as h:
        simulator = h.simulator(stepping="realtime", realtime_factor=1e6, **{"physics.step": step})
        simulator.run(until=0.5)
        start = time.perf_counter()
        simulator.run(until=0.5 + SIMULATED)
        rtf = SIMULATED / (time.perf_counter() - start)
        renders = []
        scene, rng = simulator.camera_scene(), np.random.default_rng(0)
        for _ in range(50):
            start = time.perf_counter()
            simulator.renderer.render(scene, rng)
            renders.append(time.perf_counter() - start)
        return rtf, renders


def run() -> dict[str, float]:
    """Best of three interleaved runs of each (this machine's load varies from run to run)."""
    figures: dict[str, float] = {}
    for label, step in (("reference, ode5 1e-4 s", 1e-4), ("missions, ode5 5e-4 s", 5e-4)):
        bare, rtf, renders = 0.0, 0.0, []
        for _ in range(3):
            bare = max(bare, bare_physics(step))
            node_rtf, node_renders = node(step)
            rtf = max(rtf, node_rtf)
            renders += node_renders
        figures[f"bare physics RTF, {label} [x]"] = bare
        figures[f"node RTF, {label} [x]"] = rtf
        figures[f"node / bare physics, {label} [-]"] = rtf / bare
    figures["camera frame render, mean [ms]"] = 1e3 * float(np.mean(renders))
    figures["camera frame render, max [ms]"] = 1e3 * float(np.max(renders))
    return figures
