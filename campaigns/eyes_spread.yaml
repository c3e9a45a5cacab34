# Better eyes (issue 15, target 6) with the markers spread wider and a narrower camera: campaigns/eyes.yaml's
# 40 missions with the four side markers 1.5 cm below the object's centre instead of 1.6 cm above it
# and the top four 19 mm off its axis instead of 14 mm (iauv_common's object.yaml), and the camera's
# horizontal field of view 50 degrees instead of 70 (the same 640 x 480 pixels, so 1.5 times as many
# on the object). The range of an estimate comes from the markers' spread in the image; at 2 m the
# default layout spans about 8 px (docs/results.md, "What limits it"). 40 missions, some 25 minutes
# with 2 workers on 2 cores.
# `scripts/iauv campaign campaigns/eyes_spread.yaml`
name: eyes_spread
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
config:
  parameters:
    # The paper's even grip and 1.5 Hz joints, the defaults up to 0.25 m/s when this campaign's report
    # ran; the defaults are now the grip's balance and 2 Hz joints (docs/results.md, "The grip's balance").
    control:
      gripper: {balance_floor: 1.0}
      arm: {joint_bandwidth: 1.5}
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
        camera: {horizontal_fov: 0.8726646259971648}   # [rad] 50 deg
