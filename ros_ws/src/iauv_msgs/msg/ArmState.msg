# The arm controller's reference and tracking (topic control/arm_state), frame arm_base.
std_msgs/Header header
geometry_msgs/Pose flange_reference    # desired pose of arm_flange (D-H frame 7) in arm_base
geometry_msgs/Pose flange_measured     # pose of arm_flange from the encoders
geometry_msgs/Twist flange_velocity_reference
float64[] joint_reference              # integrated CLIK joint references [rad] (eq 30)
float64[] joint_position               # measured joint positions [rad]
float64 manipulability                 # sqrt(det(J J^T)) at the measured configuration
float64 position_error                 # |e_p| [m]
float64 orientation_error              # |e_o| from the quaternion error [rad]
