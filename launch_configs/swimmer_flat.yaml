# Flat, dark PA swimmer in water with a 0.5 µL bubble on top at the centre (thesis §5.4,
# fig. 5.3): the wings flap, the strokes are mirror images, no net displacement.
# Magnetization: the two halves point away from the middle (robot.magnetization:
# mirrored, thesis fig. 5.1a). A field along z then puts opposite torques on the two
# halves (τ_y = −m_x B_z), so both wings flap up and down together; with a uniform
# magnetization it would only rock the whole strip like a compass needle. The thesis
# gives no field values; 5 mT at 1 Hz flaps the wing tips by about ±3 mm.
# The net weight of the pa gel equals the bubble's lift (pa preset), so it hovers. Gravity
# and the bubble sag the body a little, which breaks the z → −z symmetry slightly: see
# tests/swimmer.rs for the residual drift (without gravity and bubble it is zero).
name: swimmer flat
description: "30 x 5 x 0.5 mm PA swimmer, dark, water, bubble, 5 mT along z at 1 Hz"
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
