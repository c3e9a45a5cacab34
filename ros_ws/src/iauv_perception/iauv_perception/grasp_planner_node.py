"""Grasp planner node: the grasp is planned once in the object frame (paper: "executed a priori",
since the object's shape is known) and published latched on grasp/plan_object; every pose estimate
re-publishes it, transformed into the estimate's frame, on grasp/plan."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import Point, PoseWithCovarianceStamped, Vector3
from rclpy.node import Node

from iauv_control.ros_support import (
    LATCHED,
    RELIABLE,
    declare_defaults,
    load_defaults,
    quaternion_of,
    run_node,
    vector_of,
)
from iauv_msgs.msg import GraspContact, GraspPlan
from iauv_perception.grasp_planner import PlannerConfig, plan_grasp
from iauv_perception.surfaces import cylinder, sphere

FINGERS = ["finger_1", "finger_2", "finger_3"]


class GraspPlanner(Node):
    def __init__(self, **node_options: object) -> None:
        super().__init__("grasp_planner", namespace="iauv", **node_options)
        obj = declare_defaults(self, load_defaults("iauv_perception", "object"))["object"]
        planner = declare_defaults(self, {"planner": load_defaults("iauv_perception", "perception")["planner"]})[
            "planner"
        ]
        shape = str(obj["shape"])
        if shape == "cylinder":
            surface = cylinder(
                float(obj["radius"]),
                float(obj["length"]),
                int(planner["cylinder_around"]),
                int(planner["cylinder_along"]),
                int(planner["cylinder_cap_points"]),
            )
        elif shape == "sphere":
            surface = sphere(float(obj["radius"]), int(planner["sphere_points"]))
        else:
            raise ValueError(f"object.shape must be cylinder or sphere, got {shape!r}")
        config = PlannerConfig(
            float(planner["k_cm"]),
            float(planner["k_a"]),
            float(planner["k_e"]),
            float(planner["k_beta"]),
            float(planner["threshold"]),
            int(planner["max_iterations"]),
            float(planner["safety_distance"]),
        )
        initial = np.asarray(planner["initial_candidates"], dtype=float).reshape(3, 3)
        self.plan = plan_grasp(surface, initial, config=config)
        self.template = GraspPlan(
            surface=shape,
            surface_points=len(surface.points),
            q1=self.plan.q1,
            q2=self.plan.q2,
            q3=self.plan.q3,
            converged=self.plan.converged,
            iterations=self.plan.iterations,
            max_iterations=config.max_iterations,
            threshold=config.threshold,
            safety_distance=config.safety_distance,
            planning_time=self.plan.planning_time,
        )
        log = self.get_logger().info if self.plan.converged else self.get_logger().warning
        log(
            f"grasp planned in {self.plan.planning_time * 1e3:.1f} ms, {self.plan.iterations} iterations: "
            f"Q1 {self.plan.q1:.4f}, Q2 {self.plan.q2 * 1e4:.2f} cm^2, Q3 {self.plan.q3 * 1e3:.2f} mm, "
            f"{'converged' if self.plan.converged else 'NOT converged'}"
        )
        self.object_pub = self.create_publisher(GraspPlan, "grasp/plan_object", LATCHED)
        self.plan_pub = self.create_publisher(GraspPlan, "grasp/plan", RELIABLE)
        self.object_pub.publish(self.message("object", pin.SE3.Identity()))
        self.create_subscription(PoseWithCovarianceStamped, "perception/object_pose", self.on_pose, RELIABLE)

    def message(self, frame: str, pose: pin.SE3, stamp: object = None) -> GraspPlan:
        plan = GraspPlan()
        for field in (
            "surface",
            "surface_points",
            "q1",
            "q2",
            "q3",
            "converged",
            "iterations",
            "max_iterations",
            "threshold",
            "safety_distance",
            "planning_time",
        ):
            setattr(plan, field, getattr(self.template, field))
        plan.header.frame_id = frame
        if stamp is not None:
            plan.header.stamp = stamp
        for finger, position, normal, force in zip(
            FINGERS, self.plan.positions, self.plan.normals, self.plan.virtual_forces, strict=True
        ):
            p, n = pose.act(position), pose.rotation @ normal
            plan.contacts.append(
                GraspContact(
                    finger=finger,
                    position=Point(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                    normal=Vector3(x=float(n[0]), y=float(n[1]), z=float(n[2])),
                    virtual_force=float(force),
                )
            )
        t, q = pose.translation, pin.Quaternion(pose.rotation).coeffs()
        plan.object_pose.position.x, plan.object_pose.position.y, plan.object_pose.position.z = (float(v) for v in t)
        o = plan.object_pose.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in q)
        return plan

    def on_pose(self, message: PoseWithCovarianceStamped) -> None:
        pose = message.pose.pose
        q = quaternion_of(pose.orientation)
        placement = pin.SE3(pin.Quaternion(q[3], q[0], q[1], q[2]).toRotationMatrix(), vector_of(pose.position))
        self.plan_pub.publish(self.message(message.header.frame_id, placement, message.header.stamp))


def main(args: list[str] | None = None) -> None:
    run_node(GraspPlanner, args)
