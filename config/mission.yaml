# scripts/iauv mission: the task of the paper's section "Task description" and what it sets on each node.
# `--config FILE` merges a file of the same shape over this one.
mission:
  post_completion_time: 5.0     # [s of sim time] keep carrying after COMPLETED (or holding after ABORTED)
  wall_timeout: 3600.0          # [s] the whole mission, however slow the machine
  failure_grace: 10.0           # [s, wall] after a process died, for the others to carry out the safe abort
                                # (a dead node stalls lockstep: each tick then waits the simulator's timeout)
  startup_timeout: 120.0        # [s] for every node to appear
  progress_period: 2.0          # [s, wall] of the progress line
  phases:
    seen_frames: 2
    seen_sigma: 0.05            # [m] POSIT's position sigma below which an estimate means "in view"
    threshold_distance: 1.0     # [m] the hemisphere around the object that starts the positioning
    lost_time: 3.0
    aligned_angle: 0.15
    aligned_offset: 0.015
    aligned_height: 0.02
    aligned_time: 0.3
    grip_fraction: 0.6
    grip_time: 0.3
    slip_fraction: 0.2
    slip_time: 0.5
    carried_distance: 0.03
    carried_time: 0.5
    timeouts: {NAVIGATION: 60.0, TRACKING: 40.0, POSITIONING: 15.0, GRASPING: 10.0, LIFTING: 15.0}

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

# Every mission run sets these (besides the cruise speed and the seed from the command line).
nodes:
  simulator:
    startup_settle: 1.5         # [s, wall] lets the recorder and every node match the simulator's topics
