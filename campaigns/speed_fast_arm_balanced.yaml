# campaigns/speed_fast_arm.yaml's 40 missions at 0.40 m/s with the grip's balance on (gripper.balance_floor
# 0.65, docs/results.md, "The grip's balance"): with the faster arm alone the hand aligned in time and
# the failures were grasps slipping in the lift (4 of its first 12 runs). The default above
# reference.grasp_design_speed (control.yaml's above_design_speed) is this with a higher safety
# height; the spec names its settings so that its report stays reproducible. 40 missions, some 40 minutes with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/speed_fast_arm_balanced.yaml`
name: speed_fast_arm_balanced
grid:
  speed: [0.4]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
config:
  parameters:
    control:
      above_design_speed: {joint_bandwidth: 2.0, max_joint_speed: 1.9, balance_floor: 0.65, safety_height: 0.05}
