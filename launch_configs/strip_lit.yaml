# A free SP1 strip in vacuum (no gravity), lit from above at 96 mW/cm²: it curls toward
# the light as the lit face bleaches and contracts (thesis ch. 2.3, eq. 2.1–2.9). The
# chapter-2 gel has no nanowires: reinforcement_gamma 0 (the sp1 preset carries the
# chapter-4 wires, which would resist the contraction along the strip, eq. 4.2).
name: strip lit from above
description: "30 x 5 x 0.5 mm SP1 strip, 96 mW/cm² from above, 10 min"
duration_s: 600
robot:
  kind: strip
  length_m: 0.030
  width_m: 0.005
  thickness_m: 0.0005
  segments: 30
material:
  preset: sp1
  reinforcement_gamma: 0
lights:
  - name: top
    direction: [0, 0, -1]
    intensity_mw_per_cm2: 96
environment:
  gravity_m_per_s2: [0, 0, 0]
solver:
  dt_s: 0.01
  chemistry_dt_s: 0.5
