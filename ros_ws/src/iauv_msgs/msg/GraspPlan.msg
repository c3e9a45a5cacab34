# A grasp plan: contact points with their normals and the quality indices of eqs 38-40.
# header.frame_id is the frame of the contacts: the object frame for the a-priori plan, or the frame
# of the pose estimate it was transformed with (then object_pose is that estimate).
std_msgs/Header header
string surface                 # "cylinder" or "sphere"
uint32 surface_points          # number of points of the discretised surface
GraspContact[] contacts
float64 q1                     # shape of the grasp polygon, eq 38 [-], 0 for an equilateral grasp
float64 q2                     # area of the grasp polygon, eq 39 [m^2]
float64 q3                     # distance of the centre of mass from the grasp plane, eq 40 [m]
bool converged                 # every tangential virtual force fell below the threshold
uint32 iterations              # iterations used
uint32 max_iterations          # iteration cap
float64 threshold              # threshold alpha on the tangential virtual force [N]
float64 safety_distance        # distance kept from the surface during the iterations [m]
float64 planning_time          # wall time of the planner [s]
geometry_msgs/Pose object_pose # pose of the object in header.frame_id used for this plan
