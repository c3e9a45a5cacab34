# Reliability at the paper's speeds (issue 15, target 1) with the configuration that meets target 4: the
# grip's balance on (gripper.balance_floor 0.65) and the arm's joint PIDs at 2 Hz (arm.joint_bandwidth 2.0
# instead of 1.5), as campaigns/perception_balanced_2hz.yaml has them and as above_design_speed has
# them above 0.25 m/s. The same 300 missions as campaigns/reliability.yaml (the same ids), so that the
# two compare run by run; these settings are the defaults at the paper's speeds since 782a2f8, set here
# explicitly. Some 4 hours with 2 workers on 2 cores; the runs go seed by seed, so a campaign stopped
# early (Ctrl-C; `--resume` goes on) still spans every speed and current.
# `scripts/iauv campaign campaigns/reliability_balanced_2hz.yaml`
name: reliability_balanced_2hz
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
