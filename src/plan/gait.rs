//! Field commands that walk and steer the cross walker (thesis §4.5, fig. 4.3).

use crate::scene::{Command, FieldSpec, Rotating};
use std::f64::consts::{PI, TAU};

/// Horizontal bias that turns the walker toward its direction, T: the 14.5 mT of the
/// steering scene (`launch_configs/walker_steering.yaml`, thesis fig. 4.3).
pub const STEERING_BIAS_T: f64 = 0.0145;

/// The rotating field that makes the walker walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gait {
    /// Field amplitude, T.
    pub amplitude_t: f64,
    /// Rotation frequency, Hz.
    pub frequency_hz: f64,
}

impl Gait {
    /// Walk along `heading_rad` (yaw about world z): the field turns in the vertical plane
    /// of the heading, from +z toward it, as in `walker_floor_lit.yaml` for heading 0.
    pub fn walk(&self, heading_rad: f64) -> Command {
        self.field(heading_rad, 0.0)
    }

    /// Turn toward `heading_rad`: the walking field of that heading plus the steering bias
    /// along it, which turns the magnetization (and the body) toward it.
    pub fn turn(&self, heading_rad: f64) -> Command {
        self.field(heading_rad, STEERING_BIAS_T)
    }

    /// One field period, s.
    pub fn period_s(&self) -> f64 {
        1.0 / self.frequency_hz
    }

    fn field(&self, heading_rad: f64, bias_t: f64) -> Command {
        let (s, c) = heading_rad.sin_cos();
        Command::Field(FieldSpec::Rotating(Rotating::in_basis(
            self.amplitude_t,
            self.frequency_hz,
            [0.0, 0.0, 1.0],
            [c, s, 0.0],
            [bias_t * c, bias_t * s, 0.0],
        )))
    }
}

/// `angle_rad` wrapped into (−π, π], rad.
pub fn wrap_angle(angle_rad: f64) -> f64 {
    let a = angle_rad.rem_euclid(TAU);
    if a > PI { a - TAU } else { a }
}
