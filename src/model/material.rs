//! Material presets of the thesis gels and the quantities derived from them.
//!
//! Every calibrated or doubtful number lives here, in a named preset with its source
//! (DESIGN.md §4, "parameter facts"); nothing else in the code carries material numbers.

use super::constants::{AVOGADRO_PER_MOL, BOLTZMANN_J_PER_K, LIGHT_SPEED_M_PER_S, PLANCK_J_S};
use serde::Serialize;

/// Whether a molar absorptivity is given for base-e or base-10 Beer–Lambert decay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AbsorptivityBase {
    /// I(z) = I₀ exp(−ε c z) (eq. 2.3 as written in the thesis).
    Natural,
    /// I(z) = I₀ 10^(−ε c z).
    Decadic,
}

/// How the local shear modulus depends on the SP fraction r of a layer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "law")]
pub enum StiffeningLaw {
    /// Affine network at the local free-swollen state: G = k_B T φ(r)^{1/3} / (v_m N_x)
    /// (eq. 1.25 with the reference-state bookkeeping of ch. 1.4.1). At most ×1.7 for SP1.
    FloryRehner,
    /// Empirical light stiffening of the peptide-amphiphile gel (ch. 5.5, fig. 5.6):
    /// G = G_ref · (1 + (ratio − 1) r).
    Empirical {
        /// G(r = 1) / G(r = 0), dimensionless.
        lit_to_dark_ratio: f64,
    },
}

/// One hydrogel: network, photochemistry, swelling kinetics, elasticity, magnetism.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Material {
    /// Preset name as used in scene files.
    pub name: String,
    /// Where the numbers come from.
    pub source: String,
    /// Temperature T, K (table 2.1).
    pub temperature_k: f64,
    /// Monomer volume v_m, m³ (table 2.1).
    pub monomer_volume_m3: f64,
    /// Mean number of monomers between crosslinks N_x, dimensionless (table 2.1).
    pub segments_between_crosslinks: f64,
    /// Polymer volume fraction of the dark, free-swollen reference state φ₀ (table 2.1).
    pub reference_polymer_fraction: f64,
    /// Light interaction parameter α of U_photo (eq. 2.7, 2.8), dimensionless.
    pub photo_interaction_alpha: f64,
    /// Molar absorptivity ε of MCH⁺, m²/mol (table 2.1: 10⁶ L/(mol·m) = 10³ m²/mol).
    pub molar_absorptivity_m2_per_mol: f64,
    /// Base of ε.
    pub absorptivity_base: AbsorptivityBase,
    /// Fraction of monomers that are chromophores f (eq. 2.4).
    pub chromophore_fraction: f64,
    /// Quantum yield Ψ of MCH⁺ → SP, reactions per photon (eq. 2.2).
    pub quantum_yield: f64,
    /// Wavelength of the absorbed light, m (table 2.1: 410 nm).
    pub wavelength_m: f64,
    /// Dark back-reaction rate k_D, 1/s (eq. 2.1).
    pub dark_rate_per_s: f64,
    /// Swelling relaxation time τ_sw, s (DESIGN.md §4.3).
    pub swelling_time_s: f64,
    /// Shear modulus of the dark reference state, Pa; `None` derives it from the
    /// network as k_B T φ₀^{1/3} / (v_m N_x).
    pub reference_shear_modulus_pa: Option<f64>,
    /// Dependence of G on the local SP fraction.
    pub stiffening: StiffeningLaw,
    /// Nanowire reinforcement γ of U_aniso (eq. 4.2), dimensionless.
    pub reinforcement_gamma: f64,
    /// Mass density of the swollen gel, kg/m³.
    pub density_kg_per_m3: f64,
    /// Remanent magnetization of the gel along the nanowires, A/m.
    pub magnetization_a_per_m: f64,
    /// Kelvin–Voigt damping time η/G of the network, s.
    pub damping_time_s: f64,
}

/// Names of the shipped presets, as accepted by [`Material::preset`].
pub const PRESET_NAMES: [&str; 5] = ["sp1", "sp1_walker", "sp2", "sp2_walker", "pa"];

