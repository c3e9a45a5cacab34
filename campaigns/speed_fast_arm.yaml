# Above the paper's speed with a faster arm (issue 15, target 2): 40 noisy seeds at 0.40 m/s with the
# joint PIDs' bandwidth 2.0 Hz instead of 1.5 (arm.joint_bandwidth) and the CLIK's joint speed limit
# 1.9 rad/s instead of 1.5 (arm.max_joint_speed, under the drives' 2 rad/s). At 0.40 m/s the hand has
# 0.6 times the time over the object it has at 0.25 m/s; with the default arm the wrist's reference
# sat at its speed limit through a quarter of the positioning and the grasp timed out (seed 1,
# docs/results.md, "Above the paper's speed"). The faster arm is now the default above
# reference.grasp_design_speed (control.yaml's above_design_speed), with the grip's balance and a
# higher safety height: this campaign keeps the paper's even grip and safety height. 40 missions, some 40 minutes with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/speed_fast_arm.yaml`
name: speed_fast_arm
grid:
  speed: [0.4]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
config:
  parameters:
    control:
      above_design_speed: {joint_bandwidth: 2.0, max_joint_speed: 1.9, balance_floor: 1.0, safety_height: 0.05}
