//! The surrounding fluid (`environment.medium`) and an optional bubble (`environment.bubble`).

use serde::{Deserialize, Deserializer, Serialize};

use super::tagged::{self, NoFields, Tagged};
use super::validate::{Checker, Range};
use crate::model::fluid::Medium;

/// Fluid density, kg/m³ (gases ≈ 1 up to mercury 13 534).
const DENSITY_KG_PER_M3: Range = Range::open_closed(0.0, 2e4, "kg/m³");
/// Dynamic viscosity, Pa·s (gases ≈ 1e-5 up to very viscous syrups).
const VISCOSITY_PA_S: Range = Range::open_closed(0.0, 1e3, "Pa·s");
/// Bubble volume, µL.
const BUBBLE_VOLUME_UL: Range = Range::open_closed(0.0, 1e3, "µL");
/// Bubble attachment point, each coordinate in the piece frame, m.
const OFFSET_M: Range = Range::symmetric(1.0, "m");

/// 1 µL in m³.
pub const M3_PER_MICROLITRE: f64 = 1e-9;

/// The medium around the robot, chosen by `kind`; default none (dry).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MediumSpec {
    /// No fluid: no drag, added mass or buoyancy.
    #[default]
    None,
    /// Water at 20 °C ([`Medium::water_20c`]).
    Water,
    /// A Newtonian fluid with the given properties.
    Custom(CustomMedium),
}

/// A Newtonian fluid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CustomMedium {
    /// Density ρ_f, kg/m³, (0, 2e4].
    pub density_kg_per_m3: f64,
    /// Dynamic viscosity μ, Pa·s, (0, 1e3].
    pub viscosity_pa_s: f64,
}

impl Tagged for MediumSpec {
    const EXPECTING: &'static str = "a medium";
    const KINDS: &'static [&'static str] = &["none", "water", "custom"];

    fn variant<'de, D: Deserializer<'de>>(kind: &str, rest: D) -> Result<Self, D::Error> {
        match kind {
            "none" => NoFields::deserialize(rest).map(|_| MediumSpec::None),
            "water" => NoFields::deserialize(rest).map(|_| MediumSpec::Water),
            _ => CustomMedium::deserialize(rest).map(MediumSpec::Custom),
        }
    }
}

impl<'de> Deserialize<'de> for MediumSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        tagged::deserialize(d)
    }
}

impl MediumSpec {
    /// The fluid, or `None` when dry.
    pub fn resolve(&self) -> Option<Medium> {
        match self {
            MediumSpec::None => None,
            MediumSpec::Water => Some(Medium::water_20c()),
            MediumSpec::Custom(m) => Some(Medium {
                name: "custom".into(),
                density_kg_per_m3: m.density_kg_per_m3,
                viscosity_pa_s: m.viscosity_pa_s,
            }),
        }
    }

    pub(crate) fn check(&self, c: &mut Checker) {
        if let MediumSpec::Custom(m) = self {
            c.range("density_kg_per_m3", m.density_kg_per_m3, DENSITY_KG_PER_M3);
            c.range("viscosity_pa_s", m.viscosity_pa_s, VISCOSITY_PA_S);
        }
    }
}

/// A gas bubble stuck to the robot (thesis §5.4: ≈ 0.5 µL lifts ≈ 5 µN).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BubbleSpec {
    /// Volume, µL, (0, 1e3].
    pub volume_ul: f64,
    /// Piece it sits on, 0..pieces; default the body centre (a walker's hub, a strip's
    /// middle piece).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segment: Option<u32>,
    /// Attachment point in the piece frame, m, each |x| <= 1; default the top of the
    /// body's middle: (0, 0, thickness/2) on the default piece, except for a strip with an
    /// even piece count, where it is the root end of piece n/2 (the strip's midpoint).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset_m: Option<[f64; 3]>,
}

impl BubbleSpec {
    /// Check; `pieces` is the robot's number of pieces, if valid; `wet` whether a medium
    /// is set.
    pub(crate) fn check(&self, c: &mut Checker, pieces: Option<u32>, wet: bool) {
        if !wet {
            c.fail(
                "",
                None,
                "a bubble needs a fluid: set environment.medium.kind to water or custom",
            );
        }
        c.range("volume_ul", self.volume_ul, BUBBLE_VOLUME_UL);
        if let (Some(segment), Some(n)) = (self.segment, pieces) {
            c.count("segment", segment, 0, n - 1);
        }
        if let Some(offset) = &self.offset_m {
            c.components("offset_m", offset, OFFSET_M);
        }
    }
}
