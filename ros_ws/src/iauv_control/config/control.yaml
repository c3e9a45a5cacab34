# Parameters of the controllers (vehicle_controller, arm_controller, gripper_controller) and of the
# mission's sequencer, which all declare this whole file (schema iauv_control.config). Everything a
# controller needs about the vehicle that is not in robot_description lives here (docs/interfaces.md,
# "Everything a controller needs about the robot"): thruster layout and limits, the vehicle's
# hydrostatics for g(eta), the drives' rotor inertia, gains. Masses, joint and torque limits and the
# fingertip spheres come from robot_description. For our simulator the values here must agree with
# its config/iauv.yaml: tests/workspace/test_configuration_consistency.py checks they do.
/**:
  ros__parameters:
    control_period: 0.01          # [s] one tick; each tick is answered once its inputs are in
    wait_for_phase: true          # wait for the phase the sequencer published for the previous tick
    # thrusters/command_stamped (contract v2), the unstamped thrusters/command (v1), or auto: stamped
    # once simulator/info says the simulator speaks v2
    thrust_command: auto
    # The vehicle's pose the controllers act on: navigation/odom_local, IMU and DVL dead reckoning that no
    # GPS fix moves (the path starts where the vehicle starts, and the hand needs the object relative to
    # the vehicle), or navigation/odom, fused with GPS and pressure (GPS sigma 1.2 m: each fix nudges it,
    # by a centimetre in a second at times, and the vehicle's speed with it: 79% of 0.1 m/s measured).
    odometry_topic: navigation/odom_local

    vehicle:
      # g(eta) compensation of eq 34: the vehicle's own weight and buoyancy (Table 1 and the 1% excess);
      # the arm's weight is a disturbance for the integral action (paper, "Results").
      mass: 100.0                 # Table 1 [kg]
      buoyancy_ratio: 1.01
      gravity: 9.81
      centre_of_buoyancy: [0.0, 0.0, 0.02]   # base_link (FLU) [m]
      thrusters:
        positions: [-0.35, 0.2, 0.0, -0.35, -0.2, 0.0, 0.0, 0.0, -0.1, 0.3, 0.2, 0.0, 0.3, -0.2, 0.0, -0.35, 0.0, 0.0]
        directions: [1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
        max_thrust: 100.0         # [N], the thrusters' saturation
      # PID gains per DOF [x, y, z, roll, pitch, yaw] of eq 35, from the rigid-body plus added inertia of
      # each axis (m + M_A: 127.6, 145.2, 196.5 kg; I + M_A plus the arm's share: about 8, 15, 12 kg m^2)
      # for a closed-loop bandwidth of 0.5 Hz in translation and 0.8 Hz in rotation, damping 0.9:
      # kp = J w^2, kd = 2 zeta J w, ki = kp w / 4.
      kp: [1260.0, 1430.0, 1940.0, 200.0, 380.0, 300.0]
      kd: [722.0, 821.0, 1111.0, 72.0, 136.0, 109.0]
      ki: [990.0, 1120.0, 1520.0, 250.0, 480.0, 380.0]
      # Beyond the paper: the arm's weight in water countered from the joint positions (66.5 N and 44 N m
      # at rest, RobotModel.payload_weight_in_water). Off, the vehicle pitches 5.2 deg in the first second
      # (seed 1, 0.25 m/s) until the integral has taken it up; on, it stays level ("The arm's weight" in
      # docs/results.md). Off by default until the campaigns of issue 15 have run with it.
      payload_feedforward: false
      # Anti-windup: the integral never asks for more than this generalized force [N, N m] (the arm's
      # weight in water, 57 N and 47 N m, is what it must hold, with margin).
      integral_limit: [150.0, 150.0, 150.0, 60.0, 90.0, 60.0]
      output_limit: [200.0, 200.0, 300.0, 60.0, 120.0, 60.0]

    reference:
      cruise_speed: 0.25          # [m/s] Table 8 (0.1, 0.2 or 0.25)
      acceleration_time: 5.0      # [s] Table 8
      jerk_fraction: 0.2          # trapezoidal acceleration: 1 s of jerk at each end of the 5 s ramp
      heading: 0.0                # [rad] straight along world x (east), the vehicle's initial heading
      depth: 0.0                  # world z of the path [m]: the initial depth
      # Beyond the paper (iauv_control.path_offset): while the object is tracked the path moves sideways
      # so that it passes the object at the distance the arm is laid out for (arm.grasp_station's 0.45 m).
      # 0.1 m nearer, the wrist bent to 2.8 rad and the grip slipped in the lift. The deadband is above
      # the tracked position's error in clear water at 1 m (1-2 cm), so that the path stays straight for
      # an object where it is expected; the time constant leaves the sway loop (0.5 Hz) 3x faster.
      object_distance: 0.45       # [m] left of the path
      path_offset_deadband: 0.03  # [m]
      path_offset_limit: 0.15     # [m]
      path_offset_time_constant: 1.0  # [s]
      # Beyond the paper: the grasp's durations (arm.descend_time; gripper.close_delay, close_time,
      # squeeze_time) are laid out for the paper's fastest speed. At 0.3 m/s the vehicle moved 0.84 m in
      # the 2.8 s grasp instead of 0.65 m at 0.25, the lift began with the object 0.43 m behind the
      # shoulder instead of 0.2 m, and the wrist turning there to follow it (joints 5 and 7 by 0.8 and
      # 1 rad in 0.8 s) twisted the object out of the hand: 6 slips in 40 missions. Faster than this
      # speed they shrink in proportion (docs/results.md, "Above the paper's speed"), and so do the
      # approach's (arm.tracking_time, and arm.positioning_time, the shortest positioning): with 3 s at
      # 0.45 m/s the object passed the grasp station 2.1 s into the positioning, the hand arrived over
      # it 0.4 m behind the station, beside the shoulder, and the arm, stretched through its shoulder
      # and elbow singularities (joints 2 and 4 at 0), turned the shoulder roll into its limit.
      grasp_design_speed: 0.25    # [m/s]

    arm:
      # Rest (navigation phase): stretched forward, the wrist leaning forward so that the camera looks
      # ahead and down (section "Arm's reference trajectory generation and control"); the elbow slightly
      # bent keeps the arm away from the stretched-arm singularity.
      rest: [0.25, 1.5707963267948966, 0.0, 0.3, 0.0, 0.55, 0.0]
      # Grasp station: the object's x in base_link when the hand arrives over it (the positioning is
      # timed for it). The shoulder is at x = 0.45; with the object 0.45 m to the side the hand reaches
      # over it for shoulder-relative x in +-0.84 m, and 0.45 m ahead of the shoulder leaves the arm
      # well inside that range, with the rest of the range for the descent and the grip.
      grasp_station: 0.9
      # Carry (end of the lifting phase): the cylinder upright under the hand, beside the bow, 20 cm
      # behind the shoulder and 13 cm below it (palm position in base_link [m]), where the lift ends at
      # 0.25 m/s; a carry pose ahead of the shoulder drives the wrist into its limit on the way
      # (tests/support/rehearsal.py measures it).
      carry_position: [0.25, 0.5, -0.38]
      # CLIK (eqs 30-31)
      clik_position_gain: 8.0     # K_p [1/s]
      clik_orientation_gain: 8.0  # K_o [1/s]
      clik_damping: 0.05          # k of eq 31
      null_space_gain: 0.5        # manipulability gradient
      joint_limit_gain: 0.5       # joint-range gradient (keeps the redundancy away from the limits)
      max_joint_speed: 1.5        # [rad/s]
      # Joint PIDs (eq 32), scaled by the joint-space inertia M(q) (with the rotors' 0.061 kg m^2) for a
      # bandwidth of 2 Hz and damping 0.8; the integral limit bounds the torque the integral may hold.
      # At 1.5 Hz the flange lagged 3-5 cm as the fingers closed on a turned or moved object and 10 of
      # target 4's 40 murky-water missions failed; at 2 Hz all 40 succeeded, and so did the 300 of
      # target 1, the 320 of target 3 and the 12 of the latency campaign (docs/results.md, "The grip's
      # balance"). With the gains from each joint's own M_ii (joint_gain_inertia: diagonal) the
      # pitch-plane joints (2, 4, 6) limit-cycled at 2-3 Hz with the vehicle's pitch through the drives'
      # torque rate limits (at rest: joint 6 std 0.026 rad at 2 Hz, 0.15 rad at 3 Hz; 0.003 rad at 1.5 Hz).
      # The price: the rigid arm holds one control period of actuation delay at 2 Hz, two at 1.5 Hz (the
      # wrist roll's floor below; tests/control/test_joint_control.py).
      joint_bandwidth: 2.0        # [Hz]
      # Beyond eq 32: feed the reference's inertial torque M(q) qddot_r forward (M from the URDF, in air;
      # the links' added mass makes the true inertia larger). Without it the PIDs lag 2-4 cm at the palm
      # while the hand follows the object past the vehicle at 0.25 m/s.
      inertia_feedforward: true
      joint_damping_ratio: 0.8
      joint_integral_ratio: 0.25  # ki = kp w * ratio (0.5 made the roll joints ring at 0.8 Hz with the object in hand)
      # The gains assume at least this inertia [kg m^2]: the wrist roll moves only 0.07 kg m^2 but holds
      # the grasped object's 7.9 N weight 0.1-0.15 m off its axis (1 N m); at its own inertia it would
      # sag 0.2 rad, and it oscillated at 0.4 Hz with the object in the hand.
      joint_inertia_floor: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3]
      # The gains from the whole joint-space inertia, K = J w^2 with J = M(q) + armature (raised to the
      # floor on its diagonal): every mode of the arm's joints then closes at the 2 Hz above. From
      # its diagonal alone (each joint's own M_ii, "diagonal": the gains of every campaign in
      # docs/results.md run before commit fdcc5f0) the coupled modes close between 0.9 and 7 Hz at the
      # rest pose, and one control period of actuation delay (a free-running world's, or
      # simulator.actuation_delay 1) made the pitch-plane joints 2, 4 and 6 oscillate at 7-10 Hz and
      # the mission abort.
      joint_gain_inertia: matrix
      joint_integral_limit: 30.0  # [N m]
      armature: 0.061             # reflected rotor inertia [kg m^2] (the drives' data)
      # Beyond the paper: the measured palm's position error integrated into the CLIK's goal
      # (iauv_control.palm_correction). The joint PIDs leave the palm ~1 cm from its reference while it
      # follows the object past the vehicle, and the hand closed that far off the object's axis. A time
      # constant of 0.5 s, well below the joints' 2 Hz; up to 5 cm.
      palm_correction_gain: 2.0   # [1/s]
      palm_correction_limit: 0.05 # [m]
      # Trajectories (eqs 21-23): durations of the blends towards each phase's goal [s]
      tracking_time: 3.0
      positioning_time: 3.0
      descend_time: 2.0
      # The lift goes straight up where the object lay (world-fixed, so that the floor's friction never
      # loads the grip) only until the object clears the floor, then the carry takes it along with the
      # vehicle. While it is world-fixed the vehicle moves on and the hand reaches back towards the end
      # of the arm's reach: lifting 0.1 m over 1.5 s left the flange 10-13 cm and 0.5 rad off its
      # reference by the end, and a grasp a little off (murky water, a turned object) rotated in the
      # hand and slipped; 4 cm over 0.75 s halves both (docs/results.md, "The lift's reach").
      lift_time: 0.75
      carry_time: 4.0
      abort_time: 3.0
      lift_height: 0.04           # [m] straight up before carrying
      safety_height: 0.05         # [m] the palm over the object before descending (paper: "safety distance")
      # Watch point (tracking): the palm beside and below the bow, on the object's side (y is mirrored to
      # it), near where the positioning starts, so that the camera looks ahead and down at the object
      # and the positioning motion is short (palm in base_link [m]).
      watch_position: [1.05, 0.35, -0.25]

    gripper:
      # Finger force/position regulator (eqs 24-27), in each finger's plane.
      apparent_mass: 0.25         # M_df [kg], about the tip's reflected inertia
      stiffness: 160.0            # K_pf [N/m]: 4 Hz with M_df
      damping: 10.0               # K_df [N s/m]: damping ratio 0.8
      force_proportional: 0.5     # K_ff
      force_integral: 6.0         # K_if [1/s]
      force_setpoint: 15.0        # f_d [N]: 3 x 0.5 x 15 N = 22.5 N of static friction for the 7.9 N object; at 10 N the
                                  # uneven share of the load saturated two fingers (4.5 N each) and it slipped
      force_limit: 20.0           # [N]: never commanded beyond (not to damage the object)
      # Until all three fingers touch, each presses only this hard: less than the floor's friction on the
      # object (0.5 x its 7.9 N weight in water), so the first finger to arrive does not push it away.
      touch_force: 1.0            # [N]
      squeeze_time: 0.5           # [s] from touch_force to force_setpoint once all three touch
      reach_beyond: 0.01          # [m] the closing targets lie this far past the planned contacts (the
                                  # palm's tracking error while the vehicle passes is ~5 mm)
      contact_threshold: 0.5      # [N] sensed force that means contact
      armature: 6.5e-4            # [kg m^2] the finger drives' reflected rotor inertia
      open: [0.9, -0.9]           # joint angles of an open finger [rad]: tip 6.4 cm from the hand's axis
      close_time: 1.2             # [s] blend from open to the contact targets
      close_delay: 1.2            # [s] after the descent starts, the fingers start closing
      open_time: 1.0              # [s]
      # Once all three touch, each finger's share of the grip can be set so that the contact forces
      # balance (iauv_control.grip_balance, no share below this floor): equal forces push an object
      # gripped off its axis towards the widest gap between the fingers. 1 presses all with the grip, as
      # the paper does. Below 1 it must exceed the sequencer's grip_fraction (0.6), or a finger at its
      # floor would never count as gripping. With the paper's even grip the fingers crept round an object
      # gripped off its axis and a grasp a little off (murky water, a turned object) slipped; 0.65 stops
      # the creep (docs/results.md, "The grip's balance").
      balance_floor: 0.65

    # Above reference.grasp_design_speed these replace arm.joint_bandwidth, arm.max_joint_speed,
    # arm.safety_height and gripper.balance_floor, so that the faster speeds keep what they were
    # validated with whatever the arm and the grip are set to up to it (the 2 Hz joints and the
    # balance were this block's before they became the arm's and the grip's own). At 0.35 m/s with
    # the 1.5 Hz and 1.5 rad/s of that time, 3 of 40 noisy positionings never held the alignment (the
    # hand 1.5-6 cm off its reference as it followed the object) and 1 grasp slipped in the lift; at
    # 0.4 m/s (seed 1) 2 Hz alone timed out in the grasp and 1.9 rad/s alone in the positioning. With
    # both, the 2 Hz joints did not limit-cycle (the gains from the whole M(q): 0.6 cm rms once
    # COMPLETED), and the balance held the grasps that slipped with the paper's even grip
    # (docs/results.md, "Above the paper's speed").
    above_design_speed:
      joint_bandwidth: 2.0        # [Hz]
      max_joint_speed: 1.9        # [rad/s]
      balance_floor: 0.65
      # The open fingertips hang 8 cm below the palm, 6.4 cm from its axis: at arm.safety_height's 0.05 m
      # their spheres reach 0.75 cm below the object's top, and a hand coming over the passing object a
      # few cm behind it swept a finger into its side (0.3 m/s seed 11: 45 N for one sample; 0.4 m/s
      # seed 23: the object set spinning about its axis at 4.6 rad/s, the grasp timed out). 0.09 m
      # leaves them 3.25 cm over the top: the 2 cm the palm may hang below its goal when the sequencer
      # calls it aligned (phases.aligned_height), and 1.25 cm more (tests/control/test_config.py::
      # test_above_the_design_speed_the_open_fingertips_pass_over_the_objects_top).
      safety_height: 0.09         # [m]

    # The object's pose in world from the camera's estimates (iauv_control.object_track): a Kalman
    # filter on a constant (the object rests on the floor until grasped) with a little process noise.
    tracking:
      position_drift: 0.01        # [m/sqrt(s)] how fast the track may forget its position
      angle_drift: 0.01           # [rad/sqrt(s)] and its orientation
      restart_after: 3            # consecutive rejected estimates restart the track
