# A robot that is not its model (issue 15, target 3) with the configuration that meets target 4: the
# grip's balance on (gripper.balance_floor 0.65) and the arm's joint PIDs at 2 Hz (arm.joint_bandwidth
# 2.0 instead of 1.5), as campaigns/reliability_balanced_2hz.yaml has them. The same 320 missions as
# campaigns/model_one_at_a_time.yaml (the same ids), so that the two compare run by run; these settings
# are the defaults at the paper's speeds since 782a2f8, set here explicitly. Some 2 hours with 2 workers on 2 cores of the
# faster kind (35 s a mission), 4.5 on the slower.
# `scripts/iauv campaign campaigns/model_one_at_a_time_balanced_2hz.yaml`
name: model_one_at_a_time_balanced_2hz
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
cases:
  - {mass: 0.9}
  - {mass: 1.1}
  - {damping: 0.7}
  - {damping: 1.5}
  - {added_mass: 0.8}
  - {added_mass: 1.2}
  - {contact_stiffness: 1.0}
  - {contact_stiffness: 20.0}
config:
  parameters:
    control:
      gripper: {balance_floor: 0.65}
      arm: {joint_bandwidth: 2.0}
