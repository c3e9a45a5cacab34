# Better eyes (issue 15, target 6) with the configuration that meets target 4: campaigns/eyes_spread_1280x960.yaml's
# 40 missions (the same ids: its spread markers, its 50 degree field of view and 1280 x 960 pixels) with the
# grip's balance on (gripper.balance_floor 0.65) and the arm's joint PIDs at 2 Hz (arm.joint_bandwidth 2.0
# instead of 1.5), as campaigns/reliability_balanced_2hz.yaml has them, so that the two compare run by run;
# these settings are the defaults at the paper's speeds since 782a2f8, set here explicitly.
# `scripts/iauv campaign campaigns/eyes_spread_1280x960_balanced_2hz.yaml`
name: eyes_spread_1280x960_balanced_2hz
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
config:
  parameters:
    control:
      gripper: {balance_floor: 0.65}
      arm: {joint_bandwidth: 2.0}
    object:
      object:
        markers:
          # [x, y, z] triples [m], object frame, in object.yaml's order of names
          positions: [0.019, 0.0, 0.03,
                      0.0, 0.019, 0.03,
                      -0.019, 0.0, 0.03,
                      0.0, -0.019, 0.03,
                      0.0176777, 0.0176777, -0.015,
                      -0.0176777, 0.0176777, -0.015,
                      -0.0176777, -0.0176777, -0.015,
                      0.0176777, -0.0176777, -0.015]
    simulator:
      sensors:
        camera: {horizontal_fov: 0.8726646259971648, width: 1280, height: 960}   # [rad] 50 deg, [px]
  mission:
    bag_rate: 38.0   # [MB per s of sim time] for the free-space check (config/mission.yaml): seed 1 916 MB in 24.1 s
