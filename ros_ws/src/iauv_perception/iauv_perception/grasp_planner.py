"""The virtual-force grasp planner (paper, section "Grasp planning", eqs 38-42, Figures 20-25). Pure.

On a discretised surface, three candidate contacts are pushed by a virtual force
    f_v^i = f_cm + f_a^i + f_e^i + f_beta^i                                            (eq 41)
  f_cm = k_cm (c_m - c_m^p): brings the grasp plane Pi through the centre of mass;
  f_a^i = k_a (p_i - c_m^p) / |p_i - c_m^p|: enlarges the grasp polygon;
  f_e^i = k_e (theta_i - 2 pi / m) t_i: makes it equilateral (theta_i the angle at c_m^p from p_i to
          the next contact, t_i on Pi, normal to c_m^p - p_i and pointing towards the next contact);
  f_beta^i = -k_beta beta (h_i / max_j |h_j|) n_n: aligns the plane's normal n_n with the object's
          axis z_c (beta the angle between them), along -n_n for contacts above c_m^p along z_c and +n_n
          below (h_i = (p_i - c_m^p) . z_c). The paper gives this direction rule; its magnitude is lost in
          the text. k_beta beta on the highest and lowest contacts beats f_a, whose component along z_c
          tilts the plane (a tilted section of a cylinder is larger), and the linear scaling makes it fade
          for a contact at mid-height, whose sign would otherwise flip from step to step.
Its tangential part f_vt^i = f_v^i - (f_v^i . n_i) n_i (eq 42) moves each candidate to the nearest
surface point in that direction, unless |f_vt^i| is below the threshold alpha; one candidate moves per
iteration, the one pushed hardest (moving the three at once on a grid makes them oscillate around the
optimum). The candidates are kept
a safety distance off the surface during the iterations, and put on it at the end. Quality indices:
Q1 (eq 38), the normalised deviation of the polygon's internal angles from the regular polygon's;
Q2 (eq 39), its area; Q3 (eq 40), the distance of the centre of mass from the grasp plane.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from iauv_perception.config import Planner
from iauv_perception.surfaces import Surface

Array = NDArray[np.float64]
ORIGIN = np.zeros(3)  # read-only defaults: the object frame's origin and axis
Z_AXIS = np.array([0.0, 0.0, 1.0])
ORIGIN.setflags(write=False)
Z_AXIS.setflags(write=False)
CONTACTS = 3


@dataclass(frozen=True)
class GraspPlan:
    indices: list[int]
    positions: Array  # (3, 3) contacts on the surface, object frame [m]
    normals: Array  # (3, 3)
    virtual_forces: Array  # |f_vt^i| at the end [N]
    q1: float
    q2: float  # [m^2]
    q3: float  # [m]
    converged: bool
    iterations: int
    planning_time: float  # [s]


def plane_normal(points: Array, axis: Array) -> Array:
    normal = np.cross(points[1] - points[0], points[2] - points[0])
    normal /= np.linalg.norm(normal)
    return normal if normal @ axis >= 0.0 else -normal


def counter_clockwise(points: Array, normal: Array) -> list[int]:
    centre = points.mean(axis=0)
    u = points[0] - centre
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    return list(np.argsort([math.atan2((p - centre) @ v, (p - centre) @ u) % (2 * math.pi) for p in points]))


def quality(points: Array, centre_of_mass: Array, axis: Array) -> tuple[float, float, float]:
    """Q1, Q2, Q3 of eqs 38-40 for a triangle of contacts."""
    normal = plane_normal(points, axis)
    internal = []
    for i in range(CONTACTS):
        a, b = points[(i + 1) % CONTACTS] - points[i], points[(i + 2) % CONTACTS] - points[i]
        internal.append(math.acos(max(-1.0, min(1.0, a @ b / (np.linalg.norm(a) * np.linalg.norm(b))))))
    regular = (CONTACTS - 2) * math.pi / CONTACTS
    degenerate = 2.0 * regular + (math.pi - regular)  # angles 0, 0, pi: the most ill-conditioned triangle
    q1 = sum(abs(angle - regular) for angle in internal) / degenerate
    q2 = 0.5 * float(np.linalg.norm(np.cross(points[1] - points[0], points[2] - points[0])))
    q3 = abs(float((centre_of_mass - points[0]) @ normal))
    return q1, q2, q3


def virtual_forces(points: Array, normals: Array, centre_of_mass: Array, axis: Array, c: Planner) -> Array:
    """f_v^i of eq 41 for three candidates (in counter-clockwise order about the plane's normal)."""
    n_n = plane_normal(points, axis)
    projection = centre_of_mass - ((centre_of_mass - points[0]) @ n_n) * n_n
    f_cm = c.k_cm * (centre_of_mass - projection)
    beta = math.acos(max(-1.0, min(1.0, float(n_n @ axis))))
    heights = (points - projection) @ axis
    highest = max(float(np.max(np.abs(heights))), 1e-12)
    forces = np.zeros((CONTACTS, 3))
    for i in range(CONTACTS):
        j = (i + 1) % CONTACTS
        r_i, r_j = points[i] - projection, points[j] - projection
        radial = r_i / np.linalg.norm(r_i)
        theta = math.atan2(float(np.cross(r_i, r_j) @ n_n), float(r_i @ r_j)) % (2.0 * math.pi)
        tangent = np.cross(n_n, radial)  # on Pi, normal to c_m^p - p_i, towards p_j (counter-clockwise)
        f_e = c.k_e * (theta - 2.0 * math.pi / CONTACTS) * tangent
        f_beta = -c.k_beta * beta * (heights[i] / highest) * n_n
        forces[i] = f_cm + c.k_a * radial + f_e + f_beta
    return forces


def step_towards(surface: Surface, index: int, direction: Array, cone: float) -> int:
    """The surface point nearest to point `index` within `cone` of `direction` (among its neighbours)."""
    neighbours = surface.neighbours[index]
    offsets = surface.points[neighbours] - surface.points[index]
    distances = np.linalg.norm(offsets, axis=1)
    cosines = (offsets @ (direction / np.linalg.norm(direction))) / distances
    candidates = np.where(cosines >= math.cos(cone))[0]
    if candidates.size == 0:
        return index
    return int(neighbours[candidates[np.argmin(distances[candidates])]])


def plan_grasp(
    surface: Surface,
    initial: Array,
    config: Planner,
    centre_of_mass: Array = ORIGIN,
    axis: Array = Z_AXIS,
) -> GraspPlan:
    """Run the planner from three initial candidate points (object frame; the nearest surface points
    are taken)."""
    start = time.perf_counter()
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    indices = [int(np.argmin(np.linalg.norm(surface.points - p, axis=1))) for p in np.asarray(initial, dtype=float)]
    if len(set(indices)) != CONTACTS:
        raise ValueError("the initial candidates must be three distinct surface points")
    converged, iterations = False, 0
    tangential = np.zeros(CONTACTS)
    for iterations in range(1, config.max_iterations + 1):  # noqa: B007
        offset = surface.points[indices] + config.safety_distance * surface.normals[indices]
        normals = surface.normals[indices]
        order = counter_clockwise(offset, plane_normal(offset, axis))
        forces = np.empty((CONTACTS, 3))
        forces[order] = virtual_forces(offset[order], normals[order], centre_of_mass, axis, config)
        f_t = forces - np.sum(forces * normals, axis=1, keepdims=True) * normals  # eq 42
        tangential = np.linalg.norm(f_t, axis=1)
        moved = False
        # The candidate pushed hardest moves first; if it cannot, the next one (moving the three at once
        # on a grid makes them oscillate around the optimum).
        for i in np.argsort(-tangential):
            if tangential[i] < config.threshold:
                break
            new = step_towards(surface, indices[i], f_t[i], config.direction_cone)
            if new != indices[i] and new not in indices:
                indices[i] = new
                moved = True
                break
        if not moved:
            converged = bool(np.all(tangential < config.threshold))
            break
    order = counter_clockwise(surface.points[indices], plane_normal(surface.points[indices], axis))
    indices = [indices[k] for k in order]
    positions, normals = surface.points[indices], surface.normals[indices]
    final = virtual_forces(positions, normals, centre_of_mass, axis, config)
    virtual = np.array([np.linalg.norm(f - (f @ n) * n) for f, n in zip(final, normals, strict=True)])
    q1, q2, q3 = quality(positions, centre_of_mass, axis)
    return GraspPlan(
        indices,
        positions,
        normals,
        virtual,
        q1,
        q2,
        q3,
        converged and bool(np.all(virtual < config.threshold)),
        iterations,
        time.perf_counter() - start,
    )
