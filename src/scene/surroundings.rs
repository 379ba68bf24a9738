//! Solid surroundings: a floor (flat or inclined) and box obstacles.

use serde::{Deserialize, Serialize};

use super::validate::{Checker, Range};

/// Floor height, m.
const HEIGHT_M: Range = Range::symmetric(1e3, "m");
/// Incline angle, degrees (a wall at 90° is not a floor).
const INCLINE_DEG: Range = Range::open(-90.0, 90.0, "deg");
/// Coulomb friction coefficient (the thesis assumes no slip: μ of several, §4.5.1).
const FRICTION: Range = Range::closed(0.0, 100.0, "");
/// Box centre coordinates, m.
const CENTER_M: Range = Range::symmetric(1e3, "m");
/// Box edge lengths, m.
const SIZE_M: Range = Range::open_closed(0.0, 1e3, "m");
/// Box yaw about world z, degrees.
const YAW_DEG: Range = Range::symmetric(360.0, "deg");

/// Default floor friction: high enough that legs do not slip (thesis §4.5.1).
const DEFAULT_FRICTION: f64 = 5.0;

fn default_friction() -> f64 {
    DEFAULT_FRICTION
}

/// A rigid floor under the robot. With an incline the surface rises along +x
/// (z = height + x·tan(incline)), and the robot is placed in the floor's frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Floor {
    /// Height of the surface at x = 0, m, |h| <= 1e3; default 0.
    #[serde(default)]
    pub height_m: f64,
    /// Slope about world y, degrees, (−90, 90); positive rises along +x; default 0.
    #[serde(default)]
    pub incline_deg: f64,
    /// Coulomb friction coefficient against the gel, [0, 100]; default 5.
    #[serde(default = "default_friction")]
    pub friction: f64,
}

/// A rigid box obstacle resting in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxObstacle {
    /// Centre, m, each |x| <= 1e3.
    pub center_m: [f64; 3],
    /// Edge lengths along its own axes, m, each in (0, 1e3].
    pub size_m: [f64; 3],
    /// Rotation about world z, degrees, [−360, 360]; default 0.
    #[serde(default)]
    pub yaw_deg: f64,
    /// Coulomb friction coefficient against the gel, [0, 100]; default 5.
    #[serde(default = "default_friction")]
    pub friction: f64,
}

impl Floor {
    pub(crate) fn check(&self, c: &mut Checker) {
        c.range("height_m", self.height_m, HEIGHT_M);
        c.range("incline_deg", self.incline_deg, INCLINE_DEG);
        c.range("friction", self.friction, FRICTION);
    }
}

impl BoxObstacle {
    pub(crate) fn check(&self, c: &mut Checker) {
        c.components("center_m", &self.center_m, CENTER_M);
        c.components("size_m", &self.size_m, SIZE_M);
        c.range("yaw_deg", self.yaw_deg, YAW_DEG);
        c.range("friction", self.friction, FRICTION);
    }
}
