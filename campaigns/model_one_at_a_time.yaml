# A robot that is not its model, one difference at a time, as issue 15's target 3 asks (>= 95% success
# for each): the simulated robot 10% lighter or heavier than robot_description says, its damping x0.7
# or x1.5, its added mass x0.8 or x1.2, its fingertip contact at Table 6's 1e4 N/m or 20 times it
# (2e5 N/m), each over 40 noisy seeds at the paper's full speed. 320 missions, some 4.5 hours with 2
# workers on 2 cores. (campaigns/model.yaml combines the extremes, 2 seeds each.)
# `scripts/iauv campaign campaigns/model_one_at_a_time.yaml`
name: model_one_at_a_time
grid:
  speed: [0.25]
  sensors: [noisy]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
         21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
cases:
  - {mass: 0.9}
  - {mass: 1.1}
  - {damping: 0.7}
  - {damping: 1.5}
  - {added_mass: 0.8}
  - {added_mass: 1.2}
  - {contact_stiffness: 1.0}
  - {contact_stiffness: 20.0}
# The paper's even grip and 1.5 Hz joints, the defaults up to 0.25 m/s when this campaign's report
# ran; the defaults are now the grip's balance and 2 Hz joints (docs/results.md, "The grip's balance").
config:
  parameters:
    control:
      gripper: {balance_floor: 1.0}
      arm: {joint_bandwidth: 1.5}
