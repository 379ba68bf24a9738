# One uniform magnetic field B(t) (one step of a FieldCommand program).
uint8 OFF=0
uint8 CONSTANT=1
uint8 ROTATING=2
uint8 OSCILLATING=3
uint8 kind

# How long this step is held, s (programs only; ignored for a single field).
float64 duration_s
# Amplitude |B| of the rotating or oscillating part, T, in [0, 1].
float64 amplitude_t
# Frequency, Hz, in [0, 1000].
float64 frequency_hz
# Phase at the step's start, rad.
float64 phase_rad
# ROTATING: B turns from basis_u toward basis_v (the plane), with sense +1 (u toward v)
# or -1; basis_v is made orthonormal to basis_u on receipt.
geometry_msgs/Vector3 basis_u
geometry_msgs/Vector3 basis_v
int8 sense
# OSCILLATING: B = offset_t + amplitude sin(2 pi f t + phase) axis.
geometry_msgs/Vector3 axis
# CONSTANT: the field; ROTATING and OSCILLATING: a constant bias added to it, T.
geometry_msgs/Vector3 offset_t
