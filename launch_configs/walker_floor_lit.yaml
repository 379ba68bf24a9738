# The chapter-4 cross walker walking on a flat floor under water (thesis §4.5, fig. 4.2).
# SP1 gel, lit from below at 96 mW/cm²: 30 min of pre-exposure curl the limbs down. The
# nanowires along the legs take up little of the contraction (eq. 4.2), so the legs curl
# about a third as much as the arms (κ₀ ≈ 85 vs 260 1/m, fig. 4.2B)
# and the cross stands on its arm tips, feet just off the floor, landing on its front
# and back feet in turn as it rocks (§4.5). The legs (and the nanowires) lie along x; the field
# rotates at 14.5 mT, 0.7 Hz in the vertical z–x plane, i.e. about the y axis, at 90° to
# the walking direction as in the thesis (the magnetization and the field share a vertical
# plane that contains the walking direction). Magnetic torque and net weight rock the arch
# from front to back feet while the leg span breathes at the field frequency: it walks
# along +x. The walker magnetization is calibrated (preset sp1_walker; see its source).
name: walker on a floor, lit
description: "SP1 cross walker in water, lit from below, 14.5 mT rotating at 0.7 Hz"
duration_s: 60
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
  kind: rotating
  amplitude_t: 0.0145
  frequency_hz: 0.7
  plane: zx
environment:
  floor: {friction: 5}
  medium: {kind: water}
solver:
  dt_s: 0.004
  chemistry_dt_s: 0.5
