//! Flory–Huggins free swelling of the photoactive gel (thesis ch. 1.3–1.4, 2.3.1).
//!
//! Energies are per unit volume of the dark, free-swollen reference state (ch. 1.4.1):
//! a dry-state density U_dry becomes φ₀ U_dry (eq. 1.29), and the current polymer
//! fraction is φ = φ₀ / J with J = det F measured from the reference state.
//!
//! Free-swelling equilibrium at SP fraction r solves (eq. 1.27 with U_photo of eq. 2.7)
//!
//! f(φ, r) = φ^{1/3}/N_x + ln(1 − φ) + φ + (χ + α r) φ² = 0.
//!
//! **Single root.** f = φ² g with g(φ) = φ^{−5/3}/N_x + (ln(1 − φ) + φ)/φ² + χ_eff.
//! The middle term equals −Σ_{k≥2} φ^{k−2}/k, which decreases on (0, 1), and so does
//! φ^{−5/3}; hence g falls strictly from +∞ (φ → 0) to −∞ (φ → 1) and f has exactly one
//! root in (0, 1) for every χ_eff, with no condition on χ_eff.

use super::material::{Material, StiffeningLaw};
use nalgebra::Matrix3;

/// Number of equal r-intervals of the Hermite table. The error falls as h⁴ and peaks near
/// r = 0.05 (1.1e-10 in ln λ for sp1 with 256 intervals); 512 gives ≈ 7e-12, inside the
/// 1e-10 budget (checked in the tests against direct solves).
const TABLE_INTERVALS: usize = 512;

/// Iteration cap of the safeguarded Newton solve; bisection alone needs 53 steps.
const MAX_ROOT_ITERATIONS: usize = 200;

/// Interaction parameter χ that makes the dark reference state φ₀ a free-swelling
/// equilibrium (eq. 2.9, = eq. 1.28 at φ_eq = φ₀):
/// χ = −φ₀^{−5/3}/N_x − ln(1 − φ₀)/φ₀² − 1/φ₀. Dimensionless (0.511423 for table 2.1).
pub fn chi_from_reference_fraction(phi0: f64, n_x: f64) -> f64 {
    -phi0.powf(-5.0 / 3.0) / n_x - (-phi0).ln_1p() / (phi0 * phi0) - 1.0 / phi0
}

/// ln(1 − φ) + φ for φ ∈ [0, 1) without the cancellation of the direct sum at small φ.
/// For φ ≤ 1/2, ln(1 − φ) = −2 artanh(y) with y = φ/(2 − φ) ≤ 1/3 gives
/// ln(1 − φ) + φ = −φ²/(2 − φ) − 2 Σ_{k≥1} y^{2k+1}/(2k + 1), all terms of one sign.
fn log_one_minus_plus(phi: f64) -> f64 {
    if phi > 0.5 {
        return (-phi).ln_1p() + phi;
    }
    let y = phi / (2.0 - phi);
    let y2 = y * y;
    let mut power = y * y2;
    let mut series = 0.0;
    let mut k = 3.0;
    // y² ≤ 1/9: 17 terms reach 9^{-17} < f64::EPSILON relative to the leading term.
    for _ in 0..17 {
        series += power / k;
        power *= y2;
        k += 2.0;
    }
    -phi * phi / (2.0 - phi) - 2.0 * series
}

/// Residual f(φ) of the free-swelling condition (module docs) and its slope ∂f/∂φ.
fn equilibrium_residual(phi: f64, chi_eff: f64, n_x: f64) -> (f64, f64) {
    let f = phi.cbrt() / n_x + log_one_minus_plus(phi) + chi_eff * phi * phi;
    let df = phi.powf(-2.0 / 3.0) / (3.0 * n_x) - phi / (1.0 - phi) + 2.0 * chi_eff * phi;
    (f, df)
}

/// Free-swelling polymer fraction φ ∈ (0, 1) for an effective interaction parameter
/// χ_eff and N_x monomers between crosslinks (eq. 1.27 with χ → χ_eff), by a Newton
/// iteration kept inside a shrinking sign bracket (bisection whenever Newton leaves it).
pub fn free_swelling_polymer_fraction(chi_eff: f64, n_x: f64) -> f64 {
    // f > 0 near φ = 0 and f < 0 near φ = 1 (module docs), so (0, 1) brackets the root.
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let mut phi = 0.5;
    for _ in 0..MAX_ROOT_ITERATIONS {
        let (f, df) = equilibrium_residual(phi, chi_eff, n_x);
        if f == 0.0 {
            return phi;
        }
        if f > 0.0 {
            lo = phi;
        } else {
            hi = phi;
        }
        let newton = phi - f / df;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        // Relative step at the level of f64 rounding: the root is resolved.
        if (next - phi).abs() <= 4.0 * f64::EPSILON * phi {
            return next;
        }
        phi = next;
    }
    phi
}

