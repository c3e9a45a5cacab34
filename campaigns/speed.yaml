# The highest cruise speed at which the task works (issue 15, target 2): from the paper's 0.25 m/s upwards
# in 0.05 m/s steps, 40 noisy seeds each: 240 missions, some 3.5 hours with 2 workers on 2 cores.
# `--only speed=V` runs one speed's 40; docs/results.md ("Above the paper's speed") has each speed's figures,
# with the commit each ran at.
# `scripts/iauv campaign campaigns/speed.yaml`
name: speed
grid:
  speed: [0.25, 0.3, 0.35, 0.4, 0.45, 0.5]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
