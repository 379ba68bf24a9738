//! Spiropyran photochemistry through the sheet thickness (thesis eq. 2.1–2.5).
//!
//! Per layer i: dr/dt = k_L (1 − r) − k_D r (eq. 2.1) with k_L = Ψ ε' Φ̄_i, where Φ̄_i is
//! the layer-mean photon flux in einstein/(m²·s) and ε' the base-e molar absorptivity (the
//! photon flux replaces I/(hν) of eq. 2.2, which omits 1/N_A). Light decays as
//! dΦ/dZ = −ε' c_ref (1 − r) Φ (eq. 2.5 with φ = φ₀, i.e. concentrations of the reference
//! state, c_ref = f φ₀/(v_m N_A)).
//!
//! Scheme (DESIGN.md §4.1): with r frozen, one Beer–Lambert sweep from each lit face gives
//! the exact mean flux of every layer; then each layer takes the exact exponential step of
//! its linear ODE. Because layer i absorbs Φ_in,i (1 − e^{−τ_i}) = ε' c_ref (1 − r_i) Δz_i Φ̄_i,
//! the absorbed flux sums to Φ_in − Φ_out exactly, so Q = Σ r_i Δz_i follows
//! dQ/dt = (Ψ/c_ref)(Φ_in − Φ_out) − k_D Q up to the O(dt) splitting error alone.

use super::layers::LayerGrid;
use super::material::Material;

/// Rate constants of the MCH⁺ ⇌ SP switch and the light absorption of MCH⁺.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhotoKinetics {
    /// Quantum yield Ψ of MCH⁺ → SP, reactions per absorbed photon (eq. 2.2).
    pub quantum_yield: f64,
    /// Base-e molar absorptivity ε' of MCH⁺, m²/mol (eq. 2.5).
    pub absorptivity_m2_per_mol: f64,
    /// Chromophore concentration c_ref of the reference state, mol/m³ (eq. 2.4).
    pub concentration_mol_per_m3: f64,
    /// Dark back-reaction rate k_D, 1/s (eq. 2.1).
    pub dark_rate_per_s: f64,
}

impl PhotoKinetics {
    /// The kinetics of a material preset (ε converted to base e).
    pub fn from_material(material: &Material) -> Self {
        PhotoKinetics {
            quantum_yield: material.quantum_yield,
            absorptivity_m2_per_mol: material.natural_absorptivity_m2_per_mol(),
            concentration_mol_per_m3: material.chromophore_concentration_mol_per_m3(),
            dark_rate_per_s: material.dark_rate_per_s,
        }
    }

    /// Attenuation coefficient of the unbleached gel ε' c_ref, 1/m (1/ℓ, the inverse
    /// penetration depth).
    pub fn attenuation_per_m(&self) -> f64 {
        self.absorptivity_m2_per_mol * self.concentration_mol_per_m3
    }

    /// Forward rate k_L = Ψ ε' Φ for a photon flux Φ in einstein/(m²·s), 1/s (eq. 2.2).
    pub fn light_rate_per_s(&self, flux_einstein: f64) -> f64 {
        self.quantum_yield * self.absorptivity_m2_per_mol * flux_einstein
    }
}

/// Mean over a layer of optical depth τ of the flux e^{−τ s}, s ∈ [0, 1], per unit
/// entering flux: (1 − e^{−τ})/τ, evaluated with exp_m1 so that τ → 0 gives 1 without
/// cancellation.
fn mean_transmission(tau: f64) -> f64 {
    if tau > 0.0 {
        -(-tau).exp_m1() / tau
    } else {
        1.0
    }
}

/// SP fraction r of every layer of one sheet column.
#[derive(Debug, Clone, PartialEq)]
pub struct PhotoColumn {
    /// SP fraction r_i ∈ [0, 1] per layer, top face first.
    sp: Vec<f64>,
    /// Layer-mean flux of the current step from the top face, einstein/(m²·s) (scratch).
    mean_flux: Vec<f64>,
}

impl PhotoColumn {
    /// A dark-adapted column (all chromophores MCH⁺, r = 0) on `grid`.
    pub fn new(grid: &LayerGrid) -> Self {
        PhotoColumn {
            sp: vec![0.0; grid.layer_count()],
            mean_flux: vec![0.0; grid.layer_count()],
        }
    }

    /// SP fraction per layer, top face first.
    pub fn sp(&self) -> &[f64] {
        &self.sp
    }

