//! Magnetic field programs B(t) (DESIGN.md §4.5): constant, rotating, oscillating,
//! piecewise in time, or a vector set directly. Uniform in space, tesla.

use nalgebra::Vector3;
use std::f64::consts::TAU;

/// A uniform field as a function of time.
#[derive(Debug, Clone, PartialEq)]
pub enum FieldProgram {
    /// B = 0.
    Off,
    /// A fixed vector, T (also what a streamed "set vector" command holds).
    Constant(Vector3<f64>),
    /// B = offset + A (cos φ(t) u + sin φ(t) v), φ(t) = 2π f t + φ₀; `u`, `v` orthonormal, and the
    /// sense (u → v or v → u) is folded into `v`.
    Rotating {
        /// Amplitude, T.
        amplitude_t: f64,
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Phase at t = 0, rad.
        phase_rad: f64,
        /// First in-plane axis (unit).
        u: Vector3<f64>,
        /// Second in-plane axis (unit, ⟂ u); the field turns from u toward v.
        v: Vector3<f64>,
        /// Constant bias, T.
        offset_t: Vector3<f64>,
    },
    /// B = offset + A sin(2π f t + φ₀) axis.
    Oscillating {
        /// Amplitude, T.
        amplitude_t: f64,
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Phase at t = 0, rad.
        phase_rad: f64,
        /// Unit axis.
        axis: Vector3<f64>,
        /// Constant part, T.
        offset_t: Vector3<f64>,
    },
    /// Consecutive programs, each for its duration (thesis fig. 4.3 steering); each step's
    /// own clock starts at zero. After the last step the program repeats or holds the
    /// last step's program with its clock running on.
    Piecewise {
        /// (duration s, program) in order.
        steps: Vec<(f64, FieldProgram)>,
        /// Start over after the last step.
        repeat: bool,
    },
}

impl FieldProgram {
    /// Field at sim time `t_s`, T.
    pub fn at(&self, t_s: f64) -> Vector3<f64> {
        match self {
            FieldProgram::Off => Vector3::zeros(),
            FieldProgram::Constant(b) => *b,
            FieldProgram::Rotating {
                amplitude_t,
                frequency_hz,
                phase_rad,
                u,
                v,
                offset_t,
            } => {
                let (s, c) = (TAU * frequency_hz * t_s + phase_rad).sin_cos();
                offset_t + *amplitude_t * (c * u + s * v)
            }
            FieldProgram::Oscillating {
                amplitude_t,
                frequency_hz,
                phase_rad,
                axis,
                offset_t,
            } => offset_t + *amplitude_t * (TAU * frequency_hz * t_s + phase_rad).sin() * axis,
            FieldProgram::Piecewise { steps, repeat } => {
                let total: f64 = steps.iter().map(|(d, _)| d).sum();
                let mut local = if *repeat && total > 0.0 {
                    t_s.rem_euclid(total)
                } else {
                    t_s
                };
                for (i, (duration, program)) in steps.iter().enumerate() {
                    if local < *duration || i + 1 == steps.len() {
                        return program.at(local);
                    }
                    local -= duration;
                }
                Vector3::zeros()
            }
        }
    }

    /// True when the field is identically zero.
    pub fn is_off(&self) -> bool {
        match self {
            FieldProgram::Off => true,
            FieldProgram::Constant(b) => *b == Vector3::zeros(),
            FieldProgram::Rotating {
                amplitude_t,
                offset_t,
                ..
            } => *amplitude_t == 0.0 && *offset_t == Vector3::zeros(),
            FieldProgram::Oscillating {
                amplitude_t,
                offset_t,
                ..
            } => *amplitude_t == 0.0 && *offset_t == Vector3::zeros(),
            FieldProgram::Piecewise { steps, .. } => steps.iter().all(|(_, p)| p.is_off()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rotating_yz(sense: f64) -> FieldProgram {
        FieldProgram::Rotating {
            amplitude_t: 0.01,
            frequency_hz: 0.5,
            phase_rad: 0.0,
            u: Vector3::y(),
            v: sense * Vector3::z(),
            offset_t: Vector3::zeros(),
        }
    }

    #[test]
    fn rotating_field_turns_from_u_toward_v_at_constant_magnitude() {
        let p = rotating_yz(1.0);
        assert!((p.at(0.0) - Vector3::new(0.0, 0.01, 0.0)).norm() < 1e-15);
        // A quarter period (0.5 s at 0.5 Hz) later it points along v.
        assert!((p.at(0.5) - Vector3::new(0.0, 0.0, 0.01)).norm() < 1e-15);
        for t in [0.1, 0.37, 1.9] {
            assert!((p.at(t).norm() - 0.01).abs() < 1e-15);
        }
        assert!((rotating_yz(-1.0).at(0.5) - Vector3::new(0.0, 0.0, -0.01)).norm() < 1e-15);
    }

    #[test]
    fn piecewise_program_switches_and_repeats() {
        let a = FieldProgram::Constant(Vector3::x());
        let b = FieldProgram::Constant(Vector3::y());
        let once = FieldProgram::Piecewise {
            steps: vec![(1.0, a.clone()), (2.0, b.clone())],
            repeat: false,
        };
        assert_eq!(once.at(0.5), Vector3::x());
        assert_eq!(once.at(1.5), Vector3::y());
        assert_eq!(once.at(10.0), Vector3::y());
        let looped = FieldProgram::Piecewise {
            steps: vec![(1.0, a), (2.0, b)],
            repeat: true,
        };
        assert_eq!(looped.at(3.5), Vector3::x());
        assert_eq!(looped.at(4.5), Vector3::y());
        assert!(!looped.is_off());
        assert!(FieldProgram::Off.is_off());
    }

    #[test]
    fn oscillating_field_has_offset_and_axis() {
        let p = FieldProgram::Oscillating {
            amplitude_t: 0.002,
            frequency_hz: 1.0,
            phase_rad: 0.0,
            axis: Vector3::z(),
            offset_t: Vector3::new(0.001, 0.0, 0.0),
        };
        assert!((p.at(0.25) - Vector3::new(0.001, 0.0, 0.002)).norm() < 1e-15);
        assert!((p.at(0.0) - Vector3::new(0.001, 0.0, 0.0)).norm() < 1e-15);
    }
}
