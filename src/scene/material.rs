//! The gel: a named preset of [`crate::model::material`] with optional overrides.

use serde::{Deserialize, Serialize};

use super::validate::{Checker, Num, Range};
use crate::model::material::{Material, PRESET_NAMES};

/// Which gel the robot is made of: a preset plus optional overrides (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Preset name, one of [`PRESET_NAMES`].
    pub preset: String,
    /// Dark reference shear modulus G_ref, Pa, > 0. Bounded only below: an absurd G
    /// overflows the first step, and the divergence guard stops the run there naming the
    /// quantity (tests/divergence_guard.rs uses 1e308 as its trigger; nothing within the
    /// other ranges blows up).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus_pa: Option<f64>,
    /// Swelling relaxation time τ_sw, s, (0, 1e6] (≈ 12 days; the chapter-4 gel takes
    /// minutes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swelling_time_s: Option<f64>,
    /// Nanowire reinforcement γ (eq. 4.2), dimensionless, [0, 1e4] (E along the wires
    /// up to ≈ 4e4 G; the stability suite runs 100).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reinforcement_gamma: Option<f64>,
    /// Remanent magnetization along the wires, A/m, |M| <= 1e6 (sign flips it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub magnetization_a_per_m: Option<f64>,
    /// Density of the swollen gel, kg/m³, (0, 2e4] (the bound of the medium's density).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_per_m3: Option<f64>,
    /// Kelvin–Voigt damping time η/G, s, [0, 1e3] (the gels are near 0.016 s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_time_s: Option<f64>,
    /// Quantum yield Ψ of MCH⁺ → SP, (0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantum_yield: Option<f64>,
    /// Dark back-reaction rate k_D, 1/s, [0, 1e6].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dark_rate_per_s: Option<f64>,
}

impl MaterialSpec {
    /// The overrides with their key and allowed range, in schema order.
    fn overrides(&self) -> [(&'static str, Option<f64>, Range); 8] {
        [
            (
                "shear_modulus_pa",
                self.shear_modulus_pa,
                Range::positive("Pa"),
            ),
            (
                "swelling_time_s",
                self.swelling_time_s,
                Range::open_closed(0.0, 1e6, "s"),
            ),
            (
                "reinforcement_gamma",
                self.reinforcement_gamma,
                Range::closed(0.0, 1e4, ""),
            ),
            (
                "magnetization_a_per_m",
                self.magnetization_a_per_m,
                Range::symmetric(1e6, "A/m"),
            ),
            (
                "density_kg_per_m3",
                self.density_kg_per_m3,
                Range::open_closed(0.0, 2e4, "kg/m³"),
            ),
            (
                "damping_time_s",
                self.damping_time_s,
                Range::closed(0.0, 1e3, "s"),
            ),
            (
                "quantum_yield",
                self.quantum_yield,
                Range::open_closed(0.0, 1.0, ""),
            ),
            (
                "dark_rate_per_s",
                self.dark_rate_per_s,
                Range::closed(0.0, 1e6, "1/s"),
            ),
        ]
    }

    pub(crate) fn check(&self, c: &mut Checker) {
        if !PRESET_NAMES.contains(&self.preset.as_str()) {
            c.fail(
                "preset",
                Some(format!("{:?}", self.preset)),
                format!(
                    "unknown preset; expected one of {}",
                    PRESET_NAMES.join(", ")
                ),
            );
        }
        for (name, value, range) in self.overrides() {
            if let Some(value) = value {
                c.range(name, value, range);
            }
        }
    }

    /// The preset with the overrides applied. Panics only if the preset is unknown, which
    /// a loaded (validated) scene rules out.
    pub fn resolve(&self) -> Material {
        let mut m = Material::preset(&self.preset)
            .unwrap_or_else(|| panic!("unknown material preset {:?}", self.preset));
        let set = |field: &mut f64, value: Option<f64>| {
            if let Some(v) = value {
                *field = v;
            }
        };
        if let Some(g) = self.shear_modulus_pa {
            m.reference_shear_modulus_pa = Some(g);
        }
        set(&mut m.swelling_time_s, self.swelling_time_s);
        set(&mut m.reinforcement_gamma, self.reinforcement_gamma);
        set(&mut m.magnetization_a_per_m, self.magnetization_a_per_m);
        set(&mut m.density_kg_per_m3, self.density_kg_per_m3);
        set(&mut m.damping_time_s, self.damping_time_s);
        set(&mut m.quantum_yield, self.quantum_yield);
        set(&mut m.dark_rate_per_s, self.dark_rate_per_s);
        let changed: Vec<String> = self
            .overrides()
            .iter()
            .filter_map(|(k, v, _)| v.map(|v| format!("{k} = {}", Num(v))))
            .collect();
        if !changed.is_empty() {
            m.source = format!(
                "{}; overridden by the scene: {}",
                m.source,
                changed.join(", ")
            );
        }
        m
    }
}
