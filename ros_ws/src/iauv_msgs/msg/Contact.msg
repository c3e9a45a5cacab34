# One active contact between two bodies, from the simulator's contact model (paper eqs 11-20).
# Points and vectors are in the frame of the enclosing message's header (normally `world`).

uint8 KIND_LATERAL=0       # fingertip sphere on the cylinder's lateral surface (eq 12)
uint8 KIND_EDGE=1          # fingertip sphere on a rim of the cylinder (eqs 13-14)
uint8 KIND_BASE=2          # fingertip sphere on a flat base of the cylinder
uint8 KIND_FLOOR_BASE=3    # object base lying on the sea floor (several rim points below the floor)
uint8 KIND_FLOOR_EDGE=4    # object resting on the sea floor on one rim point
uint8 KIND_FLOOR_SPHERE=5  # fingertip sphere on the sea floor

uint8 kind
string body_a                  # e.g. finger_1_tip, object
string body_b                  # e.g. object, sea_floor
geometry_msgs/Point point_a    # contact point on body a [m] (eq 16: cont_f)
geometry_msgs/Point point_b    # contact point on body b [m] (eq 16: cont_c)
geometry_msgs/Vector3 normal   # unit contact normal, outward from body b (towards body a)
float64 penetration            # overlap of the two bodies [m], >= 0 (-D of eq 12/14)
float64 normal_force           # magnitude of the normal force [N], >= 0 (eq 18)
geometry_msgs/Vector3 tangential_force  # friction force on body a [N] (eq 20)
geometry_msgs/Vector3 force             # total force on body a [N]; body b receives -force
geometry_msgs/Vector3 sliding_velocity  # tangential velocity of body a relative to body b [m/s]
