//! Drive commands for a running simulation (light, field), validated with the same rules
//! as the scene file, so a bad command is rejected with the field and the allowed range.

use super::error::Violation;
use super::field::FieldSpec;
use super::light::{Light, Spot};
use super::validate::Checker;

/// A change of the drive, from any adapter (ROS 2, IPC, a script). It takes effect at the
/// next mechanics step.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Set (or add) a light source, on from now until the next command for it.
    Light(Light),
    /// Replace the field program; its time origin is the step the command lands on.
    Field(FieldSpec),
}

impl Light {
    /// A light source from its parts: propagation direction (any non-zero vector),
    /// intensity in W/m², optional footprint.
    pub fn new(
        name: impl Into<String>,
        direction: [f64; 3],
        intensity_w_per_m2: f64,
        spot: Option<Spot>,
    ) -> Self {
        Light {
            name: name.into(),
            direction,
            intensity_w_per_m2: Some(intensity_w_per_m2),
            intensity_mw_per_cm2: None,
            spot,
            start_s: 0.0,
            stop_s: None,
        }
    }
}

impl Command {
    /// Check and normalise (unit directions, orthonormal bases); every problem at once,
    /// keys prefixed `light.` or `field.`.
    pub fn validate(&mut self) -> Result<(), Vec<Violation>> {
        let mut c = Checker::default();
        match self {
            Command::Light(light) => c.within("light", |c| light.check(c)),
            Command::Field(field) => c.within("field", |c| field.check(c)),
        }
        let violations = c.finish();
        if violations.is_empty() {
            Ok(())
        } else {
            Err(violations)
        }
    }
}
