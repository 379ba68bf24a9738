//! How a run starts: optionally from a body already shaped by light.

use serde::{Deserialize, Serialize};

use super::validate::{Checker, Range};

/// Pre-exposure duration, s (a few swelling times is enough to settle).
const PRE_EXPOSURE_S: Range = Range::closed(0.0, 1e5, "s");

/// The state at t = 0.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Initial {
    /// Expose the flat body to the lights as they are at t = 0 for this long before the
    /// run (photochemistry and swelling only), then start the mechanics in the resulting
    /// rest shape, s, [0, 1e5]; default 0 (start flat and dark). The thesis walkers are
    /// bent by light before the field is applied (ch. 4.5).
    pub pre_exposure_s: f64,
}

impl Initial {
    pub(crate) fn check(&self, c: &mut Checker) {
        c.range("pre_exposure_s", self.pre_exposure_s, PRE_EXPOSURE_S);
    }
}
