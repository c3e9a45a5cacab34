# Reliability at the paper's speeds (issue 15, target 1): 0.1, 0.2 and 0.25 m/s with noisy sensors, each
# with 10 mission seeds (the sensors' noise) times 10 ocean currents drawn up to 0.1 m/s in a random
# horizontal direction: 100 runs per speed, 300 missions, some 4 hours with 2 workers on 2 cores. The
# runs go seed by seed (all speeds and currents of seed 1 first), so a campaign stopped early (Ctrl-C;
# `--resume` goes on) still spans every speed and current.
# `scripts/iauv campaign campaigns/reliability.yaml`
name: reliability
grid:
  speed: [0.1, 0.2, 0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
draws:
  count: 10
  seed: 15
  current_speed: [0.0, 0.1]
  current_direction: [0.0, 6.283185307179586]
# The paper's even grip and 1.5 Hz joints, the defaults up to 0.25 m/s when this campaign's report
# ran; the defaults are now the grip's balance and 2 Hz joints (docs/results.md, "The grip's balance").
config:
  parameters:
    control:
      gripper: {balance_floor: 1.0}
      arm: {joint_bandwidth: 1.5}
