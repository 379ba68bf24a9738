# PA swimmer bent by light from below (light travelling +z), flapped by the field of
# swimmer_flat.yaml (thesis §5.4, fig. 5.4). The light stays on; initial.pre_exposure_s
# (8 τ_sw) settles the bend before t = 0. Curled toward the light (wings down), the
# power stroke beats the recovery stroke: it swims up, along its symmetry axis (+z), as
# in fig. 5.4b. 9 mW/cm² rather than the thesis's 140: with the pa preset, 140 folds the
# strip (tips 22 % of the length apart) where fig. 5.4a shows a shallow arch. Lit flat
# from below, the middle bends first and its wings tilt away from the light, so the bend
# gathers in the middle. The criterion is tips 90 % of the length apart, met to the
# nearest mW/cm² at 9 (89.7 %; 97 % at 3, 95 % at 5, 88 % at 10, 60 % at 30). The
# nanowires along the strip resist its contraction (eq. 4.2), hence more light than a
# strip without them would need.
name: swimmer lit
description: "PA swimmer bent by 9 mW/cm² from below, 5 mT along z at 1 Hz"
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
    intensity_mw_per_cm2: 9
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
