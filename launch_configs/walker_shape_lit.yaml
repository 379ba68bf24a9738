# The chapter-4 cross walker floating without gravity, lit from below at 96 mW/cm²:
# its limbs curl downward into an arch. A static 14.5 mT field along the nanowires (x)
# then pulls the bent legs open (thesis fig. 4.1E). Walking needs floor contact, which
# comes with the walker scenes of the next milestone.
name: walker shape under light and a static field
description: "SP1 cross walker, lit from below, 14.5 mT along the wires"
duration_s: 120
robot:
  kind: walker
  hub_length_m: 0.004
  hub_width_m: 0.004
  leg_length_m: 0.006
  arm_length_m: 0.006
  limb_width_m: 0.003
  thickness_m: 0.0005
  segments_per_limb: 10
material:
  preset: sp1
  swelling_time_s: 30
lights:
  - name: bottom
    direction: [0, 0, 1]
    intensity_mw_per_cm2: 96
field:
  kind: constant
  vector_t: [0.0145, 0, 0]
environment:
  gravity_m_per_s2: [0, 0, 0]
solver:
  dt_s: 0.004
  chemistry_dt_s: 0.5
