# Reference and measurement of one finger of the gripper controller (eqs 21-27).
uint8 MODE_POSITION=0
uint8 MODE_FORCE=1             # parallel force/position regulation in contact

string name                            # finger_1, finger_2, finger_3
uint8 mode
geometry_msgs/Point tip_reference      # fingertip reference in the finger's frame 7 (x along the hand's axis, y radial) [m]
geometry_msgs/Point tip_position       # fingertip position from the encoders, same frame [m]
float64 force_setpoint                 # desired normal contact force [N]
float64 force_measured                 # measured normal contact force [N]
float64[] joint_torque                 # commanded joint torques [N m]
