//! Through-thickness eigenstrain → rest curvature and axial strain of a sheet
//! (DESIGN.md §4.3), modulus-weighted Euler–Bernoulli section integrals.
//!
//! With depth z measured from the TOP face (z = 0) down to the bottom face (z = h), the
//! section strain that best fits an eigenstrain ε*(z) in the E-weighted least-squares
//! sense (zero net force and moment) is ε(z) = ε̄ + κ (z − z_n), with
//! z_n = ∫E z dz / ∫E dz, ε̄ = ∫E ε* dz / ∫E dz, κ = ∫E ε* (z − z_n) dz / ∫E (z − z_n)² dz.
//!
//! **Sign convention.** κ > 0 means the sheet curls toward its TOP face (the top face is
//! concave): a top face that contracts (ε* < 0 at small z) gives κ > 0. For uniform E,
//! κ = (12/h³) ∫ε*(Z)(Z − h/2) dZ and ε̄ = (1/h) ∫ε* dZ.
//!
//! The layer values of ε* and E are taken as constant over each layer, and the integrals
//! over every layer are exact for that piecewise-constant profile.

use super::layers::LayerGrid;

/// Rest curvature and axial strain that a through-thickness eigenstrain imposes, with
/// the section stiffness relative to a uniform sheet of the reference modulus.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionEigenstrain {
    /// Rest curvature κ, 1/m (> 0: curls toward the top face).
    pub curvature_per_m: f64,
    /// Rest axial (log) strain ε̄ at the neutral axis, dimensionless.
    pub axial_strain: f64,
    /// Depth of the modulus-weighted neutral axis z_n from the top face, m.
    pub neutral_axis_m: f64,
    /// ∫E (z − z_n)² dz / (E_ref h³/12), dimensionless (bending stiffness EI relative).
    pub bending_stiffness_factor: f64,
    /// ∫E dz / (E_ref h), dimensionless (axial stiffness EA relative).
    pub axial_stiffness_factor: f64,
}

/// Section integrals for per-layer eigenstrains `log_strain` (ε* = ln λ_eq, dimensionless)
/// and moduli `modulus_pa` (Pa, any modulus proportional to E) on `grid`, with the
/// stiffness factors relative to `reference_modulus_pa` (Pa, same kind of modulus).
///
/// # Panics
/// If the slices do not have one entry per layer.
pub fn section_eigenstrain(
    grid: &LayerGrid,
    log_strain: &[f64],
    modulus_pa: &[f64],
    reference_modulus_pa: f64,
) -> SectionEigenstrain {
    let n = grid.layer_count();
    assert!(
        log_strain.len() == n && modulus_pa.len() == n,
        "one eigenstrain and one modulus per layer"
    );
    let dz = grid.thicknesses_m();
    let zc = grid.centres_m();
    let (mut stiffness, mut first_moment, mut force) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let weight = modulus_pa[i] * dz[i];
        stiffness += weight;
        first_moment += weight * zc[i];
        force += weight * log_strain[i];
    }
    let neutral_axis_m = first_moment / stiffness;
    let (mut moment, mut bending) = (0.0, 0.0);
    for i in 0..n {
        let weight = modulus_pa[i] * dz[i];
        let offset = zc[i] - neutral_axis_m;
        moment += weight * log_strain[i] * offset;
        // ∫ over the layer of (z − z_n)² = Δz ((z_c − z_n)² + Δz²/12).
        bending += weight * (offset * offset + dz[i] * dz[i] / 12.0);
    }
    let h = grid.thickness_m();
    SectionEigenstrain {
        curvature_per_m: moment / bending,
        axial_strain: force / stiffness,
        neutral_axis_m,
        bending_stiffness_factor: bending / (reference_modulus_pa * h * h * h / 12.0),
        axial_stiffness_factor: stiffness / (reference_modulus_pa * h),
    }
}

/// The rest shape the elastic body currently sees; it lags the chemistry by τ_sw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestShapeState {
    /// Rest curvature κ₀, 1/m (> 0: curls toward the top face).
    pub curvature_per_m: f64,
    /// Rest axial strain ε̄₀, dimensionless.
    pub axial_strain: f64,
    /// Bending stiffness relative to the reference sheet, dimensionless.
    pub bending_stiffness_factor: f64,
    /// Axial stiffness relative to the reference sheet, dimensionless.
    pub axial_stiffness_factor: f64,
}

impl RestShapeState {
    /// The dark reference sheet: flat, unstrained, reference stiffness.
    pub fn flat() -> Self {
        RestShapeState {
            curvature_per_m: 0.0,
            axial_strain: 0.0,
            bending_stiffness_factor: 1.0,
            axial_stiffness_factor: 1.0,
        }
    }

