# Set one light source of a gelsim robot's scene (or add one, up to 16 sources in all).
# Takes effect at the next simulation step and stays until the next command for the same
# source.
std_msgs/Header header

# Name of the light source (the scene's lights[].name).
string source
# Intensity on a face it hits head-on, W/m² (1 mW/cm² = 10 W/m²), in [0, 1e6].
float64 intensity_w_per_m2
# Propagation direction (the light travels along it), world frame; normalised on receipt.
# Ignored when has_direction is false (the source keeps its direction).
bool has_direction
geometry_msgs/Vector3 direction
# Circular footprint in the world x-y plane; ignored when has_spot is false (lights all).
bool has_spot
float64 spot_center_x_m
float64 spot_center_y_m
# Spot radius, m, in (0, 10].
float64 spot_radius_m
