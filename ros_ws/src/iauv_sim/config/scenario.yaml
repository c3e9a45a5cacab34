# The simulator's scenario: stepping, the paper's task (section "Task description"), physics options,
# sensors (section "I-AUV model"). ROS 2 parameter file of the simulator node; schema iauv_sim.config.
/**:
  ros__parameters:
    seed: 1                       # seed of the one random generator behind every noise
    stepping: lockstep            # lockstep | realtime (docs/interfaces.md, "Stepping")
    control_period: 0.01          # [s] one tick (joint_states); the controllers' period
    # Before tick 0 (docs/interfaces.md, "Start-up"): handshake waits for stack/ready; peers is contract
    # v1's start (a publisher on every lockstep topic, then startup_settle); auto is the handshake when
    # some node publishes stack/ready, else the peers start with a warning.
    startup: auto
    lockstep_commands: [thrusters/command, arm/command, gripper/command]
    lockstep_timeout: 1.0         # [s, wall] a lockstep tick waits this long for a topic; then the topic is
                                  # silent and later ticks stop waiting for it until it answers again
    lockstep_first_timeout: 10.0  # [s, wall] ... and this long for a topic's first answer: the stack's first
                                  # pass does one-time work (first messages through each node, first calls
                                  # into its libraries) that took over 1 s on a 2-core machine running two
                                  # missions and a test suite
    lockstep_live_timeout: 30.0   # [s, wall] ... and this long for a topic whose publisher offers a liveliness
                                  # lease and is alive (the stack's do, iauv_common.ros.qos.COMMAND): a slow
                                  # controller (a machine so loaded it stalled the stack for 1 s) is awaited, so
                                  # that the run stays the run; a dead one loses its liveliness within ~a lease
    command_timeout: 0.5          # [s] a topic silent this long puts its actuators in the safe state: zero
                                  # thrust; arm and fingers holding where they are (docs/interfaces.md)
    # Actuation latency: the commands that answered tick k drive the actuators from tick k + this
    # (iauv_sim.actuation_delay), the same in every run; a free-running world adds its own late answers.
    # 0: lockstep applies a tick's commands to that tick's step.
    actuation_delay: 0            # [ticks]
    # The safe state of an actuator whose controller is silent (command_timeout): thrusters at zero, and the
    # joints held where they were when it began by a PD, as a drive's position hold does. At 200 N m/rad and
    # 10 N m s/rad a wrist joint (0.13 kg m^2 with its rotor) is critically damped and the shoulder sags
    # under the stretched arm's 20 N m by 0.1 rad; the fingers' gains alike for their 6.5e-4 kg m^2.
    safe_state:
      arm_stiffness: 200.0        # [N m/rad]
      arm_damping: 10.0           # [N m s/rad]
      finger_stiffness: 1.0       # [N m/rad]
      finger_damping: 0.02        # [N m s/rad]
    lockstep_wait_for_peers: true # peers start: wait for a publisher on every lockstep topic
    startup_settle: 0.5           # [s, wall] peers start: extra wait after the peers appeared (DDS matching)
    realtime_factor: 1.0          # realtime stepping: simulated seconds per wall second
    markers_rate: 10.0            # [Hz] visualization_msgs/MarkerArray of the scene
    diagnostics_rate: 1.0         # [Hz, wall]
    ground_truth_rate: 100.0      # [Hz] ground_truth/* and the truth on /tf (the robot's frames, the object)

    physics:
      # Table 7's reference is ode5 at 1e-4 s; missions use ode5 at 5e-4 s, which test_fast_scheme.py
      # shows agrees with the reference (docs/model.md, "Integrator").
      scheme: dormand_prince5
      step: 0.0005
      gravity: true
      buoyancy: true
      hydrodynamics: true
      added_mass: true
      contacts: true

    scenario:
      # The vehicle starts at rest at the world origin heading east (world x), its CG at this depth.
      initial_depth: 5.0                # [m] below the surface
      # Arm at rest (section "Arm's reference trajectory generation and control"): stretched forward
      # (theta2 = pi/2 turns the arm from straight down to forward), the wrist leaning forward (theta6)
      # and the bent hand pointing ahead and down so that the camera sees the floor ahead; the same as the
      # arm controller's rest, so nothing moves at t = 0. Fingers open.
      arm_rest: [0.25, 1.5707963267948966, 0.0, 0.3, 0.0, 0.55, 0.0]
      fingers_rest: [0.9, -0.9, 0.9, -0.9, 0.9, -0.9]
      # The object stands on the floor "at about -0.6 m (initial depth)" ahead of the vehicle.
      # 0.45 m to the side of the path: with link 7 of 0.7 m the hand can hang upright over the object
      # only 0.35-0.95 m from the shoulder, and an object beside the path stays in that annulus for 1.6 m
      # of travel instead of 0.6 m (docs/model.md, "Hand mount and reach").
      object_position: [3.0, 0.45]      # [x, y] of its centre in world [m]
      object_yaw: 0.0                   # [rad]
      object_depth: 0.6                 # [m] of its centre below the vehicle's initial CG
      current: [0.0, 0.0, 0.0]          # ocean current in world [m/s]
      current_amplitude: [0.0, 0.0, 0.0]
      current_period: 0.0               # [s], 0 for a constant current
      # The simulated robot against the one on robot_description (what the stack believes): for
      # experiments on a robot that is not its model (docs/results.md). 1 is the model itself.
      model_error:
        mass: 1.0                       # every mass and inertia (volumes, hence buoyancy, unchanged)
        damping: 1.0                    # every linear and quadratic damping coefficient
        added_mass: 1.0                 # every added mass

    sensors:
      # Every sensor message but joint_states is stamped this long before its tick, as a world whose
      # sensors keep their own clock would stamp them (the stack uses the newest sample at or before a tick).
      stamp_offset: 0.0                 # [s]
      gps:                              # Adafruit GPS module (paper): 10 Hz, sigma 1.2 m
        rate: 10.0
        horizontal_sigma: 1.2           # [m] per horizontal axis
        vertical_sigma: 2.4             # [m] twice the horizontal, the usual ratio for GPS
        datum_latitude: 44.095          # [deg] of the world origin (off La Spezia, Italy)
        datum_longitude: 9.86
        lose_fix_underwater: false      # true: no fix while the antenna is deeper than fix_depth
        fix_depth: 0.2                  # [m]
      pressure:                         # STS DTM digital pressure transmitter (paper): 10 Hz, sigma 0.3 m
        rate: 10.0
        depth_sigma: 0.3                # [m] of sea water; the message carries rho g sigma in Pa
        atmospheric_pressure: 101325.0  # [Pa]
      imu:                              # Xsens MTi (paper): 100 Hz, orientation sigma 0.1 deg
        rate: 100.0
        orientation_sigma: 0.0017453292519943296   # [rad] 0.1 deg per axis
        # Xsens MTi-630 datasheet: gyro noise density 0.007 deg/s/sqrt(Hz), accelerometer 60 ug/sqrt(Hz);
        # a sample at rate f has sigma = density sqrt(f).
        gyro_noise_density: 1.2217304763960306e-04    # [rad/s/sqrt(Hz)]
        accel_noise_density: 5.886e-04                # [m/s^2/sqrt(Hz)]
        gyro_bias: [0.0, 0.0, 0.0]      # [rad/s]; the paper compensated biases offline: zero by default
        gyro_bias_random_walk: 0.0      # [rad/s/sqrt(s)]
      dvl:                              # Teledyne Explorer DVL (paper): 10 Hz, sigma 0.1 cm/s
        rate: 10.0
        velocity_sigma: 0.001           # [m/s] per axis
        # Bottom lock: the Explorer tracks from about 0.5 m to 80 m of altitude; the paper's vehicle flies
        # 0.43 m above the floor (DVL at 0.2 m under the CG, object at 0.6 m), so the range check is off
        # by default as in the paper (minimum 0).
        minimum_altitude: 0.0
        maximum_altitude: 80.0
      wrench:
        rate: 100.0
      camera:                           # pinhole on the palm (eye-in-hand)
        rate: 10.0
        width: 640
        height: 480
        horizontal_fov: 1.2217304763960306   # [rad] 70 deg
        pixel_noise_sigma: 0.0          # [grey levels], per channel
        attenuation: false              # underwater light attenuation (Beer-Lambert, per channel)
        attenuation_coefficients: [0.45, 0.07, 0.05]   # [1/m] red, green, blue (clear coastal water)
        water_colour: [20, 70, 100]     # [r, g, b] of the water far away
        outage_start: 0.0               # [s] no frame from here ...
        outage_duration: 0.0            # [s] ... for this long (0: the camera never fails)
