# Better eyes (issue 15, target 6) with the markers spread wider and a sharper camera: campaigns/eyes_spread.yaml's
# 40 missions (its markers, its 50 degree field of view) with 1280 x 960 pixels instead of 640 x 480, so
# twice as many on the object in each direction (focal length 1373 px against 686 and the default's 457).
# On renders 1.6-2.1 m away, as far as a mission's estimates come from, the median error of an estimate is
# 3.3 mm against 26 mm with the default markers and camera (tests/perception/test_pose_on_rendered_images.py).
# An image is four times the bytes (3.7 MB), so a bag holds about 38 MB per second of sim time (seed 1:
# 916 MB over 24.1 s); rendering a frame took 5.6 times the CPU and finding its pose twice (docs/results.md,
# "Better eyes"). 40 missions, 50 minutes with 2 workers on 2 cores beside the test suite.
# `scripts/iauv campaign campaigns/eyes_spread_1280x960.yaml`
name: eyes_spread_1280x960
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
config:
  parameters:
    # The paper's even grip and 1.5 Hz joints, the defaults up to 0.25 m/s when this campaign's report
    # ran; the defaults are now the grip's balance and 2 Hz joints (docs/results.md, "The grip's balance").
    control:
      gripper: {balance_floor: 1.0}
      arm: {joint_bandwidth: 1.5}
    object:
      object:
        markers:
          # [x, y, z] triples [m], object frame, in object.yaml's order of names
          positions: [0.019, 0.0, 0.03,
                      0.0, 0.019, 0.03,
                      -0.019, 0.0, 0.03,
                      0.0, -0.019, 0.03,
                      0.0176777, 0.0176777, -0.015,
                      -0.0176777, 0.0176777, -0.015,
                      -0.0176777, -0.0176777, -0.015,
                      0.0176777, -0.0176777, -0.015]
    simulator:
      sensors:
        camera: {horizontal_fov: 0.8726646259971648, width: 1280, height: 960}   # [rad] 50 deg, [px]
  mission:
    bag_rate: 38.0   # [MB per s of sim time] for the free-space check (config/mission.yaml): seed 1 916 MB in 24.1 s
