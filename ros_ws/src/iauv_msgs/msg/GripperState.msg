# The gripper controller's state (topic control/gripper_state).
std_msgs/Header header
FingerState[] fingers
float64 force_limit            # contact force the controller never commands beyond [N]
float64 grip_force             # the configured grip, the force setpoint once the fingers have squeezed [N]
