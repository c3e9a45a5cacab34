# scripts/iauv mission: how the mission runs and what it sets on each node (schema:
# scripts/iauv_tools/launch/mission_config.py). `--config FILE` merges a file of the same shape over this
# one; every key is checked before anything starts.
mission:
  post_completion_time: 5.0     # [s of sim time] keep carrying after COMPLETED (or holding after ABORTED)
  wall_timeout: 3600.0          # [s, wall] the whole mission, however slow the machine
  failure_grace: 10.0           # [s, wall] after a process died, for the others to carry out the safe abort
  startup_timeout: 120.0        # [s, wall] for the stack to become ready and the first tick to come
  progress_period: 2.0          # [s, wall] of the progress line
  # The stack's nodes in one process and one executor (composed, as a component container hosts them)
  # or one process each (separate); docs/architecture.md gives the measured difference.
  processes: composed
  # Free disk space needed before the start: a mission bag holds about bag_rate of data per second of
  # sim time (the camera's images are most of it), and a mission lasts up to expected_duration.
  bag_rate: 11.0                # [MB per s of sim time]
  expected_duration: 60.0       # [s of sim time]

# --sensors ideal: the paper's "ideal sensors" are the simulator's sensors with their noise set to zero,
# and a navigation filter told so (a small floor keeps its covariances well conditioned).
ideal_sensors:
  simulator:
    sensors:
      gps: {horizontal_sigma: 0.0, vertical_sigma: 0.0}
      pressure: {depth_sigma: 0.0}
      imu: {orientation_sigma: 0.0, gyro_noise_density: 0.0, accel_noise_density: 0.0}
      dvl: {velocity_sigma: 0.0}
      camera: {pixel_noise_sigma: 0.0}
  navigation:
    gps_sigma: 0.01
    depth_sigma: 0.001
    dvl_sigma: 1.0e-4
    orientation_sigma: 1.0e-5
    accel_noise: 1.0e-4
    gyro_noise: 1.0e-5

# Overrides of the packages' parameter files, one section per file: simulator (iauv_sim's scenario.yaml
# and iauv.yaml), object (iauv_common's object.yaml: the simulator's object and perception's), navigation
# and perception (iauv_perception's), control (iauv_control's: every controller and the sequencer),
# sequencer (iauv_mission's), stack_node (iauv_common's: every node of the stack).
parameters:
  # A mission starts our own stack, which speaks contract v2: the simulator waits for its stack/ready
  # before tick 0 in both stepping modes. (With startup: auto a free-running simulator gives a stack that
  # has no stack/ready publisher yet startup_settle, 0.5 s, and then runs without it.)
  simulator: {startup: handshake}
