# Harder perception (issue 15, target 4) with the grip's balance on and the arm's joint PIDs at 2 Hz
# (arm.joint_bandwidth 2.0 instead of 1.5; the gains from the whole M(q), the default since fdcc5f0):
# the same 40 missions as campaigns/perception_balanced.yaml. With the gains from M(q) at 1.5 Hz the
# flange lagged its reference 3-5 cm while the hand descended onto a turned object and some grasps closed
# off its axis (docs/results.md, "The grip's balance"). 40 missions, some 35 minutes with 2 workers on
# 2 cores.
# `scripts/iauv campaign campaigns/perception_balanced_2hz.yaml`
name: perception_balanced_2hz
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4]
draws:
  count: 10
  seed: 25
  object_offset_x: [-0.1, 0.1]
  object_offset_y: [-0.1, 0.1]
  object_yaw: [-0.7853981633974483, 0.7853981633974483]
config:
  parameters:
    simulator:
      sensors:
        camera: {pixel_noise_sigma: 5.0, attenuation: true}
    control:
      gripper: {balance_floor: 0.65}
      arm: {joint_bandwidth: 2.0}
