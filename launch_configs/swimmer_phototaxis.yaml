# Phototaxis (thesis §5.5, fig. 5.7b–c): the swimmer of swimmer_lit.yaml (primary light
# from below, 3 mW/cm²) plus a secondary light, also from below, limited to a spot on the
# +x wing (centre x = 8.5 mm, radius 6.5 mm: it covers that wing's outer 13 mm and not
# the other wing). A spot from below is used rather than the thesis's side light because
# a side light grazes a flat sheet (incident flux ∝ max(0, −n·d) = 0 for n ⟂ d).
# The spot stiffens the +x wing (G ×1.175 against ×1.018) but, with the pa preset, it
# also curls it far more (κ₀ ≈ −324 against −32 1/m): the light cannot stiffen without
# bending. What the model does: the swimmer moves toward the lit, stiffer wing (+x), as
# in the thesis, driven here mostly by the curled wing (see tests/swimmer.rs).
name: swimmer phototaxis
description: "PA swimmer, 3 mW/cm² from below everywhere + 30 mW/cm² spot from below on the +x wing, field along x 0-20 mT at 1 Hz"
duration_s: 10
robot:
  kind: strip
  length_m: 0.030
  width_m: 0.005
  thickness_m: 0.0005
  segments: 30
material:
  preset: pa
lights:
  - name: below
    direction: [0, 0, 1]
    intensity_mw_per_cm2: 3
  - name: secondary
    direction: [0, 0, 1]
    intensity_mw_per_cm2: 30
    spot: {center_m: [0.0085, 0], radius_m: 0.0065}
initial:
  pre_exposure_s: 120
field:
  kind: oscillating
  axis: [1, 0, 0]
  amplitude_t: 0.01
  frequency_hz: 1
  offset_t: [0.01, 0, 0]
environment:
  gravity_m_per_s2: [0, 0, -9.80665]
  medium: {kind: water}
  bubble: {volume_ul: 0.5}
solver:
  dt_s: 0.005
  chemistry_dt_s: 0.5
