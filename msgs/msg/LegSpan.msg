# Span of a walker's limbs, or of a strip's ends.
std_msgs/Header header

# Distance between the two walking-leg tips (walker) or between the ends (strip), m.
float64 leg_span_m
# Distance between the side-arm tips, m; NaN when the body has no arms.
float64 arm_span_m