/// Free-swelling equilibrium and stiffness of one gel as functions of the local SP
/// fraction r ∈ [0, 1] (inputs outside are clamped), tabulated once for cheap lookups.
#[derive(Debug, Clone)]
pub struct SwellingLaw {
    chi: f64,
    alpha: f64,
    n_x: f64,
    phi0: f64,
    reference_shear_modulus_pa: f64,
    stiffening: StiffeningLaw,
    /// ln λ_eq at r = i / TABLE_INTERVALS.
    log_strain: Vec<f64>,
    /// d ln λ_eq / dr at the same nodes, from implicit differentiation of f(φ, r) = 0.
    log_strain_slope: Vec<f64>,
}

impl SwellingLaw {
    /// Tabulates the free-swelling state of `material` (χ from eq. 2.9).
    pub fn new(material: &Material) -> Self {
        let phi0 = material.reference_polymer_fraction;
        let n_x = material.segments_between_crosslinks;
        let alpha = material.photo_interaction_alpha;
        let chi = chi_from_reference_fraction(phi0, n_x);
        let (log_strain, log_strain_slope) = (0..=TABLE_INTERVALS)
            .map(|i| {
                let r = i as f64 / TABLE_INTERVALS as f64;
                let chi_eff = chi + alpha * r;
                let phi = free_swelling_polymer_fraction(chi_eff, n_x);
                let (_, df_dphi) = equilibrium_residual(phi, chi_eff, n_x);
                // ∂f/∂r = α φ², so dφ/dr = −α φ² / (∂f/∂φ); ln λ = (ln φ₀ − ln φ)/3.
                let dphi_dr = -alpha * phi * phi / df_dphi;
                ((phi0 / phi).ln() / 3.0, -dphi_dr / (3.0 * phi))
            })
            .unzip();
        let reference_shear_modulus_pa = material.dark_shear_modulus_pa();
        SwellingLaw {
            chi,
            alpha,
            n_x,
            phi0,
            reference_shear_modulus_pa,
            stiffening: material.stiffening,
            log_strain,
            log_strain_slope,
        }
    }

    /// Flory–Huggins χ of the dark gel (eq. 2.9), dimensionless.
    pub fn chi(&self) -> f64 {
        self.chi
    }

    /// Polymer fraction φ(r) solved directly, without the table (reference for checks).
    pub fn polymer_fraction_direct(&self, r: f64) -> f64 {
        free_swelling_polymer_fraction(self.chi + self.alpha * r.clamp(0.0, 1.0), self.n_x)
    }

    /// Logarithmic free-swelling strain ln λ_eq(r) relative to the reference state,
    /// dimensionless (negative for α > 0: SP is hydrophobic and the gel contracts).
    pub fn log_strain(&self, r: f64) -> f64 {
        let n = TABLE_INTERVALS as f64;
        let t = r.clamp(0.0, 1.0) * n;
        let i = (t as usize).min(TABLE_INTERVALS - 1);
        let u = t - i as f64;
        let width = 1.0 / n;
        // Cubic Hermite basis on [r_i, r_{i+1}].
        let u2 = u * u;
        let u3 = u2 * u;
        let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
        let h10 = u3 - 2.0 * u2 + u;
        let h01 = -2.0 * u3 + 3.0 * u2;
        let h11 = u3 - u2;
        h00 * self.log_strain[i]
            + h10 * width * self.log_strain_slope[i]
            + h01 * self.log_strain[i + 1]
            + h11 * width * self.log_strain_slope[i + 1]
    }

    /// Isotropic free-swelling stretch λ_eq(r) = (φ₀/φ(r))^{1/3} relative to the reference
    /// state, dimensionless (1 at r = 0).
    pub fn stretch(&self, r: f64) -> f64 {
        self.log_strain(r).exp()
    }

    /// Free-swelling polymer volume fraction φ(r), dimensionless.
    pub fn polymer_fraction(&self, r: f64) -> f64 {
        self.phi0 * (-3.0 * self.log_strain(r)).exp()
    }

    /// Shear modulus of the dark reference state G_ref, Pa: the material's measured value
    /// if given, else k_B T φ₀^{1/3}/(v_m N_x) (eq. 1.30 under simple shear).
    pub fn reference_shear_modulus_pa(&self) -> f64 {
        self.reference_shear_modulus_pa
    }

