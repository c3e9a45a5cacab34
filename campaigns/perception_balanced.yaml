# Harder perception (issue 15, target 4) with the grip's balance on (gripper.balance_floor 0.65,
# iauv_control.grip_balance): the same 40 missions as campaigns/perception.yaml, whose failures were
# grasps that closed off the object's axis and came apart in the lift or the carry. 40 missions, some
# 35 minutes with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/perception_balanced.yaml`
name: perception_balanced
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
      arm: {joint_bandwidth: 1.5}   # the default when this campaign's report ran (2 Hz now)
