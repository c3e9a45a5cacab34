# The physical model of the I-AUV (ROS 2 parameter file of the simulator node; schema iauv_sim.config).
#
# Values from the paper (Ridolfi et al. 2015) cite their table; every other value carries its source or
# derivation. Frames: base_link is FLU at the vehicle's centre of gravity; lengths in m, masses in kg,
# inertias in kg m^2 about the body's centre of mass, angles in rad.
# Derived hydrodynamic coefficients are checked against their formulas when the model loads: changing a
# dimension (d7, say) without its coefficients stops with the values to write here.
/**:
  ros__parameters:
    robot:
      water_density: 1025.0   # [kg/m^3] sea water (Fossen 2011, Table 8.1 uses 1025)
      gravity: 9.81           # [m/s^2]

      vehicle:
        length: 0.8           # Table 1
        breadth: 0.6          # Table 1
        height: 0.4           # Table 1
        mass: 100.0           # Table 1 (mass in air)
        # Box of uniform density: I = m (b^2 + c^2) / 12 about each axis (the vehicle's CG is its centre).
        inertia: [4.333333333333333, 6.666666666666667, 8.333333333333334]   # [Ixx, Iyy, Izz]
        # Paper, "Results": "the vehicle has positive buoyancy (1%)": displaced volume = 1.01 m / rho.
        buoyancy_ratio: 1.01
        # Centre of buoyancy 2 cm above the CG: "keeping the centre of the mass of the vehicle under the
        # buoyancy one" (section "System schematization"); 1-5 cm is usual for small AUVs (Fossen 2011, 4.2).
        centre_of_buoyancy: [0.0, 0.0, 0.02]
        # Hydrodynamic reference: the equivalent ellipsoid with semi-axes (L/2, B/2, H/2) centred at the CB.
        # Added mass from Lamb's k-factors of the ellipsoid (Fossen 1994, section 2.4.1, after Imlay 1961):
        #   alpha0, beta0, gamma0 = abc * int_0^inf dl / ((a^2 + l) sqrt((a^2+l)(b^2+l)(c^2+l))) (and b, c)
        #   = 0.42253, 0.61001, 0.96746 for (0.4, 0.3, 0.2); m_f = rho 4/3 pi a b c = 103.044 kg
        #   X_udot = alpha0 / (2 - alpha0) m_f, Y_vdot, Z_wdot alike with beta0, gamma0
        #   K_pdot = m_f/5 (b^2-c^2)^2 (gamma0-beta0) / (2(b^2-c^2) + (b^2+c^2)(beta0-gamma0)), M, N cyclic
        added_mass: [27.600804125943206, 45.222188112455456, 96.54873975001063,
                     0.34402138649079467, 1.2343320557216917, 0.2032917145700532]
        # Quadratic drag of the box: X_|u|u = rho/2 Cd A with the projected areas B H, L H, L B and
        # Cd = 0.9, 1.0, 1.2 for rectangular prisms (Hoerner 1965, Fluid-Dynamic Drag, ch. 3).
        # Rotation, by strip theory over the faces with Cd = 1.1:
        #   K_|p|p = rho/2 Cd L ((B/2)^4 + (H/2)^4) / 2, M_|q|q = rho/2 Cd B ((L/2)^4 + (H/2)^4) / 2,
        #   N_|r|r = rho/2 Cd H ((L/2)^4 + (B/2)^4) / 2
        drag_coefficients: [0.9, 1.0, 1.2, 1.1]   # [Cd_x, Cd_y, Cd_z, Cd_rotation]
        quadratic_damping: [110.7, 164.0, 295.2, 2.18735, 4.6002, 3.799675]
        # Linear damping: the quadratic drag linearised at the slowest speed of interest (0.05 m/s and
        # 0.05 rad/s), so that motion near rest still decays (Fossen 2011, 6.4: linear skin friction).
        reference_speed: 0.05
        linear_damping: [5.535, 8.2, 14.76, 0.1093675, 0.23001, 0.18998375]

      arm:
        # Mount: D-H frame <0> of Table 2 at the bottom centre of the bow (Figure 3), with z0 forward
        # (joint 1 = shoulder roll, joint 2 = shoulder pitch about z1 = -y0, section "System schematization")
        # and x0 down, so that q = 0 points the stretched arm straight down. d1 = -0.05 puts the shoulder
        # 5 cm behind frame <0>, on the bow's bottom edge at x = L/2.
        mount_position: [0.45, 0.0, -0.25]
        mount_rpy: [0.0, 1.5707963267948966, 0.0]
        # Table 2 (standard D-H: a, alpha, d, theta offset); d7 = 0.7 m is the table's value (see
        # docs/model.md: it looks large beside the 15 cm links but is kept as the default).
        dh_a: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        dh_alpha: [1.5707963267948966, 1.5707963267948966, -1.5707963267948966, 1.5707963267948966,
                   -1.5707963267948966, 1.5707963267948966, 0.0]
        dh_d: [-0.05, 0.0, 0.15, 0.0, 0.15, 0.0, 0.7]
        dh_theta_offset: [0.0, 1.5707963267948966, 0.0, 0.0, 0.0, 0.0, 0.0]
        # Arm (link 3) and forearm (link 5): Table 3. The inertias (Ixx = m r^2 / 2 = 7.23e-4) imply a
        # radius of 2.5 cm, i.e. a solid steel cylinder (2.315 kg / (pi 0.025^2 0.15) = 7860 kg/m^3); the
        # table's "diameter 2.5 cm" is read as the radius.
        link_length: 0.15     # Table 3
        link_radius: 0.025    # Table 3 (see above)
        link_mass: 2.315      # Table 3
        link_inertia: [7.23e-4, 0.0047, 0.0047]   # Table 3 [axial, transverse, transverse]
        # Links 1, 2, 4, 6 (collapsed in Table 2): joint housings with "finite lengths and reasonable mass"
        # (section "System schematization"): aluminium cylinders holding a motor, r = 3 cm, 6 cm long,
        # 0.6 kg (mean density 3537 kg/m^3); I from the solid-cylinder formulas.
        housing_radius: 0.03
        housing_length: 0.06
        housing_mass: 0.6
        # Link 7 spans d7: a sealed aluminium tube (6061, 2700 kg/m^3), 40 mm outer diameter, 2 mm wall.
        tube_outer_radius: 0.02
        tube_wall: 0.002
        tube_density: 2700.0
        # Joint position limits [rad]: +-175 deg for the pitch joints (2, 4, 6) and the shoulder roll, +-270 deg
        # for the link rolls 3, 5, 7 (wrist rolls usually turn further).
        position_limit: [3.05, 3.05, 4.71, 3.05, 4.71, 3.05, 4.71]
        # Joint speed limits [rad/s] (URDF <limit velocity>): 2 rad/s, a 160:1 harmonic drive at its motor's
        # 3000 rpm. The arm controller keeps its references below its own max_joint_speed (1.5 rad/s).
        velocity_limit: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
        # Torque saturation [N m]: 2.5x the static torque of the stretched arm in water at that joint
        # (shoulder 20.6, elbow 13.4, wrist 9.7 N m), rolls sized alike; comparable to electric
        # underwater arms such as the ECA ARM 7E (30-50 N m joints).
        effort_limit: [50.0, 50.0, 20.0, 40.0, 20.0, 25.0, 10.0]
        # Torque rate limit [N m/s] ("saturations and rate limiters", section "I-AUV Control Architecture"):
        # full torque in 0.1 s, the electrical time constant of a geared brushless joint drive.
        effort_rate_limit: [500.0, 500.0, 200.0, 400.0, 200.0, 250.0, 100.0]
        # Reflected rotor inertia: rotor 2.4e-6 kg m^2 (Maxon EC-i 40 class) through a 160:1 harmonic drive.
        armature: 0.061
        # Viscous friction of the harmonic drive [N m s/rad] (order of magnitude of manufacturer data).
        joint_damping: 2.0
        # Mechanical end stops at the position limits (spring-damper beyond the limit): 5000 N m/rad stops
        # a joint driven at full torque within 0.01 rad; the damping makes the stop well damped for the
        # rotor inertia (zeta ~ 0.5 at 0.061 kg m^2).
        stop_stiffness: 5000.0
        stop_damping: 20.0

      gripper:
        # Bend of the hand on the flange, about the flange's y axis [rad]: the paper ties the palm to the
        # arm's end-effector frame by "a constant transformation" without giving it. 0 makes the hand
        # coaxial with link 7; see docs/model.md ("Hand mount") for why the default bends it.
        mount_angle: -1.3
        hand_radius: 0.025    # section "Kinematic and dynamic model of the gripper"
        hand_length: 0.1      # idem
        hand_mass: 1.5433     # Table 4
        hand_inertia: [4.82e-4, 0.0015, 0.0015]   # Table 4 [axial, transverse, transverse]
        phalanx_length: 0.05  # Table 5 (a8 = a9 = 0.05)
        phalanx_radius: 0.005 # "finger radius is 0.005 m"
        phalanx_mass: 0.0309  # Table 4
        phalanx_inertia: [3.87e-7, 6.62e-6, 6.62e-6]   # Table 4
        # Fingertip sphere: the paper does not give its radius; 7.5 mm (1.5x the phalanx radius) makes the
        # tip the first part of the finger to touch. Its mass is neglected (paper).
        fingertip_radius: 0.0075
        # The fingertip end-effector frames are "rotated by 45 deg with respect to the axis of the second
        # phalanx", towards the closing direction.
        fingertip_frame_angle: -0.7853981633974483
        # Fingers on the vertices of an equilateral triangle on the palm (Figure 15), finger_1 = thumb.
        finger_angles: [0.0, 2.0943951023931953, 4.1887902047863905]
        # [joint_1, joint_2], symmetric [rad]: the distal joint flexes to 120 deg so that the tip can approach a
        # cylinder of the hand's radius along its inward normal (theta_9 = -1.82 rad at the paper's object).
        position_limit: [1.5707963267948966, 2.0943951023931953]
        velocity_limit: 6.0       # [rad/s] (URDF <limit velocity>): a 256:1 gearhead at 15000 rpm
        # Tip force 20 N at the full finger length 0.1 m.
        effort_limit: 2.0
        effort_rate_limit: 20.0   # full torque in 0.1 s
        # Rotor 1e-8 kg m^2 (Maxon DCX 10 class) through a 256:1 planetary gearhead.
        armature: 6.5e-4
        joint_damping: 0.005      # gearhead viscous friction [N m s/rad]
        # End stops: full torque (2 N m) overshoots a limit by 0.04 rad; zeta ~ 0.6 for the rotor inertia.
        stop_stiffness: 50.0
        stop_damping: 0.2
        camera_offset: 0.002      # camera_optical 2 mm in front of the palm centre, looking along the hand

      sensors:
        imu_position: [0.0, 0.0, 0.0]        # at the CG
        dvl_position: [0.0, 0.0, -0.2]       # centre of the bottom face, looking down
        pressure_position: [-0.35, 0.0, 0.0] # stern
        gps_position: [-0.3, 0.0, 0.3]       # antenna on a 10 cm mast above the top face

      thrusters:
        # Six thrusters, H square and invertible (eqs 36-37): two stern surge thrusters, one sway thruster
        # below the CG, and three heave thrusters, two at the bow and one at the stern, because the arm
        # and gripper hang at the bow: holding them still takes 57 N of lift and 27 N m (arm down) to
        # 47 N m (arm stretched forward) of nose-up moment, i.e. 52 N on each bow thruster and -47 N on the
        # stern one. Flattened [x, y, z] triples and unit directions in base_link.
        positions: [-0.35, 0.2, 0.0,
                    -0.35, -0.2, 0.0,
                    0.0, 0.0, -0.1,
                    0.3, 0.2, 0.0,
                    0.3, -0.2, 0.0,
                    -0.35, 0.0, 0.0]
        directions: [1.0, 0.0, 0.0,
                     1.0, 0.0, 0.0,
                     0.0, 1.0, 0.0,
                     0.0, 0.0, 1.0,
                     0.0, 0.0, 1.0,
                     0.0, 0.0, 1.0]
        # Saturation [N]: a 110 N bollard-thrust class thruster (e.g. Tecnadyne Model 520) derated to a
        # symmetric +-100 N, twice the static need above; rate limit: full reversal (200 N) in 0.4 s, the
        # spin-up time of such motors.
        max_thrust: 100.0
        thrust_rate_limit: 500.0

      hydrodynamics:
        # Links, hand and phalanges are cylinders (section "I-AUV model": "they are of cylindrical shape"),
        # in a frame with x along the cylinder's axis, at its centre. Strip theory (Fossen 2011, 6.3.3;
        # Newman 1977, 4.13):
        #   added mass: axial 2/3 rho pi r^3 (the sphere of the same radius), transverse rho pi r^2 L
        #   (Ca = 1), roll 0, pitch and yaw rho pi r^2 L^3 / 12;
        #   quadratic drag: axial rho/2 Cd_ax pi r^2, cross-flow rho/2 Cd (2 r L), roll 0 (skin friction
        #   only), pitch and yaw rho/2 Cd 2 r L^4 / 32, with Cd = 1.1 (Hoerner 1965, subcritical circular
        #   cylinder) and Cd_ax = 0.82 (Hoerner, blunt cylinder of L/D ~ 3);
        #   linear damping: the quadratic drag linearised at 0.05 m/s (rad/s), roll from turbulent skin
        #   friction rho/2 Cf (2 pi r L) r^3 omega_ref with Cf = 0.005 (Hoerner, ch. 2).
        cross_flow_drag_coefficient: 1.1
        axial_drag_coefficient: 0.82
        reference_speed: 0.05
        arm_link:    # r = 0.025, L = 0.15 (Table 3); links 3 and 5
          added_mass: [0.03354305, 0.3018874, 0.3018874, 0.0, 5.660389e-4, 5.660389e-4]
          quadratic_damping: [0.8251589, 4.228125, 4.228125, 0.0, 4.459351e-4, 4.459351e-4]
          linear_damping: [0.04125795, 0.2114063, 0.2114063, 4.716991e-08, 2.229675e-05, 2.229675e-05]
        housing:     # r = 0.03, L = 0.06; links 1, 2, 4, 6
          added_mass: [0.05796238, 0.1738872, 0.1738872, 0.0, 5.216615e-05, 5.216615e-05]
          quadratic_damping: [1.188229, 2.0295, 2.0295, 0.0, 1.369912e-05, 1.369912e-05]
          linear_damping: [0.05941144, 0.101475, 0.101475, 3.912461e-08, 6.849562e-07, 6.849562e-07]
        tube:        # r = 0.02, L = d7 = 0.7; link 7
          added_mass: [0.01717404, 0.9016371, 0.9016371, 0.0, 0.03681685, 0.03681685]
          quadratic_damping: [0.5281017, 15.785, 15.785, 0.0, 0.1691955, 0.1691955]
          linear_damping: [0.02640509, 0.78925, 0.78925, 9.016371e-08, 0.008459773, 0.008459773]
        hand:        # r = 0.025, L = 0.1 (section "Kinematic and dynamic model of the gripper")
          added_mass: [0.03354305, 0.2012583, 0.2012583, 0.0, 1.677152e-4, 1.677152e-4]
          quadratic_damping: [0.8251589, 2.81875, 2.81875, 0.0, 8.808594e-05, 8.808594e-05]
          linear_damping: [0.04125795, 0.1409375, 0.1409375, 3.144661e-08, 4.404297e-06, 4.404297e-06]
        phalanx:     # r = 0.005, L = 0.05 (Table 5 and "finger radius is 0.005 m")
          added_mass: [2.683444e-4, 0.004025166, 0.004025166, 0.0, 8.385762e-07, 8.385762e-07]
          quadratic_damping: [0.03300636, 0.281875, 0.281875, 0.0, 1.101074e-06, 1.101074e-06]
          linear_damping: [0.001650318, 0.01409375, 0.01409375, 2.515728e-11, 5.505371e-08, 5.505371e-08]

      contact:
        stiffness: 10000.0        # Table 6, k_n [kg/s^2]
        damping: 100.0            # Table 6, c_n [kg/s]
        static_friction: 0.5      # Table 6, mu_s
        kinetic_friction: 0.3     # Table 6, mu_k
        friction_curve: 5.0       # Table 6, k [s/m]
        # Finite slope at small sliding (paper: "to avoid chattering"): the LuGre bristle model (Canudas de
        # Wit et al. 1995), whose steady sliding force is exactly eq 19-20. Bristle stiffness = k_n;
        # bristle damping for a critically damped fingertip (2 sqrt(sigma0 m), m ~ 0.02 kg);
        # g_min bounds the bristle relaxation rate at grazing contact (explicit stability at 1e-4 s).
        bristle_stiffness: 10000.0
        bristle_damping: 28.0
        minimum_friction_force: 0.2
        bristle_release_time: 0.002   # [s] bristles relax once a contact opens
        # Numerical bounds of the bristle equation for an explicit integrator: the relaxation rate
        # sigma0 |s| / g is capped at 2000 1/s (0.2 / step at 1e-4 s, 1 / step at 5e-4 s) and the bristle
        # damping fades with sliding speed, sigma1 exp(-(v / v_d)^2) (Olsson et al. 1998).
        maximum_bristle_rate: 2000.0
        bristle_damping_velocity: 0.01
        floor_rim_points: 16          # points per rim of the object tested against the floor
