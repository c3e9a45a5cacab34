# The stack against actuators that act a control period late (campaigns/latency.yaml: every command
# drives the actuators from the tick after the one it answers, simulator.actuation_delay 1) with the
# configuration that meets target 4 of issue 15: the grip's balance on (gripper.balance_floor 0.65) and
# the arm's joint PIDs at 2 Hz (arm.joint_bandwidth 2.0 instead of 1.5). Faster joints leave less phase
# margin for a delay; this measures whether one period still holds. The same 12 missions as
# latency.yaml, some 10 minutes with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/latency_balanced_2hz.yaml`
name: latency_balanced_2hz
grid:
  speed: [0.1, 0.2, 0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4]
config:
  parameters:
    simulator: {actuation_delay: 1}
    control:
      gripper: {balance_floor: 0.65}
      arm: {joint_bandwidth: 2.0}
