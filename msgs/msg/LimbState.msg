# Shape of one limb of a gelsim body.
string name
# Tip (free end) position, world frame, m.
geometry_msgs/Point tip
# Mean bend curvature: tangent turning from root to tip over the arc length, 1/m.
float64 bend_curvature_per_m
