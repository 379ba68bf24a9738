# The lit cross walker descending the 9° incline of walker_incline_up.yaml: the field turns
# the other way (sense cw), so it walks toward −x, downhill (thesis fig. 4.6A–B). Lit as
# walker_incline_up.yaml (192 mW/cm², see there).
name: walker descending a 9 degree incline
description: "lit SP1 cross walker in water walking down a 9 deg glass incline"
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
lights:
  - name: bottom
    direction: [0, 0, 1]
    intensity_mw_per_cm2: 192
initial:
  pre_exposure_s: 1800
field:
  kind: rotating
  amplitude_t: 0.0145
  frequency_hz: 0.7
  plane: zx
  sense: cw
environment:
  floor: {incline_deg: 9, friction: 5}
  medium: {kind: water}
solver:
  dt_s: 0.004
  chemistry_dt_s: 0.5
