# The transient SP2 walker of thesis §4.6 (fig. 4.4 B–D): starts flat and dark, lit from
# below at 23.5 mW/cm² from t = 0, 60 minutes of sim time. The sheet bends; the water its
# lit bottom face gives off as it de-swells opens the squeeze film under it, so it rises
# off the floor at ≈ 85 s and walks (0.67 mm/s over 0–5 min, 1.04 over 5–15). Its legs
# bleach (rest curvature ≈ 450 → 107 1/m) but its arms, with the wires across them, stay
# bent (≈ 890 1/m at 60 min) and it walks on without turning over, tilted, to the end of
# the hour (1.0–1.24 mm/s over 15–60 min; `cargo run --release --example thesis_table`).
# The thesis's sample loses
# its walking ability: a known gap of the model (README, thesis section). Until
# session 10 this run turned upside down and stopped by ≈ 40 min; which of the two a run
# does moves with where Newton stops within its tolerance.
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
  # Half the SP1 walkers' 5 ms, for arms that curl to ≈ 1400 1/m. The hour is bistable
  # at 5 and at 2.5 ms alike (README, thesis section).
  dt_s: 0.0025
  chemistry_dt_s: 0.5