    /// Shear modulus of the gel free-swollen at SP fraction r, Pa.
    /// Flory–Rehner: G_ref (φ(r)/φ₀)^{1/3} = G_ref / λ_eq(r) (eq. 1.25 per current volume);
    /// empirical: G_ref (1 + (ratio − 1) r).
    pub fn shear_modulus_pa(&self, r: f64) -> f64 {
        match self.stiffening {
            StiffeningLaw::FloryRehner => {
                self.reference_shear_modulus_pa * (-self.log_strain(r)).exp()
            }
            StiffeningLaw::Empirical { lit_to_dark_ratio } => {
                self.reference_shear_modulus_pa
                    * (1.0 + (lit_to_dark_ratio - 1.0) * r.clamp(0.0, 1.0))
            }
        }
    }
}

/// Free energy per reference volume, Pa, for a deformation gradient `f` measured from the
/// dark free-swollen reference state, interaction parameter `chi` and SP fraction `r`:
/// elastic eq. 1.30 (with Σλᵢ² = tr FᵀF), mixing eq. 1.31 and photo φ₀ U_photo (eq. 2.7),
/// all with the current polymer fraction φ = φ₀ / det F. Returns +∞ when det F ≤ φ₀
/// (φ ≥ 1: more polymer than volume, inadmissible).
pub fn reference_energy_density_f_pa(
    material: &Material,
    chi: f64,
    f: &Matrix3<f64>,
    r: f64,
) -> f64 {
    let phi0 = material.reference_polymer_fraction;
    let j = f.determinant();
    if j <= phi0 {
        return f64::INFINITY;
    }
    let phi = phi0 / j;
    let elastic =
        0.5 * material.dry_network_modulus_pa() * (phi0.powf(-2.0 / 3.0) * f.norm_squared() - 3.0);
    let mixing = material.mixing_modulus_pa()
        * ((1.0 - phi) / phi * (-phi).ln_1p()
            + (chi + material.photo_interaction_alpha * r) * (1.0 - phi));
    phi0 * (elastic + mixing)
}

/// [`reference_energy_density_f_pa`] for principal stretches λ₁, λ₂, λ₃ (F = diag λ), Pa.
pub fn reference_energy_density_pa(
    material: &Material,
    chi: f64,
    stretches: [f64; 3],
    r: f64,
) -> f64 {
    let f = Matrix3::from_diagonal(&stretches.into());
    reference_energy_density_f_pa(material, chi, &f, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_matches_direct_solve_off_grid() {
        for material in [Material::sp1(), Material::sp2(), Material::pa()] {
            let law = SwellingLaw::new(&material);
            let mut worst = 0.0_f64;
            // Midpoints and irrational offsets: where the Hermite error is largest.
            for k in 0..1000 {
                let r = ((k as f64 + 0.5) * std::f64::consts::FRAC_1_SQRT_2 / 1000.0).fract();
                let direct = (law.phi0 / law.polymer_fraction_direct(r)).cbrt();
                worst = worst.max((law.stretch(r) / direct - 1.0).abs());
            }
            // Required accuracy of λ (the table attains ≈ 7e-12: h⁴ error with h = 1/512).
            println!("{}: worst relative λ error {worst:e}", material.name);
            assert!(
                worst <= 1e-10,
                "{}: relative λ error {worst:e}",
                material.name
            );
        }
    }

    #[test]
    fn equilibrium_has_single_sign_change() {
        // Sign scan of f(φ) on a log-spaced grid of (0, 1) for the extremes of χ_eff.
        let m = Material::sp1();
        let chi = chi_from_reference_fraction(m.reference_polymer_fraction, 25_000.0);
        for chi_eff in [chi, chi + m.photo_interaction_alpha, 0.0, 2.0] {
            let mut changes = 0;
            let mut last = None;
            for k in 1..20_000 {
                let phi = 10f64.powf(-12.0 * (1.0 - k as f64 / 20_000.0)) * (1.0 - 1e-9);
                let positive = equilibrium_residual(phi, chi_eff, 25_000.0).0 > 0.0;
                if last.is_some_and(|l| l != positive) {
                    changes += 1;
                }
                last = Some(positive);
            }
            assert_eq!(changes, 1, "χ_eff = {chi_eff}");
        }
    }

    #[test]
    fn solver_returns_a_root() {
        for chi_eff in [0.0, 0.5, 0.511_423, 0.6039, 1.5] {
            let phi = free_swelling_polymer_fraction(chi_eff, 25_000.0);
            let (f, df) = equilibrium_residual(phi, chi_eff, 25_000.0);
            // Newton-step size |f/f'| relative to φ at rounding level.
            assert!(
                (f / df).abs() <= 1e-13 * phi,
                "χ_eff {chi_eff}: φ {phi}, f {f:e}"
            );
        }
    }
}
