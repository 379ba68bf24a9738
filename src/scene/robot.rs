//! The robot body: a sheet strip (free or clamped) or a four-limbed walker.

use serde::{Deserialize, Deserializer, Serialize};

use super::tagged::{self, Tagged};
use super::validate::{Checker, Range};

/// Body lengths and widths, m.
const SIZE_M: Range = Range::open_closed(0.0, 1.0, "m");
/// Sheet thickness, m.
const THICKNESS_M: Range = Range::open_closed(0.0, 0.01, "m");
/// Nanowire angle to the long axis, degrees.
const WIRE_ANGLE_DEG: Range = Range::symmetric(90.0, "deg");
/// Placement: each coordinate, m.
const POSITION_M: Range = Range::symmetric(1e3, "m");
/// Heading about world z, degrees.
const HEADING_DEG: Range = Range::symmetric(360.0, "deg");
/// Moduli of a strip's second half relative to the material's.
const HALF_MODULUS_FACTOR: Range = Range::open_closed(0.0, 100.0, "");

/// The robot body, chosen by `kind`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Robot {
    /// A rectangular sheet strip, free or clamped at its root.
    Strip(Strip),
    /// A walker: a hub with two legs and two arms.
    Walker(Walker),
}

/// A rectangular gel strip discretised along its length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Strip {
    /// Length along the long axis, m, (0, 1].
    pub length_m: f64,
    /// Width, m, (0, 1].
    pub width_m: f64,
    /// Thickness (the light travels through it), m, (0, 0.01].
    pub thickness_m: f64,
    /// Number of beam segments along the length, 1..=2000.
    pub segments: u32,
    /// Angle of the nanowires to the long axis, degrees, [-90, 90]; default 0.
    #[serde(default)]
    pub wire_angle_deg: f64,
    /// How the strip is held; default free.
    #[serde(default)]
    pub clamp: Clamp,
    /// Direction of the magnetization along the wires; default uniform.
    #[serde(default)]
    pub magnetization: Magnetization,
    /// Elastic moduli of the second half (the +x wing of a free strip at heading 0)
    /// relative to the material's, (0, 100]; default 1. Thesis fig. 5.7c models a swimmer
    /// with one wing 4× stiffer (G′ 6 vs 1.5).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub second_half_modulus_factor: f64,
    /// World position of the root (clamped) or centre (free), m, each |x| <= 1e3; default 0.
    #[serde(default)]
    pub position_m: [f64; 3],
    /// Rotation of the long axis about world z from +x, degrees, [-360, 360]; default 0.
    #[serde(default)]
    pub heading_deg: f64,
}

fn one() -> f64 {
    1.0
}

fn is_one(x: &f64) -> bool {
    *x == 1.0
}

/// How a strip's nanowires are magnetized.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Magnetization {
    /// One direction along the whole strip.
    #[default]
    Uniform,
    /// The two halves point away from the middle (a flapping swimmer, thesis fig. 5.1a).
    Mirrored,
}

/// How a strip is held.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Clamp {
    /// Free body.
    #[default]
    None,
    /// Cantilever, clamped at its first end.
    Root,
}

/// A walker: a rectangular hub with two legs (rear) and two arms (front), all of one
/// sheet of gel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Walker {
    /// Hub length along the walking direction, m, (0, 1].
    pub hub_length_m: f64,
    /// Hub width, m, (0, 1].
    pub hub_width_m: f64,
    /// Leg length, m, (0, 1].
    pub leg_length_m: f64,
    /// Arm length, m, (0, 1].
    pub arm_length_m: f64,
    /// Width of every limb, m, (0, 1].
    pub limb_width_m: f64,
    /// Sheet thickness, m, (0, 0.01].
    pub thickness_m: f64,
    /// Beam segments per limb, 1..=500.
    pub segments_per_limb: u32,
    /// Angle of the nanowires to the legs, degrees, [-90, 90]; default 0 (along the legs).
    #[serde(default)]
    pub wire_angle_deg: f64,
    /// World position of the hub centre, m, each |x| <= 1e3; default 0.
    #[serde(default)]
    pub position_m: [f64; 3],
    /// Rotation of the walking direction about world z from +x, degrees, [-360, 360];
    /// default 0.
    #[serde(default)]
    pub heading_deg: f64,
}

impl Tagged for Robot {
    const EXPECTING: &'static str = "a robot";
    const KINDS: &'static [&'static str] = &["strip", "walker"];

    fn variant<'de, D: Deserializer<'de>>(kind: &str, rest: D) -> Result<Self, D::Error> {
        match kind {
            "strip" => Strip::deserialize(rest).map(Robot::Strip),
            _ => Walker::deserialize(rest).map(Robot::Walker),
        }
    }
}

impl<'de> Deserialize<'de> for Robot {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        tagged::deserialize(d)
    }
}

impl Robot {
    /// Sheet thickness, m.
    pub fn thickness_m(&self) -> f64 {
        match self {
            Robot::Strip(s) => s.thickness_m,
            Robot::Walker(w) => w.thickness_m,
        }
    }

    /// Overall length of the body, m: the scale of its contact tolerances.
    pub fn scale_m(&self) -> f64 {
        match self {
            Robot::Strip(s) => s.length_m,
            Robot::Walker(w) => w.hub_length_m + 2.0 * w.leg_length_m,
        }
    }

    /// Number of rigid pieces of the body (a walker's hub counts as one).
    pub fn piece_count(&self) -> u32 {
        match self {
            Robot::Strip(s) => s.segments,
            Robot::Walker(w) => w.segments_per_limb.saturating_mul(4).saturating_add(1),
        }
    }

    /// Check every value; returns whether the thickness is valid (other checks use it).
    pub(crate) fn check(&self, c: &mut Checker) -> bool {
        match self {
            Robot::Strip(s) => {
                for (name, value) in [("length_m", s.length_m), ("width_m", s.width_m)] {
                    c.range(name, value, SIZE_M);
                }
                let thickness_ok = c.range("thickness_m", s.thickness_m, THICKNESS_M);
                c.count("segments", s.segments, 1, 2000);
                c.range(
                    "second_half_modulus_factor",
                    s.second_half_modulus_factor,
                    HALF_MODULUS_FACTOR,
                );
                place(c, s.wire_angle_deg, &s.position_m, s.heading_deg);
                thickness_ok
            }
            Robot::Walker(w) => {
                for (name, value) in [
                    ("hub_length_m", w.hub_length_m),
                    ("hub_width_m", w.hub_width_m),
                    ("leg_length_m", w.leg_length_m),
                    ("arm_length_m", w.arm_length_m),
                    ("limb_width_m", w.limb_width_m),
                ] {
                    c.range(name, value, SIZE_M);
                }
                let thickness_ok = c.range("thickness_m", w.thickness_m, THICKNESS_M);
                c.count("segments_per_limb", w.segments_per_limb, 1, 500);
                place(c, w.wire_angle_deg, &w.position_m, w.heading_deg);
                thickness_ok
            }
        }
    }
}

/// Checks shared by both bodies: wire angle and placement.
fn place(c: &mut Checker, wire_angle_deg: f64, position_m: &[f64; 3], heading_deg: f64) {
    c.range("wire_angle_deg", wire_angle_deg, WIRE_ANGLE_DEG);
    c.components("position_m", position_m, POSITION_M);
    c.range("heading_deg", heading_deg, HEADING_DEG);
}
