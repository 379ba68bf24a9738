# Flat, dark PA swimmer in water with a 0.5 µL bubble on top at the centre (thesis §5.4,
# fig. 5.3): no net displacement.
# Field: along the strip axis x (the nanowires), unipolar B_x = 10 mT + 10 mT sin(2π·1 Hz t).
# With a uniform magnetization M along x the torque on a piece is m × B with m along its
# tangent t: τ_y ∝ sinθ B_x − cosθ B_z. A field along z puts the same torque on both
# halves (it rocks the whole strip like a compass needle, no flap); a field along x puts
# opposite torques on the two wings of a bent body (∝ sinθ: a flap) and none on a flat
# one. Unipolar keeps M parallel to B, so the free strip does not flip over.
# The flat strip therefore barely moves: only its small sag (bubble lifts the centre,
# weight pulls the wings) is flapped, and it stays in place.
# Density: gel net weight = bubble lift (pa preset: 0.5 µL ≈ 4.89 µN lifts the sheet).
name: swimmer flat
description: "30 x 5 x 0.5 mm PA swimmer, dark, water, bubble, field along x 0-20 mT at 1 Hz"
duration_s: 10
robot:
  kind: strip
  length_m: 0.030
  width_m: 0.005
  thickness_m: 0.0005
  segments: 30
material:
  preset: pa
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
