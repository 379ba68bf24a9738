# A cantilever strip driven by a field program: hold, oscillate, rotate about a tilted basis.
name: strip program
duration_s: 30
robot:
  kind: strip
  length_m: 0.02
  width_m: 0.002
  thickness_m: 0.0003
  segments: 40
  clamp: root
material:
  preset: pa
field:
  kind: program
  repeat: true
  steps:
    - duration_s: 5
      field: {kind: constant, vector_t: [0, 0, 0.005]}
    - duration_s: 5
      field: {kind: oscillating, axis: [0, 0, 2], amplitude_t: 0.01, frequency_hz: 2}
    - duration_s: 5
      field:
        kind: rotating
        amplitude_t: 0.01
        frequency_hz: 0.5
        sense: cw
        basis_u: [1, 0, 0]
        basis_v: [1, 1, 0]
    - duration_s: 5
      field: {kind: off}
