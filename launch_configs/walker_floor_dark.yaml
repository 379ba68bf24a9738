# The same cross walker and field as walker_floor_lit.yaml, in the dark: the sheet stays
# flat, the water film under it holds it to the floor (squeeze film), and the rotating field
# finds no lever: no net progress (thesis §4.3.3, "completely unresponsive in its flat
# state").
name: walker on a floor, dark
description: "flat SP1 cross walker in water, no light, 14.5 mT rotating at 0.7 Hz"
duration_s: 60
robot:
  kind: walker
  hub_length_m: 0.0025
  hub_width_m: 0.0025
  leg_length_m: 0.0025
  arm_length_m: 0.003
  limb_width_m: 0.0015
  thickness_m: 0.0005
  segments_per_limb: 6
material:
  preset: sp1_walker
field:
  kind: rotating
  amplitude_t: 0.0145
  frequency_hz: 0.7
  plane: zx
environment:
  floor: {friction: 5}
  medium: {kind: water}
solver:
  dt_s: 0.004
  chemistry_dt_s: 0.5
