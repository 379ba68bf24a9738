# The transient SP2 walker of thesis §4.6 (fig. 4.4 B–D): starts flat and dark, lit from
# below at 23.5 mW/cm² from t = 0, 60 minutes of sim time. The sheet bends; the water its
# lit bottom face gives off as it de-swells opens the squeeze film under it, so it rises
# off the floor at ≈ 85 s and walks (0.68 mm/s over 0–5 min and 5–15). Its arms, with
# the wires across them, curl past a half turn and at ≈ 675 s (520–955 s since session 8)
# it turns upside down (the thesis's sample stays upright) and walks on on its back; as
# the gel bleaches through its legs flatten (rest curvature ≈ 450 → 6 1/m) and it stops:
# 0.14 mm/s over 15–30 min, 0.02 over 30–40, none over 40–60 min (`cargo run --release
# --example thesis_table`).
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
  # Half the SP1 walkers' 5 ms: its arms curl to ≈ 1400 1/m. At 5 ms the hour is
  # bistable (README: a run may roll on its arms for the whole hour instead of
  # stopping); at 2.5 and 1.25 ms every run tried stops.
  dt_s: 0.0025
  chemistry_dt_s: 0.5
