# Beyond the paper: random ocean currents and object placements, a robot heavier and more damped than
# its model, at full speed. 12 missions. `scripts/iauv campaign campaigns/robustness.yaml`
name: robustness
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2, 3]
  mass: [1.0, 1.1]
draws:
  count: 2
  seed: 5
  current_speed: [0.0, 0.1]
  current_direction: [0.0, 6.283185307179586]
  object_offset_x: [-0.1, 0.1]
  object_offset_y: [-0.05, 0.05]
  object_yaw: [-0.5, 0.5]