    /// Relaxes every field toward `target` over `dt` s with the swelling time `tau_sw` s
    /// (DESIGN.md §4.3, dx/dt = (x* − x)/τ_sw), exactly: x ← x* + (x − x*) e^{−dt/τ_sw}.
    /// Requires τ_sw > 0.
    pub fn relax_toward(&mut self, target: &SectionEigenstrain, dt: f64, tau_sw: f64) {
        debug_assert!(tau_sw > 0.0, "swelling time must be positive");
        let keep = (-dt / tau_sw).exp();
        lag_toward(&mut self.curvature_per_m, target.curvature_per_m, keep);
        lag_toward(&mut self.axial_strain, target.axial_strain, keep);
        lag_toward(
            &mut self.bending_stiffness_factor,
            target.bending_stiffness_factor,
            keep,
        );
        lag_toward(
            &mut self.axial_stiffness_factor,
            target.axial_stiffness_factor,
            keep,
        );
    }
}

/// One exact step of dx/dt = (x* − x)/τ_sw: x ← x* + (x − x*)·keep, keep = e^{−dt/τ_sw}.
pub fn lag_toward(x: &mut f64, x_star: f64, keep: f64) {
    *x = x_star + (*x - x_star) * keep;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contracted_top_layer_on_uniform_sheet() {
        // Top 3 of 10 layers contracted by ε_c: κ = 6 ε_c Z_f (Z_f − h)/h³ exactly
        // (from κ = (12/h³) ∫_0^{Z_f} ε_c (Z − h/2) dZ).
        let h = 1e-3;
        let grid = LayerGrid::uniform(h, 10);
        let eps_c = -0.1;
        let strain: Vec<f64> = (0..10).map(|i| if i < 3 { eps_c } else { 0.0 }).collect();
        let s = section_eigenstrain(&grid, &strain, &[2000.0; 10], 2000.0);
        let zf = 0.3 * h;
        let expected = 6.0 * eps_c * zf * (zf - h) / (h * h * h);
        assert!(
            s.curvature_per_m > 0.0,
            "contracted top must curl toward the top"
        );
        // Exact per-layer integrals: rounding only.
        assert!((s.curvature_per_m / expected - 1.0).abs() < 1e-12);
        assert!((s.axial_strain - 0.3 * eps_c).abs() < 1e-15);
        assert!((s.neutral_axis_m - 0.5 * h).abs() < 1e-15);
        assert!((s.bending_stiffness_factor - 1.0).abs() < 1e-12);
        assert!((s.axial_stiffness_factor - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bilayer_matches_timoshenko() {
        // Timoshenko bimetal: top layer h1, E1 with mismatch Δε relative to the bottom h2,
        // E2: κ = 6 Δε (1 + m)² / (h (3 (1 + m)² + (1 + m n)(m² + 1/(m n)))),
        // m = h1/h2, n = E1/E2, for a bottom layer that is longer by Δε than the top.
        let (h1, h2, e1, e2, de) = (0.2e-3, 0.3e-3, 6000.0, 1500.0, 0.05);
        let grid = LayerGrid::uniform(h1 + h2, 5);
        let strain = [-de, -de, 0.0, 0.0, 0.0];
        let modulus = [e1, e1, e2, e2, e2];
        let s = section_eigenstrain(&grid, &strain, &modulus, e2);
        let (m, n, h) = (h1 / h2, e1 / e2, h1 + h2);
        let expected = 6.0 * de * (1.0 + m).powi(2)
            / (h * (3.0 * (1.0 + m).powi(2) + (1.0 + m * n) * (m * m + 1.0 / (m * n))));
        // Both are exact for piecewise-constant layers: rounding only.
        assert!(
            (s.curvature_per_m / expected - 1.0).abs() < 1e-12,
            "{} vs {expected}",
            s.curvature_per_m
        );
    }

    #[test]
    fn relaxation_is_exact_exponential() {
        let target = SectionEigenstrain {
            curvature_per_m: 100.0,
            axial_strain: -0.2,
            neutral_axis_m: 0.0,
            bending_stiffness_factor: 1.5,
            axial_stiffness_factor: 1.3,
        };
        let mut split = RestShapeState::flat();
        for _ in 0..10 {
            split.relax_toward(&target, 45.0, 450.0);
        }
        let mut once = RestShapeState::flat();
        once.relax_toward(&target, 450.0, 450.0);
        // Ten steps compose to one (semigroup property), up to rounding.
        assert!((split.curvature_per_m - once.curvature_per_m).abs() < 1e-12);
        let expected = 100.0 * (1.0 - (-1.0_f64).exp());
        assert!((once.curvature_per_m - expected).abs() < 1e-12);
        assert!((once.bending_stiffness_factor - (1.5 - 0.5 * (-1.0_f64).exp())).abs() < 1e-15);
    }
}
