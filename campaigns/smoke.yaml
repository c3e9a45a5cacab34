# The quick check to run first: 4 missions (2 speeds x 2 seeds, the paper's noisy sensors), a few
# minutes on 2 cores. `scripts/iauv campaign campaigns/smoke.yaml`
name: smoke
grid:
  speed: [0.1, 0.25]
  seed: [1, 2]
  sensors: [noisy]
