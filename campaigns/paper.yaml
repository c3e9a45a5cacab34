# The paper's three speeds (Table 8) with ideal and noisy sensors, 4 seeds each: 24 missions.
# `scripts/iauv campaign campaigns/paper.yaml`
name: paper
grid:
  speed: [0.1, 0.2, 0.25]
  sensors: [ideal, noisy]
  seed: [1, 2, 3, 4]
