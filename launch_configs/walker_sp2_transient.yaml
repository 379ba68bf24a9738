# The transient SP2 walker of thesis §4.6 (fig. 4.4 B–D): starts flat and dark, lit from
# below at 23.5 mW/cm² from t = 0, 60 minutes of sim time. The sheet bends; the water its
# lit bottom face gives off as it de-swells opens the squeeze film under it, so it rises
# off the floor and walks. The SP2 gel bleaches through (its quantum yield is calibrated so
# that the cross, lit level, flattens within the 900 s of fig. 4.4 B–C), so the walker
# flattens, settles on the floor and stops within about ten minutes, and stays stopped
# (`cargo test --release --test walker -- sp2`; speeds in the README's thesis table,
# `cargo run --release --example thesis_table`).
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
  dt_s: 0.004
  chemistry_dt_s: 0.5
