# Phototaxis (thesis §5.5, fig. 5.7b–c): a weak primary light from below (3 mW/cm²)
# plus a secondary light limited to a spot on the +x wing (centre x = 8.5 mm, radius
# 6.5 mm: that wing's outer 13 mm, not the other wing). A spot from below stands in for
# the thesis's side light, which would graze the flat sheet (incident flux ∝ max(0, −n·d)).
# The spot's intensity is set by the thesis's reading of the experiment: the lit wing is
# at the lit modulus, 4× the dark one (6 vs 1.5 kPa, fig. 5.6). At 2000 mW/cm² the spot
# bleaches its wing through, to ×3.8 of the dark gel at the spot's centre and back to
# the other wing's slight bend; the stiffer wing thrusts less and the swimmer goes
# toward the spot, as in fig. 5.7b. (Weaker spots stiffen less and curl their wing more:
# at 30 mW/cm², ×1.16 and a 10× stronger bend, the curl wins and it drifts away.)
name: swimmer phototaxis
description: "PA swimmer, 3 mW/cm² from below + 2000 mW/cm² spot on the +x wing, 5 mT along z at 1 Hz"
duration_s: 10
robot:
  kind: strip
  length_m: 0.030
  width_m: 0.005
  thickness_m: 0.0005
  segments: 40
  magnetization: mirrored
material:
  preset: pa
lights:
  - name: below
    direction: [0, 0, 1]
    intensity_mw_per_cm2: 3
  - name: secondary
    direction: [0, 0, 1]
    intensity_mw_per_cm2: 2000
    spot: {center_m: [0.0085, 0], radius_m: 0.0065}
initial:
  pre_exposure_s: 120
field:
  kind: oscillating
  axis: [0, 0, 1]
  amplitude_t: 0.005
  frequency_hz: 1
environment:
  gravity_m_per_s2: [0, 0, -9.80665]
  medium: {kind: water}
  bubble: {volume_ul: 0.5}
solver:
  dt_s: 0.0125
  chemistry_dt_s: 0.5
