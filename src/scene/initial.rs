//! How a run starts: optionally from a body already shaped by light.

use serde::{Deserialize, Serialize};

use super::validate::{Checker, Range};

/// Longest pre-exposure, s (a few swelling times is enough to settle).
const MAX_PRE_EXPOSURE_S: f64 = 1e5;
/// Most chemistry steps a pre-exposure may take (a few seconds of CPU).
const MAX_PRE_EXPOSURE_STEPS: f64 = 1e6;

/// The state at t = 0.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Initial {
    /// Expose the flat body to the lights as they are at t = 0 for this long before the
    /// run (photochemistry and swelling only), then start the mechanics in the resulting
    /// rest shape, s, [0, 1e5] and at most 1e6 chemistry steps; default 0 (start flat and dark). The thesis walkers are
    /// bent by light before the field is applied (ch. 4.5).
    pub pre_exposure_s: f64,
}

impl Initial {
    /// Check against the chemistry step `chemistry_dt_s` (if valid).
    pub(crate) fn check(&self, c: &mut Checker, chemistry_dt_s: Option<f64>) {
        let range = match chemistry_dt_s {
            Some(dt) if dt * MAX_PRE_EXPOSURE_STEPS < MAX_PRE_EXPOSURE_S => {
                Range::closed(0.0, dt * MAX_PRE_EXPOSURE_STEPS, "s")
                    .because("at most 1e6 steps of solver.chemistry_dt_s")
            }
            _ => Range::closed(0.0, MAX_PRE_EXPOSURE_S, "s"),
        };
        c.range("pre_exposure_s", self.pre_exposure_s, range);
    }
}
