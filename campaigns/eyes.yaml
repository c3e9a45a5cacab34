# Better eyes (issue 15, target 6: over a mission's pose estimates median <= 5 mm, p95 <= 20 mm,
# <= 2 degrees), the default camera and markers: the paper's full speed, 40 noisy seeds, nothing else
# changed, so that campaigns/eyes_spread.yaml compares run by run. Each run's results row carries the
# figures (pose_error_median, pose_error_p95, pose_angle_error_median from metrics.json). 40 missions,
# some 25 minutes with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/eyes.yaml`
name: eyes
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
# The paper's even grip and 1.5 Hz joints, the defaults up to 0.25 m/s when this campaign's report
# ran; the defaults are now the grip's balance and 2 Hz joints (docs/results.md, "The grip's balance").
config:
  parameters:
    control:
      gripper: {balance_floor: 1.0}
      arm: {joint_bandwidth: 1.5}
