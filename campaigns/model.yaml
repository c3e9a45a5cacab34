# A robot that is not its model (issue 15, target 3; issue 14's tolerance): the simulated robot 10%
# lighter or heavier than robot_description says, its damping x0.7 or x1.5, and the fingertip contact
# at Table 6's stiffness or 20 times it (2e5 N/m), every combination, at the paper's full speed with
# noisy sensors. 16 missions, some 12 minutes with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/model.yaml`
name: model
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2]
  mass: [0.9, 1.1]
  damping: [0.7, 1.5]
  contact_stiffness: [1.0, 20.0]
# The paper's even grip and 1.5 Hz joints, the defaults up to 0.25 m/s when this campaign's report
# ran; the defaults are now the grip's balance and 2 Hz joints (docs/results.md, "The grip's balance").
config:
  parameters:
    control:
      gripper: {balance_floor: 1.0}
      arm: {joint_bandwidth: 1.5}
