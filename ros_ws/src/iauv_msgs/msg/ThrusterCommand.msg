# Thrust per thruster (topic thrusters/command_stamped), contract v2: stamped with the tick it answers,
# so that the simulator can tell it from a late, foreign or repeated command.
std_msgs/Header header
float64[] thrust             # [N], in the order of the vehicle's thruster configuration