impl Material {
    /// The table 2.1 gel (SP1 photoswitch, chapters 2 and 4).
    pub fn sp1() -> Self {
        Material {
            name: "sp1".into(),
            source: "thesis table 2.1 (photochemistry, network); ch. 4.3 and DESIGN.md §4 \
                     (τ_sw 300–600 s → 450 s; 0.5 wt% Ni → 150 A/m); γ, density and damping \
                     are estimates (see field docs)"
                .into(),
            temperature_k: 298.0,
            monomer_volume_m3: 3.0e-29,
            segments_between_crosslinks: 25_000.0,
            reference_polymer_fraction: 0.05,
            photo_interaction_alpha: 0.0925,
            molar_absorptivity_m2_per_mol: 1.0e3,
            absorptivity_base: AbsorptivityBase::Natural,
            chromophore_fraction: 0.05,
            quantum_yield: 0.01916,
            wavelength_m: 410e-9,
            dark_rate_per_s: 0.05,
            swelling_time_s: 450.0,
            reference_shear_modulus_pa: None,
            stiffening: StiffeningLaw::FloryRehner,
            // Not given in the thesis (calibrated there from fig. S11 of ref. [6]); a
            // moderate reinforcement, E_A/E_⊥ = 7/3.5 = 2.
            reinforcement_gamma: 1.0,
            // 95 vol% water + 5 vol% PNIPAM (1.1 g/cm³) + 0.5 wt% Ni.
            density_kg_per_m3: 1010.0,
            magnetization_a_per_m: 150.0,
            // Loss tangent ≈ 0.1 at 1 Hz (fig. 5.6a): η/G = tan δ / ω ≈ 0.016 s.
            damping_time_s: 0.016,
        }
    }

    /// The faster-bleaching SP2 gel of ch. 4.6: bends, then flattens under continued
    /// light at 23.5–33 mW/cm² within about 900 s (fig. 4.4 B–C).
    pub fn sp2() -> Self {
        Material {
            name: "sp2".into(),
            source: "sp1 with faster photoisomerization (ch. 4.6). Ψ calibrated so that the \
                     SP2 cross lit level from below at 23.5 mW/cm² bends and then flattens \
                     within the 900 s of fig. 4.4 B–C (each limb below a tenth of its peak \
                     bend at 900 s, tests/rest_shape.rs); k_D and τ_sw are estimates. There \
                     a₀ = Ψε'Φ/k_D ≈ 320: the steady bleached depth a₀ℓ ≈ 2.3 mm is 4.6× \
                     the sheet, so a limb lit at 0.22 of the lamp or more still bleaches \
                     through (at Ψ = 0.2, a₀ ≈ 80, it was 1.16×: a limb tilted 30° from the \
                     light kept its gradient and its bend)"
                .into(),
            quantum_yield: 0.8,
            dark_rate_per_s: 0.002,
            swelling_time_s: 300.0,
            ..Material::sp1()
        }
    }

    /// The peptide-amphiphile gel of chapter 5 (swimmer): ≈ 60× faster actuation
    /// (τ_sw ≈ 15 s), stiffening ×4 under light (1.5 → 6 kPa, fig. 5.6, read as kPa).
    pub fn pa() -> Self {
        Material {
            name: "pa".into(),
            source: "ch. 5.5 and fig. 5.6 (G 1.5 → 6 kPa, τ_sw ≈ 15 s); chemistry 10× faster \
                     than sp1 and f = 0.01 (optical depth ≈ 14 at 0.5 mm) are calibrated so \
                     that light both bends and stiffens the wing; density makes the swimmer \
                     neutral with its 0.5 µL bubble (§5.4)"
                .into(),
            chromophore_fraction: 0.01,
            quantum_yield: 0.19,
            dark_rate_per_s: 0.5,
            swelling_time_s: 15.0,
            reference_shear_modulus_pa: Some(1500.0),
            stiffening: StiffeningLaw::Empirical {
                lit_to_dark_ratio: 4.0,
            },
            // Calibrated, not measured: §5.4 says the ≈ 0.5 µL bubble (≈ 5 µN) carries the
            // swimmer, which then hovers (fig. 5.3b, no net motion). A 30 × 5 × 0.5 mm sheet
            // (75 µL) is neutral with it in water when ρ = ρ_w (1 + 0.5/75) ≈ 1004.86 kg/m³;
            // the sp1 estimate (1010) would sink it at ≈ 5 mm/s.
            density_kg_per_m3: 998.21 * (1.0 + 0.5 / 75.0),
            ..Material::sp1()
        }
    }

    /// The sp1 gel of the chapter-4 walkers with the magnetization calibrated so that the
    /// walker rocks instead of flipping over (see `source`).
    pub fn sp1_walker() -> Self {
        Material {
            name: "sp1_walker".into(),
            source: "sp1 with M = 30 A/m: calibrated, not measured. At the 150 A/m of \
                     0.5 wt% Ni fully remanent, the magnetic torque on the whole cross \
                     (M·B·V) is about 5× the net-weight torque that holds it on its feet in \
                     water: under 11.5–16 mT the lit cross flips onto its back instead of \
                     rocking from foot to foot as in fig. 4.2C. Criterion: the largest round \
                     M at which the shipped lit cross flips nowhere in the thesis's range \
                     (11.5–16 mT, 0.3–0.7 Hz); the worst case, 16 mT at 0.3 Hz, flips it \
                     from 35 A/m up. 30 A/m is 0.1 wt% Ni fully remanent, or 0.5 wt% at a \
                     fifth of the wires' remanence"
                .into(),
            magnetization_a_per_m: 30.0,
            ..Material::sp1()
        }
    }

