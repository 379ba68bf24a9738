# Steering the lit cross walker (thesis fig. 4.3): it walks along +x; then, while it keeps
# walking, a 14.5 mT horizontal bias along the next heading adds a torque about z that
# turns its magnetization (and the body, slipping on the foot it rocks onto) toward the
# bias; then the rotating field moves to the vertical plane of the new heading. Three
# increments are commanded 30° apart (0 → 90°); the turn each achieves is reported by
# `cargo test --test walker -- --nocapture` (the no-slip friction of the gait resists
# turning, so increments fall short of 30°). After the last step the last field stays on.
name: walker steering
description: "lit SP1 cross walker turned 90 deg in three 30 deg increments by a field program"
duration_s: 150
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
    intensity_mw_per_cm2: 96
initial:
  pre_exposure_s: 1800
field:
  kind: program
  steps:
    - duration_s: 15
      field: {kind: rotating, amplitude_t: 0.0145, frequency_hz: 0.7, basis_u: [0, 0, 1], basis_v: [1.000000, 0.000000, 0]}
    - duration_s: 25
      field: {kind: rotating, amplitude_t: 0.0145, frequency_hz: 0.7, basis_u: [0, 0, 1], basis_v: [1.000000, 0.000000, 0], offset_t: [0.0125573, 0.0072500, 0]}
    - duration_s: 15
      field: {kind: rotating, amplitude_t: 0.0145, frequency_hz: 0.7, basis_u: [0, 0, 1], basis_v: [0.866025, 0.500000, 0]}
    - duration_s: 25
      field: {kind: rotating, amplitude_t: 0.0145, frequency_hz: 0.7, basis_u: [0, 0, 1], basis_v: [0.866025, 0.500000, 0], offset_t: [0.0072500, 0.0125573, 0]}
    - duration_s: 15
      field: {kind: rotating, amplitude_t: 0.0145, frequency_hz: 0.7, basis_u: [0, 0, 1], basis_v: [0.500000, 0.866025, 0]}
    - duration_s: 25
      field: {kind: rotating, amplitude_t: 0.0145, frequency_hz: 0.7, basis_u: [0, 0, 1], basis_v: [0.500000, 0.866025, 0], offset_t: [0.0000000, 0.0145000, 0]}
    - duration_s: 15
      field: {kind: rotating, amplitude_t: 0.0145, frequency_hz: 0.7, basis_u: [0, 0, 1], basis_v: [0.000000, 1.000000, 0]}
environment:
  floor: {friction: 5}
  medium: {kind: water}
solver:
  dt_s: 0.004
  chemistry_dt_s: 0.5