    /// Advances every layer by `dt` s under incident photon fluxes `flux_top` and
    /// `flux_bottom` (einstein/(m²·s)) entering the top and bottom faces: Beer–Lambert
    /// sweeps with r frozen, then r ← r_∞ + (r − r_∞) e^{−(k_L + k_D) dt},
    /// r_∞ = k_L/(k_L + k_D). Stable for any dt ≥ 0; r stays in [0, 1].
    pub fn step(
        &mut self,
        grid: &LayerGrid,
        kinetics: &PhotoKinetics,
        flux_top: f64,
        flux_bottom: f64,
        dt: f64,
    ) {
        let attenuation = kinetics.attenuation_per_m();
        let dz = grid.thicknesses_m();
        let mut flux = flux_top;
        for ((mean, r), dz) in self.mean_flux.iter_mut().zip(&self.sp).zip(dz) {
            let tau = attenuation * (1.0 - r) * dz;
            *mean = flux * mean_transmission(tau);
            flux *= (-tau).exp();
        }
        // Bottom sweep: layer i is updated right after its own attenuation is read, and
        // only layers below it (already passed by this sweep) have changed, so every τ
        // uses the frozen r of the step start.
        let mut flux = flux_bottom;
        for ((mean_top, r), dz) in self.mean_flux.iter().zip(&mut self.sp).zip(dz).rev() {
            let tau = attenuation * (1.0 - *r) * dz;
            let mean = mean_top + flux * mean_transmission(tau);
            flux *= (-tau).exp();
            let forward = kinetics.light_rate_per_s(mean);
            let total = forward + kinetics.dark_rate_per_s;
            if total > 0.0 {
                let steady = forward / total;
                *r = steady + (*r - steady) * (-total * dt).exp();
            }
        }
    }

    /// Fraction of the flux entering one face that leaves through the other,
    /// exp(−Σ ε' c_ref (1 − r_i) Δz_i), dimensionless (the same in both directions).
    pub fn transmittance(&self, grid: &LayerGrid, kinetics: &PhotoKinetics) -> f64 {
        let depth: f64 = self
            .sp
            .iter()
            .zip(grid.thicknesses_m())
            .map(|(r, dz)| (1.0 - r) * dz)
            .sum();
        (-kinetics.attenuation_per_m() * depth).exp()
    }

    /// Bleached thickness Q = Σ r_i Δz_i, m.
    pub fn total_sp_m(&self, grid: &LayerGrid) -> f64 {
        self.sp
            .iter()
            .zip(grid.thicknesses_m())
            .map(|(r, dz)| r * dz)
            .sum()
    }

    /// Thickness-averaged SP fraction Q/h, dimensionless.
    pub fn mean_sp(&self, grid: &LayerGrid) -> f64 {
        self.total_sp_m(grid) / grid.thickness_m()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_transmission_small_and_large_depth() {
        assert_eq!(mean_transmission(0.0), 1.0);
        // Series 1 − τ/2 + τ²/6: at τ = 1e-12 the value is 1 − 5e-13 to f64 precision.
        assert!((mean_transmission(1e-12) - (1.0 - 5e-13)).abs() < 2e-16);
        assert!((mean_transmission(50.0) - 1.0 / 50.0).abs() < 1e-20);
    }

    #[test]
    fn symmetric_light_gives_symmetric_column() {
        let grid = LayerGrid::uniform(0.2e-3, 40);
        let kinetics = PhotoKinetics::from_material(&Material::sp1());
        let mut column = PhotoColumn::new(&grid);
        for _ in 0..50 {
            column.step(&grid, &kinetics, 0.05, 0.05, 1.0);
        }
        let sp = column.sp();
        for i in 0..20 {
            // Both sweeps see mirrored data; only summation order differs (rounding).
            assert!((sp[i] - sp[39 - i]).abs() < 1e-12, "layer {i}");
        }
        assert!(sp[0] > sp[20]);
    }

    #[test]
    fn dark_column_relaxes_back() {
        let grid = LayerGrid::uniform(0.1e-3, 10);
        let kinetics = PhotoKinetics::from_material(&Material::sp1());
        let mut column = PhotoColumn::new(&grid);
        column.step(&grid, &kinetics, 0.1, 0.0, 20.0);
        let q_lit = column.total_sp_m(&grid);
        column.step(&grid, &kinetics, 0.0, 0.0, 10.0);
        // In the dark Q decays as e^{−k_D t} exactly; rounding only.
        let expected = q_lit * (-kinetics.dark_rate_per_s * 10.0).exp();
        assert!((column.total_sp_m(&grid) / expected - 1.0).abs() < 1e-12);
    }
}