    /// The transient SP2 walker of ch. 4.6: sp2 with the walker magnetization of
    /// [`Material::sp1_walker`] (same cross, same nanowires).
    pub fn sp2_walker() -> Self {
        Material {
            name: "sp2_walker".into(),
            source: "sp2 with the calibrated walker magnetization of sp1_walker".into(),
            magnetization_a_per_m: Material::sp1_walker().magnetization_a_per_m,
            ..Material::sp2()
        }
    }

    /// A shipped preset by name, or `None`.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "sp1" => Some(Self::sp1()),
            "sp1_walker" => Some(Self::sp1_walker()),
            "sp2" => Some(Self::sp2()),
            "sp2_walker" => Some(Self::sp2_walker()),
            "pa" => Some(Self::pa()),
            _ => None,
        }
    }

    /// Shear modulus of the dark reference state, Pa: the preset's measured value, or the
    /// network's k_B T φ₀^{1/3} / (v_m N_x) (ch. 1.4.1; 2021 Pa for table 2.1).
    pub fn dark_shear_modulus_pa(&self) -> f64 {
        self.reference_shear_modulus_pa.unwrap_or_else(|| {
            self.dry_network_modulus_pa() * self.reference_polymer_fraction.cbrt()
        })
    }

    /// Thermal energy k_B T, J.
    pub fn thermal_energy_j(&self) -> f64 {
        BOLTZMANN_J_PER_K * self.temperature_k
    }

    /// Dry-network modulus k_B T / (v_m N_x), Pa (5486 Pa for table 2.1).
    pub fn dry_network_modulus_pa(&self) -> f64 {
        self.thermal_energy_j() / (self.monomer_volume_m3 * self.segments_between_crosslinks)
    }

    /// Mixing energy scale k_B T / v_m, Pa (eq. 1.26).
    pub fn mixing_modulus_pa(&self) -> f64 {
        self.thermal_energy_j() / self.monomer_volume_m3
    }

    /// Chromophore concentration in the reference state with all switches in MCH⁺,
    /// c_ref = f φ₀ / (v_m N_A), mol/m³ (eq. 2.4 at r_mch = 1, φ = φ₀).
    pub fn chromophore_concentration_mol_per_m3(&self) -> f64 {
        self.chromophore_fraction * self.reference_polymer_fraction
            / (self.monomer_volume_m3 * AVOGADRO_PER_MOL)
    }

    /// Absorptivity ε' for base-e decay, m²/mol.
    pub fn natural_absorptivity_m2_per_mol(&self) -> f64 {
        match self.absorptivity_base {
            AbsorptivityBase::Natural => self.molar_absorptivity_m2_per_mol,
            AbsorptivityBase::Decadic => {
                self.molar_absorptivity_m2_per_mol * std::f64::consts::LN_10
            }
        }
    }

    /// Photon flux in einstein/(m²·s) carried by an intensity in W/m² at the material's
    /// wavelength: Φ = I λ / (h c N_A). (The thesis's k_L omits the 1/N_A.)
    pub fn photon_flux_einstein(&self, intensity_w_per_m2: f64) -> f64 {
        intensity_w_per_m2 * self.wavelength_m
            / (PLANCK_J_S * LIGHT_SPEED_M_PER_S * AVOGADRO_PER_MOL)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_2_1_derived_numbers() {
        let m = Material::sp1();
        // DESIGN.md §4: k_B T/(v_m N_x) = 5486 Pa; rounding of the quoted value → 1 Pa.
        assert!((m.dry_network_modulus_pa() - 5486.0).abs() < 1.0);
        // Optical depth ε' c_ref h of a 0.5 mm sheet ≈ 69 (DESIGN.md §4.1), quoted to 2 digits.
        let depth =
            m.natural_absorptivity_m2_per_mol() * m.chromophore_concentration_mol_per_m3() * 0.5e-3;
        assert!((depth - 69.0).abs() < 0.5, "optical depth {depth}");
    }

    #[test]
    fn presets_are_found_by_name() {
        for name in PRESET_NAMES {
            assert_eq!(Material::preset(name).unwrap().name, name);
        }
        assert!(Material::preset("nope").is_none());
    }
}
