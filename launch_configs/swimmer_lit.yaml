# PA swimmer bent by light from below (light travelling +z), flapped by the field of
# swimmer_flat.yaml (thesis §5.4, fig. 5.4). The light stays on; initial.pre_exposure_s
# (8 τ_sw) settles the bend before t = 0. Curled toward the light (wings down), the
# power stroke beats the recovery stroke: it swims up, along its symmetry axis (+z), as
# in fig. 5.4b. 5 mW/cm² rather than the thesis's 140: with the pa preset, 140 curls the
# strip into a tube (κ₀ ≈ −1000 1/m) where fig. 5.4a shows a shallow arch. Lit flat from
# below, the middle bends first and its wings tilt away from the light, so the bend
# gathers in the middle: the tips end 90 % of the length apart at 5 mW/cm² (96 % at 3,
# 71 % at 10; at 30 the strip folds, 31 %).
name: swimmer lit
description: "PA swimmer bent by 5 mW/cm² from below, 5 mT along z at 1 Hz"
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
    intensity_mw_per_cm2: 5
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
