"""Grasp planner node: the grasp is planned once in the object frame (paper: "executed a priori",
since the object's shape is known) and published latched on grasp/plan_object; every pose estimate
re-publishes it, transformed into the estimate's frame, on grasp/plan."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import PoseWithCovarianceStamped
from iauv_common import contract
from iauv_common.contract import FINGERS
from iauv_common.parameter_files import package_defaults
from iauv_common.ros.conversions import point, se3_of, set_pose_from, vector3
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import LATCHED, RELIABLE
from iauv_common.ros.spinning import run_node
from iauv_common.ros.stack_node import StackNode

from iauv_msgs.msg import GraspContact, GraspPlan
from iauv_perception.config import GraspPlannerParameters
from iauv_perception.grasp_planner import plan_grasp
from iauv_perception.surfaces import cylinder, sphere


class GraspPlanner(StackNode):
    def __init__(self, **node_options: object) -> None:
        super().__init__("grasp_planner", **node_options)
        defaults = {"planner": package_defaults("iauv_perception", "perception")["planner"]}
        config = node_config(self, GraspPlannerParameters, defaults | package_defaults("iauv_common", "object"))
        obj, planner = config.object, config.planner
        if obj.shape == "cylinder":
            surface = cylinder(
                obj.radius, obj.length, planner.cylinder_around, planner.cylinder_along, planner.cylinder_cap_points
            )
        else:
            surface = sphere(obj.radius, planner.sphere_points)
        initial = np.asarray(planner.initial_candidates, dtype=float).reshape(3, 3)
        self.plan = plan_grasp(surface, initial, planner)
        self.template = GraspPlan(
            surface=obj.shape,
            surface_points=len(surface.points),
            q1=self.plan.q1,
            q2=self.plan.q2,
            q3=self.plan.q3,
            converged=self.plan.converged,
            iterations=self.plan.iterations,
            max_iterations=planner.max_iterations,
            threshold=planner.threshold,
            safety_distance=planner.safety_distance,
            planning_time=self.plan.planning_time,
        )
        log = self.get_logger().info if self.plan.converged else self.get_logger().warning
        log(
            f"grasp planned in {self.plan.planning_time * 1e3:.1f} ms, {self.plan.iterations} iterations: "
            f"Q1 {self.plan.q1:.4f}, Q2 {self.plan.q2 * 1e4:.2f} cm^2, Q3 {self.plan.q3 * 1e3:.2f} mm, "
            f"{'converged' if self.plan.converged else 'NOT converged'}"
        )
        self.object_pub = self.create_publisher(GraspPlan, contract.GRASP_PLAN_OBJECT, LATCHED)
        self.plan_pub = self.create_publisher(GraspPlan, contract.GRASP_PLAN, RELIABLE)
        self.object_pub.publish(self.message(contract.OBJECT, pin.SE3.Identity()))
        self.create_subscription(PoseWithCovarianceStamped, contract.OBJECT_POSE, self.on_pose, RELIABLE)
        self.update_readiness()

    def message(self, frame: str, pose: pin.SE3, stamp: object = None) -> GraspPlan:
        """The plan in `frame`, the object at `pose` in it."""
        plan = GraspPlan()
        for name in GraspPlan.get_fields_and_field_types():
            if name not in ("header", "contacts", "object_pose"):
                setattr(plan, name, getattr(self.template, name))
        plan.header.frame_id = frame
        if stamp is not None:
            plan.header.stamp = stamp
        for finger, position, normal, force in zip(
            FINGERS, self.plan.positions, self.plan.normals, self.plan.virtual_forces, strict=True
        ):
            plan.contacts.append(
                GraspContact(
                    finger=finger,
                    position=point(pose.act(position)),
                    normal=vector3(pose.rotation @ normal),
                    virtual_force=float(force),
                )
            )
        set_pose_from(plan.object_pose, pose)
        return plan

    def on_pose(self, message: PoseWithCovarianceStamped) -> None:
        self.plan_pub.publish(self.message(message.header.frame_id, se3_of(message.pose.pose), message.header.stamp))


def main(args: list[str] | None = None) -> None:
    run_node(GraspPlanner, args, "grasp_planner")
