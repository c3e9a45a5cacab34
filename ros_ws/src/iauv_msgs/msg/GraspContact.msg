# One planned contact of a grasp (paper, section "Grasp planning").
string finger                  # finger_1, finger_2 or finger_3 (finger_1 is the thumb)
geometry_msgs/Point position   # contact point on the object's surface [m]
geometry_msgs/Vector3 normal   # outward unit normal of the surface at that point
float64 virtual_force          # magnitude of the tangential virtual force at the end, eq 42 [N]
