# A walker on the floor, lit from above, walking under a rotating field (thesis ch. 4).
name: "walker, lit"
description: "SP1 walker: 410 nm light from above, 10 mT field rotating in the x-z plane"
duration_s: 60
robot:
  kind: walker
  hub_length_m: 0.004
  hub_width_m: 0.004
  leg_length_m: 0.006
  arm_length_m: 0.006
  limb_width_m: 0.002
  thickness_m: 0.0005
  segments_per_limb: 12
material:
  preset: sp1
  magnetization_a_per_m: 150
lights:
  - name: top
    direction: [0, 0, -1]
    intensity_mw_per_cm2: 23.5
field:
  kind: rotating
  amplitude_t: 0.01
  frequency_hz: 1
  plane: zx
models:
  photochemistry: on
