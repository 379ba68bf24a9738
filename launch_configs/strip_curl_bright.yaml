# The stability suite's hardest contact case (issue 7): the free SP1 strip of strip_lit.yaml
# under 4800 mW/cm² from above, with self-contact. The bleaching front curls the strip
# until its ends meet and it rolls up against itself, with up to 100 contact points between
# its own pieces switching between stick and slip. τ_sw is shortened to 10 s so the curl
# forms within the run (the pieces first touch at ≈ 3.9 s at 15 to 60 segments). The
# hardest steps take 21 Newton iterations (`gelsim run` prints the most), within the
# default cap of 50.
name: strip curled shut by bright light
description: "30 x 5 x 0.5 mm SP1 strip, 4800 mW/cm² from above, tau_sw 10 s, curls onto itself"
duration_s: 10
robot:
  kind: strip
  length_m: 0.030
  width_m: 0.005
  thickness_m: 0.0005
  segments: 30
material:
  preset: sp1
  swelling_time_s: 10
  reinforcement_gamma: 0
lights:
  - name: top
    direction: [0, 0, -1]
    intensity_mw_per_cm2: 4800
environment:
  gravity_m_per_s2: [0, 0, 0]
solver:
  dt_s: 0.01
  chemistry_dt_s: 0.5
