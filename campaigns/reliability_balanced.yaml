# Reliability at the paper's speeds (issue 15, target 1) with the grip's balance on (gripper.balance_floor
# 0.65, iauv_control.grip_balance): the same 300 missions as campaigns/reliability.yaml, which ran with
# the paper's even grip, so that the two compare run by run (the balance is the default since 782a2f8). Some
# 4 hours with 2 workers on 2 cores; the runs go seed by seed, so a campaign stopped early (Ctrl-C;
# `--resume` goes on) still spans every speed and current.
# `scripts/iauv campaign campaigns/reliability_balanced.yaml`
name: reliability_balanced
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
      arm: {joint_bandwidth: 1.5}   # the default when this campaign's report ran (2 Hz now)
