# PA swimmer bent by light from below (light travelling +z), then flapped by the field of
# swimmer_flat.yaml (thesis §5.4, fig. 5.4). The light stays on; initial.pre_exposure_s
# settles the bend (8 τ_sw) before t = 0, so the run starts in its lit rest shape.
# Intensity: 3 mW/cm², not the thesis's 140. With the pa preset, 140 mW/cm² curls the strip
# to κ₀ ≈ −1019 1/m (radius 1 mm, a tube; the thesis fig. 5.4a shows a shallow arch);
# 3 mW/cm² gives κ₀ ≈ −32 1/m (radius 31 mm, wing tips ≈ 27° down), a shallow arch.
# The field along x flaps the arched wings (torque ∝ sinθ B_x, opposite on the two halves).
# What the model does: it swims along its symmetry axis, toward its concave side (−z, toward
# the light), not +z as in the thesis; see tests/swimmer.rs.
name: swimmer lit
description: "PA swimmer bent by 3 mW/cm² from below, field along x 0-20 mT at 1 Hz"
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
