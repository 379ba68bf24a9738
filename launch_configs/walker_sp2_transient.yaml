# The transient SP2 walker of thesis §4.6 (fig. 4.4 B–D): starts flat and dark, lit from
# below at 23.5 mW/cm² from t = 0, 60 minutes of sim time. The thesis's sample bends up,
# walks, then flattens and loses its gait under continued light. This model does not
# reproduce that in the full run (the thesis table, `cargo run --release --example
# thesis_table`): the flat sheet is held on the floor by the water film under it (the
# squeeze film that keeps the dark walker still) while its rest bend builds, then pops
# up at ≈ 290 s, and what it does next depends on last details (as shipped it lands
# upside down and stays put; with the floor's friction at 0.5 instead of 5 it lands upright
# and walks). Pre-exposed in its
# rest pose instead (`initial: pre_exposure_s`), the bleaching does what the thesis
# describes: 1.2 mm/s after 300 s, 0.49 after 1800 s, none after 3000 s (the legs are
# flat again by ≈ 1800 s; the arms, whose wires lie across them and which so curl ≈ 3.7×
# more, eq. 4.2, turn their outer pieces away from the light and bleach last).
name: transient SP2 walker
description: "SP2 cross walker in water under 23.5 mW/cm^2 from below: bends, walks, flattens"
duration_s: 3600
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
  preset: sp2_walker
lights:
  - name: bottom
    direction: [0, 0, 1]
    intensity_mw_per_cm2: 23.5
field:
  kind: rotating
  amplitude_t: 0.0145
  frequency_hz: 0.7
  plane: zx
environment:
  floor: {friction: 5}
  medium: {kind: water}
solver:
  dt_s: 0.005
  chemistry_dt_s: 0.5
