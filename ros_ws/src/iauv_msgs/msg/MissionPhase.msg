# The orchestrator's current phase (topic mission/phase), published every control tick.
uint8 IDLE=0
uint8 NAVIGATION=1     # from rest, trapezoidal acceleration to cruise speed; arm at rest
uint8 TRACKING=2       # object in view: the camera axis follows the estimated centre of mass
uint8 POSITIONING=3    # hand over the object, aligned with its axis, at a safety distance
uint8 GRASPING=4       # gap closed, fingers grasp with limited force
uint8 LIFTING=5        # lift and carry; the arm goes to its final rest configuration
uint8 COMPLETED=6
uint8 ABORTED=7

std_msgs/Header header
uint8 phase
string name
string reason                          # why the last transition happened
builtin_interfaces/Time phase_start    # sim time at which the current phase began
uint32 transitions                     # number of transitions so far
