# Outcome of the pose estimation on one camera frame (topic perception/status).
std_msgs/Header header         # stamp and frame of the image
bool valid                     # a pose was published on perception/object_pose for this frame
uint32 markers_detected
string[] marker_ids            # identities of the markers found
uint32 iterations              # POSIT iterations
float64 reprojection_rms       # RMS reprojection error of the markers [px]
string message                 # why no pose, when valid is false
