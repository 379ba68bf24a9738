# Hard-magnetic elastica benchmark: a 15 mm SP1 cantilever magnetised along its axis,
# clamped at its root, in a uniform field perpendicular to it. 43.6 mT gives
# β = A M B L² / EI ≈ 5 (tip angle ≈ 69.6°, tip at x/L ≈ 0.612, z/L ≈ 0.714).
name: magnetic cantilever
description: "beta ~ 5 hard-magnetic elastica, settles under Kelvin-Voigt damping"
duration_s: 5
robot:
  kind: strip
  length_m: 0.015
  width_m: 0.005
  thickness_m: 0.0005
  segments: 20
  clamp: root
material:
  preset: sp1
field:
  kind: constant
  vector_t: [0, 0, 0.0436]
environment:
  gravity_m_per_s2: [0, 0, 0]
