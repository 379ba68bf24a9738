# The lit cross walker of walker_floor_lit.yaml climbing a 9° incline (thesis fig. 4.6A–B):
# the floor rises along +x and the field turns the same way as on the flat floor, so it
# walks uphill. The field plane stays vertical in the lab. Pre-exposed at 192 mW/cm², the
# strongest SP1 light of the thesis's walking runs (fig. 4.4E–F; fig. 4.6 gives none):
# at the flat floor's 96 mW/cm² the model's cross, bent less, slides down the slope
# (−0.17 mm/s), since its magnetic torque (calibrated so that it never flips, sp1_walker)
# is close to its weight's moment and the slope's share of the weight then wins; at 192
# it climbs at 0.12 mm/s (`cargo run --release --example thesis_table` prints both).
name: walker climbing a 9 degree incline
description: "lit SP1 cross walker in water walking up a 9 deg glass incline"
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
environment:
  floor: {incline_deg: 9, friction: 5}
  medium: {kind: water}
solver:
  dt_s: 0.004
  chemistry_dt_s: 0.5
