# Harder perception (issue 15, target 4): the camera's pixel noise at 5 grey levels with the underwater
# light attenuation on, and the object anywhere within 0.1 m of its place with its yaw drawn in
# [-pi/4, pi/4], at the paper's full speed with noisy sensors: 4 mission seeds times 10 placements,
# 40 missions, some 35 minutes with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/perception.yaml`
name: perception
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
    # The paper's even grip and 1.5 Hz joints, the defaults up to 0.25 m/s when this campaign's report
    # ran; the defaults are now the grip's balance and 2 Hz joints (docs/results.md, "The grip's balance").
    control:
      gripper: {balance_floor: 1.0}
      arm: {joint_bandwidth: 1.5}
    simulator:
      sensors:
        camera: {pixel_noise_sigma: 5.0, attenuation: true}
