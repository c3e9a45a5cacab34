# The mission's sequencer (iauv_mission.sequencer_node; schema iauv_mission.config): the phases of the
# paper's task and their transitions (section "Task description"), and the start-up handshake. It also
# declares iauv_control's config/control.yaml, whose values it shares with the controllers.
/**:
  ros__parameters:
    # The nodes whose readiness (stack/node_ready) makes the stack ready (stack/ready); names without a
    # leading / are in the sequencer's namespace. The mission adds its recorder.
    participants: [navigation, pose_estimation, grasp_planner, vehicle_controller, arm_controller, gripper_controller]
    phases:
      seen_frames: 2              # consecutive precise pose estimates that mean "in view"
      seen_sigma: 0.05            # [m] an estimate is precise when its position sigma is below this
      threshold_distance: 1.0     # [m] palm to object: the hemisphere that starts the positioning
      lost_time: 3.0              # [s] without a pose estimate while tracking: lost (later the track holds the
                                  # object's pose: it rests on the floor, and the hand over it hides it)
      aligned_angle: 0.15         # [rad] hand axis to object axis, to start grasping
      aligned_offset: 0.015       # [m] palm off its positioning goal, across the object's axis
      aligned_height: 0.02        # [m] palm off its positioning goal, along the object's axis
      aligned_time: 0.3           # [s] held
      grip_fraction: 0.6          # of the grip force on every finger: grasped
      grip_time: 0.3              # [s] held
      slip_fraction: 0.2          # below this on any finger while lifting: slipping
      slip_time: 0.5              # [s] held
      carried_distance: 0.03      # [m] palm to its carry position: the arm reached its final configuration
      carried_time: 0.5           # [s] held
      # Success is judged in the world (odom) frame: the palm, hence the object in it, at least this far
      # above where it grasped, whatever the vehicle did meanwhile.
      lifted_height: 0.05         # [m]
      # A vehicle that cannot hold its depth (a heavier robot, a saturated thruster) aborts the mission.
      depth_tolerance: 0.1        # [m] off the reference depth
      depth_time: 1.0             # [s] held
      timeouts: {NAVIGATION: 60.0, TRACKING: 40.0, POSITIONING: 15.0, GRASPING: 10.0, LIFTING: 15.0}
