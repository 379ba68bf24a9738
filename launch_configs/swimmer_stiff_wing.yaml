# The thesis's own test of phototaxis by stiffness alone (§5.5, fig. 5.7c): the flat,
# dark PA swimmer of swimmer_flat.yaml with its +x wing 4× stiffer, G′ 6 vs 1.5 kPa as
# the thesis chose from fig. 5.6, and no light-induced bend. The stiffer wing flaps less
# and gives less thrust, so the swimmer moves toward it (+x), as in fig. 5.7c–d.
name: swimmer stiff wing
description: "flat PA swimmer, +x wing 4x stiffer (6 vs 1.5 kPa), 5 mT along z at 1 Hz"
duration_s: 10
robot:
  kind: strip
  length_m: 0.030
  width_m: 0.005
  thickness_m: 0.0005
  segments: 40
  magnetization: mirrored
  second_half_modulus_factor: 4
material:
  preset: pa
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
