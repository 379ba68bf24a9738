# Full observable state of a gelsim robot at one instant (sim time in header.stamp).
std_msgs/Header header

# Base pose: mass centroid and base orientation (hub, or a strip's middle piece).
geometry_msgs/Pose pose
# Yaw of the base x axis about world z, rad.
float64 heading_rad
# Leg span and arm span (NaN without arms), m.
float64 leg_span_m
float64 arm_span_m
# Centroid displacement since t = 0 in the x-y plane, and the path length, m.
float64 travelled_m
float64 path_length_m
# Applied magnetic field, T.
geometry_msgs/Vector3 field_t
# Mean spiropyran fraction of the photoactive pieces.
float64 mean_sp_fraction
# Limb shapes.
LimbState[] limbs
# Pose of every rigid piece (hub first for a walker, root to tip for a strip).
geometry_msgs/Pose[] pieces
