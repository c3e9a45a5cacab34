# The stack against actuators that act a control period late (issue 13): every command drives the
# actuators from the tick after the one it answers (simulator.actuation_delay 1, 10 ms), as in a
# free-running world whose stack answers after the next tick began, or a vehicle's bus and drives.
# Lockstep, so each run is the same on any machine: the paper's three speeds, noisy sensors, 4 seeds
# each, 12 missions, some 10 minutes with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/latency.yaml`
name: latency
grid:
  speed: [0.1, 0.2, 0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4]
config:
  parameters:
    # The paper's even grip and 1.5 Hz joints, the defaults up to 0.25 m/s when this campaign's report
    # ran; the defaults are now the grip's balance and 2 Hz joints (docs/results.md, "The grip's balance").
    control:
      gripper: {balance_floor: 1.0}
      arm: {joint_bandwidth: 1.5}
    simulator: {actuation_delay: 1}
