# Reliability at the paper's speeds (issue 15, target 1) with the arm's weight countered as well:
# campaigns/reliability_balanced_2hz.yaml's 300 missions (the same ids: the grip's balance, 2 Hz joints)
# with vehicle.payload_feedforward on, the feedforward of the arm's weight in water beside g(eta)
# (docs/results.md, "The arm's weight"), so that the two compare run by run before it becomes the default.
# `scripts/iauv campaign campaigns/reliability_balanced_2hz_payload.yaml` (`--only seed=1` for the ten
# currents of the first seed at each speed, 30 runs)
name: reliability_balanced_2hz_payload
grid:
  speed: [0.1, 0.2, 0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
draws:
  count: 10
  seed: 15
  current_speed: [0.0, 0.1]
  current_direction: [0.0, 6.283185307179586]
config:
  parameters:
    control:
      gripper: {balance_floor: 0.65}
      arm: {joint_bandwidth: 2.0}
      vehicle: {payload_feedforward: true}
