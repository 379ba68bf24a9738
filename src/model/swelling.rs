//! Flory–Huggins free swelling of the photoactive gel (thesis ch. 1.3–1.4, 2.3.1).
//!
//! Energies are per unit volume of the dark, free-swollen reference state (ch. 1.4.1):
//! a dry-state density U_dry becomes φ₀ U_dry (eq. 1.29), and the current polymer
//! fraction is φ = φ₀ / J with J = det F measured from the reference state.
//!
//! **Nanowires** (U_aniso, eq. 4.2, added to the swelling energy as §4.4 writes
//! U = U_elastic + U_mix + U_photo + U_aniso) resist stretch along the wires A. C is
//! measured from the dark reference state, in which the wires were set (fig. 4.1A: aligned
//! during photopolymerization), so that state stays stress-free. Free swelling is then
//! transversely isotropic, F = diag(λ_A, λ_⊥, λ_⊥), and stationarity of
//! W = ½G(λ_A² + 2λ_⊥²) + ½γG(λ_A² − 1)² + φ₀(U_mix + U_photo)(J), J = λ_A λ_⊥²
//! (G = k_B T φ₀^{1/3}/(v_m N_x), the network's reference modulus) gives
//!
//! - ∂W/∂λ_⊥ = 0: the mixing pressure balances G/λ_A, i.e. g(λ_A) = 0 with
//!   g = ln(1 − φ) + φ + (χ + α r) φ² + φ₀^{1/3}/(N_x λ_A), φ = φ₀/J (eq. 1.27 with
//!   U_photo of eq. 2.7; for γ = 0, λ_A = λ_⊥ and g = 0 is eq. 1.27 itself);
//! - ∂W/∂λ_A = 0: λ_⊥² = λ_A² (1 + 2γ(λ_A² − 1)).
//!
//! At small strain ε_A = 3ε/(3 + 4γ) and ε_⊥ = 3ε(1 + 2γ)/(3 + 4γ) for the volumetric
//! strain ε = (ln J)/3: the contraction shifts from along the wires to across them, so a
//! limb along the wires bends less than one across them (fig. 4.2B: the walking legs span
//! wider than the arms).
//!
//! **Single root.** J rises strictly with λ_A, so φ falls. At λ_A = 1, g = α r φ₀² ≥ 0.
//! Below 1, g → −∞ where J → φ₀ (ln(1 − φ)), and ∂g/∂φ = φ(2χ_eff − 1/(1 − φ)) + …
//! changes sign once, at φ = 1 − 1/(2χ_eff): g first rises as λ_A falls and then falls
//! monotonically, so it crosses zero exactly once in (0, 1) for α r > 0 (and λ_A = 1 at
//! r = 0).

use super::material::{Material, StiffeningLaw};
use nalgebra::Matrix3;

/// Number of equal r-intervals of the Hermite table. The error falls as h⁴; 512 gives
/// ≈ 9e-12 in ln λ_A and ln λ_⊥ for the shipped gels, inside the 1e-10 budget (checked in
/// the tests against direct solves).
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

/// The reinforced free-swelling problem of one gel at one SP fraction (module docs).
#[derive(Debug, Clone, Copy)]
struct ReinforcedSwelling {
    chi_eff: f64,
    n_x: f64,
    phi0: f64,
    gamma: f64,
}

/// λ_A, λ_⊥² and the residual g with its slopes at one trial λ_A.
#[derive(Debug, Clone, Copy)]
struct Trial {
    /// λ_⊥², dimensionless.
    across_squared: f64,
    /// d(λ_⊥²)/dλ_A.
    across_squared_slope: f64,
    /// g(λ_A).
    residual: f64,
    /// dg/dλ_A.
    slope: f64,
    /// Current polymer fraction φ = φ₀/J.
    phi: f64,
}

impl ReinforcedSwelling {
    /// The residual at `along` = λ_A, or `None` where the state is inadmissible
    /// (λ_⊥² ≤ 0 or J ≤ φ₀: g = −∞ there).
    fn trial(&self, along: f64) -> Option<Trial> {
        let u = along;
        let grow = 1.0 + 2.0 * self.gamma * (u * u - 1.0);
        let across_squared = u * u * grow;
        let j = u * across_squared;
        if across_squared <= 0.0 || j <= self.phi0 {
            return None;
        }
        let across_squared_slope = 2.0 * u * grow + 4.0 * self.gamma * u * u * u;
        let phi = self.phi0 / j;
        let elastic = self.phi0.cbrt() / self.n_x;
        let residual = log_one_minus_plus(phi) + self.chi_eff * phi * phi + elastic / u;
        let dj = across_squared + u * across_squared_slope;
        let dphi = -phi / j * dj;
        let dh_dphi = -phi / (1.0 - phi) + 2.0 * self.chi_eff * phi;
        Some(Trial {
            across_squared,
            across_squared_slope,
            residual,
            slope: dh_dphi * dphi - elastic / (u * u),
            phi,
        })
    }

    /// The root λ_A of g, by Newton kept inside a shrinking sign bracket (bisection
    /// whenever Newton leaves it), with its trial.
    fn solve(&self) -> (f64, Trial) {
        let at_one = self.trial(1.0).expect("the reference state is admissible");
        if at_one.residual == 0.0 {
            return (1.0, at_one);
        }
        // g < 0 (or inadmissible) at lo, g > 0 at hi.
        let (mut lo, mut hi) = if at_one.residual > 0.0 {
            // Light contracts the gel (α r > 0, g(1) = α r φ₀²): the root is below 1.
            (0.0, 1.0)
        } else {
            // g(1) < 0: at r = 0 by rounding (g(1) = 0 up to ≈ 1e-19, and the root is 1 to
            // the last bits), or a gel that light swells (α r < 0). g → 0⁺ as λ_A → ∞,
            // where φ₀^{1/3}/(N_x λ_A) dominates.
            let mut hi = 2.0;
            while self.trial(hi).is_some_and(|t| t.residual <= 0.0) {
                hi *= 2.0;
            }
            (1.0, hi)
        };
        let mut u = 0.5 * (lo + hi);
        for _ in 0..MAX_ROOT_ITERATIONS {
            let next = match self.trial(u) {
                // Inadmissible: g = −∞, below the root.
                None => {
                    lo = u;
                    0.5 * (lo + hi)
                }
                Some(t) if t.residual == 0.0 => break,
                Some(t) => {
                    if t.residual > 0.0 {
                        hi = u;
                    } else {
                        lo = u;
                    }
                    let newton = u - t.residual / t.slope;
                    if newton > lo && newton < hi {
                        newton
                    } else {
                        0.5 * (lo + hi)
                    }
                }
            };
            // Relative step at the level of f64 rounding: the root is resolved.
            let resolved = (next - u).abs() <= 4.0 * f64::EPSILON * u;
            u = next;
            if resolved {
                break;
            }
        }
        let t = self.trial(u).expect("the root is admissible");
        (u, t)
    }
}

/// Logarithmic free-swelling strains along and across the nanowires relative to the
/// reference state, dimensionless (negative when the gel contracts).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FreeSwellingStrains {
    /// ln λ_A, along the wires.
    pub along_wires: f64,
    /// ln λ_⊥, across the wires (both transverse directions).
    pub across_wires: f64,
}

impl FreeSwellingStrains {
    /// Normal strain along a direction whose squared cosine to the wires is `alignment`
    /// (1: along the wires, 0: across them): the log-strain tensor diag(ε_A, ε_⊥, ε_⊥) of
    /// the wire frame projected on it.
    pub fn along_direction(&self, alignment: f64) -> f64 {
        alignment * self.along_wires + (1.0 - alignment) * self.across_wires
    }

    /// Volumetric strain (ln J)/3, dimensionless.
    pub fn volumetric(&self) -> f64 {
        (self.along_wires + 2.0 * self.across_wires) / 3.0
    }
}

/// Free-swelling equilibrium and stiffness of one gel as functions of the local SP
/// fraction r ∈ [0, 1] (inputs outside are clamped), tabulated once for cheap lookups.
#[derive(Debug, Clone)]
pub struct SwellingLaw {
    chi: f64,
    alpha: f64,
    n_x: f64,
    phi0: f64,
    gamma: f64,
    reference_shear_modulus_pa: f64,
    stiffening: StiffeningLaw,
    /// ln λ_A at r = i / TABLE_INTERVALS.
    along: Vec<f64>,
    /// d ln λ_A / dr at the same nodes, from implicit differentiation of g(λ_A, r) = 0.
    along_slope: Vec<f64>,
    /// ln λ_⊥ at the same nodes.
    across: Vec<f64>,
    /// d ln λ_⊥ / dr at the same nodes.
    across_slope: Vec<f64>,
}

/// Cubic Hermite interpolation of nodal `values` and r-`slopes` on the uniform r-table.
fn hermite(values: &[f64], slopes: &[f64], r: f64) -> f64 {
    let n = TABLE_INTERVALS as f64;
    let t = r.clamp(0.0, 1.0) * n;
    let i = (t as usize).min(TABLE_INTERVALS - 1);
    let u = t - i as f64;
    let width = 1.0 / n;
    let u2 = u * u;
    let u3 = u2 * u;
    let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
    let h10 = u3 - 2.0 * u2 + u;
    let h01 = -2.0 * u3 + 3.0 * u2;
    let h11 = u3 - u2;
    h00 * values[i] + h10 * width * slopes[i] + h01 * values[i + 1] + h11 * width * slopes[i + 1]
}

impl SwellingLaw {
    /// Tabulates the free-swelling state of `material` (χ from eq. 2.9, γ of eq. 4.2).
    pub fn new(material: &Material) -> Self {
        let mut law = SwellingLaw {
            chi: chi_from_reference_fraction(
                material.reference_polymer_fraction,
                material.segments_between_crosslinks,
            ),
            alpha: material.photo_interaction_alpha,
            n_x: material.segments_between_crosslinks,
            phi0: material.reference_polymer_fraction,
            gamma: material.reinforcement_gamma,
            reference_shear_modulus_pa: material.dark_shear_modulus_pa(),
            stiffening: material.stiffening,
            along: Vec::with_capacity(TABLE_INTERVALS + 1),
            along_slope: Vec::with_capacity(TABLE_INTERVALS + 1),
            across: Vec::with_capacity(TABLE_INTERVALS + 1),
            across_slope: Vec::with_capacity(TABLE_INTERVALS + 1),
        };
        for i in 0..=TABLE_INTERVALS {
            let (u, t) = law.problem(i as f64 / TABLE_INTERVALS as f64).solve();
            // ∂g/∂r = α φ², so dλ_A/dr = −α φ² / (dg/dλ_A).
            let du_dr = -law.alpha * t.phi * t.phi / t.slope;
            law.along.push(u.ln());
            law.along_slope.push(du_dr / u);
            law.across.push(0.5 * t.across_squared.ln());
            law.across_slope
                .push(0.5 * t.across_squared_slope / t.across_squared * du_dr);
        }
        law
    }

    fn problem(&self, r: f64) -> ReinforcedSwelling {
        ReinforcedSwelling {
            chi_eff: self.chi + self.alpha * r.clamp(0.0, 1.0),
            n_x: self.n_x,
            phi0: self.phi0,
            gamma: self.gamma,
        }
    }

    /// Flory–Huggins χ of the dark gel (eq. 2.9), dimensionless.
    pub fn chi(&self) -> f64 {
        self.chi
    }

    /// Free-swelling strains at SP fraction r solved directly, without the table
    /// (reference for checks).
    pub fn log_strains_direct(&self, r: f64) -> FreeSwellingStrains {
        let (u, t) = self.problem(r).solve();
        FreeSwellingStrains {
            along_wires: u.ln(),
            across_wires: 0.5 * t.across_squared.ln(),
        }
    }

    /// Free-swelling strains along and across the wires at SP fraction r (negative for
    /// α > 0: SP is hydrophobic and the gel contracts).
    pub fn log_strains(&self, r: f64) -> FreeSwellingStrains {
        FreeSwellingStrains {
            along_wires: hermite(&self.along, &self.along_slope, r),
            across_wires: hermite(&self.across, &self.across_slope, r),
        }
    }

    /// Volumetric free-swelling stretch J^{1/3} = (φ₀/φ(r))^{1/3} relative to the
    /// reference state, dimensionless (1 at r = 0; λ_eq itself without wires).
    pub fn stretch(&self, r: f64) -> f64 {
        self.log_strains(r).volumetric().exp()
    }

    /// Free-swelling polymer volume fraction φ(r), dimensionless.
    pub fn polymer_fraction(&self, r: f64) -> f64 {
        self.phi0 * (-3.0 * self.log_strains(r).volumetric()).exp()
    }

    /// Shear modulus of the dark reference state G_ref, Pa: the material's measured value
    /// if given, else k_B T φ₀^{1/3}/(v_m N_x) (eq. 1.30 under simple shear).
    pub fn reference_shear_modulus_pa(&self) -> f64 {
        self.reference_shear_modulus_pa
    }

    /// Shear modulus of the gel free-swollen at SP fraction r, Pa.
    /// Flory–Rehner: G_ref (φ(r)/φ₀)^{1/3} = G_ref / J^{1/3} (eq. 1.25 per current volume);
    /// empirical: G_ref (1 + (ratio − 1) r).
    pub fn shear_modulus_pa(&self, r: f64) -> f64 {
        match self.stiffening {
            StiffeningLaw::FloryRehner => {
                self.reference_shear_modulus_pa * (-self.log_strains(r).volumetric()).exp()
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
/// all with the current polymer fraction φ = φ₀ / det F, plus the nanowires' U_aniso
/// (eq. 4.2) with the wires along x and the network's reference modulus (module docs).
/// Returns +∞ when det F ≤ φ₀ (φ ≥ 1: more polymer than volume, inadmissible).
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
    let wire_stretch = (f.transpose() * f)[(0, 0)] - 1.0;
    let wires = 0.5
        * material.reinforcement_gamma
        * material.dry_network_modulus_pa()
        * phi0.cbrt()
        * wire_stretch
        * wire_stretch;
    phi0 * (elastic + mixing) + wires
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
                let (table, direct) = (law.log_strains(r), law.log_strains_direct(r));
                worst = worst
                    .max((table.along_wires - direct.along_wires).abs())
                    .max((table.across_wires - direct.across_wires).abs());
            }
            // Required accuracy of ln λ (h⁴ error with h = 1/512).
            println!("{}: worst ln λ error {worst:e}", material.name);
            assert!(worst <= 1e-10, "{}: ln λ error {worst:e}", material.name);
        }
    }

    /// The problem of sp1 at SP fraction `r` with reinforcement `gamma`.
    fn sp1_problem(r: f64, gamma: f64) -> ReinforcedSwelling {
        let m = Material {
            reinforcement_gamma: gamma,
            ..Material::sp1()
        };
        SwellingLaw::new(&m).problem(r)
    }

    #[test]
    fn residual_has_single_sign_change() {
        // Sign scan of g(λ_A) on (0, 1] for the extremes of r and γ (module docs).
        for gamma in [0.0, 0.5, 1.0, 4.0] {
            for r in [0.01, 0.5, 1.0] {
                let p = sp1_problem(r, gamma);
                let mut changes = 0;
                let mut last = None;
                for k in 1..=20_000 {
                    let u = k as f64 / 20_000.0;
                    let positive = p.trial(u).is_some_and(|t| t.residual > 0.0);
                    if last.is_some_and(|l| l != positive) {
                        changes += 1;
                    }
                    last = Some(positive);
                }
                assert_eq!(changes, 1, "γ {gamma}, r {r}");
            }
        }
    }

    #[test]
    fn solver_returns_the_root() {
        for gamma in [0.0, 1.0, 4.0] {
            for r in [0.0, 0.3, 1.0] {
                let p = sp1_problem(r, gamma);
                let (u, t) = p.solve();
                // Newton-step size |g/g'| relative to λ_A at rounding level.
                assert!(
                    (t.residual / t.slope).abs() <= 1e-12 * u,
                    "γ {gamma}, r {r}: λ_A {u}, g {:e}",
                    t.residual
                );
            }
        }
    }

    #[test]
    fn without_wires_the_root_solves_eq_1_27() {
        // γ = 0: λ_A = λ_⊥ and φ solves f(φ) = φ^{1/3}/N_x + ln(1 − φ) + φ + χ_eff φ² = 0.
        for r in [0.1, 0.5, 1.0] {
            let p = sp1_problem(r, 0.0);
            let (u, t) = p.solve();
            assert!((t.across_squared.sqrt() / u - 1.0).abs() < 1e-15);
            let phi = t.phi;
            let f = phi.cbrt() / p.n_x + (-phi).ln_1p() + phi + p.chi_eff * phi * phi;
            // f is a difference of O(φ²) ≈ 1e-2 terms: rounding ≈ 1e-18.
            assert!(f.abs() < 1e-15, "r {r}: f {f:e}");
        }
    }

    #[test]
    fn small_strain_split_follows_the_reinforcement() {
        // At small r the strains split as ε_A = 3ε/(3 + 4γ), ε_⊥ = 3ε(1 + 2γ)/(3 + 4γ)
        // (module docs), with ε the volumetric strain; the error is O(ε) relative.
        let gamma = 1.0;
        let m = Material {
            reinforcement_gamma: gamma,
            ..Material::sp1()
        };
        let e = SwellingLaw::new(&m).log_strains_direct(1e-4);
        let v = e.volumetric();
        let along = 3.0 * v / (3.0 + 4.0 * gamma);
        let across = 3.0 * v * (1.0 + 2.0 * gamma) / (3.0 + 4.0 * gamma);
        println!(
            "ε = {v:e}: ε_A {:e} vs {along:e}, ε_⊥ {:e} vs {across:e}",
            e.along_wires, e.across_wires
        );
        assert!(((e.along_wires - along) / along).abs() < 100.0 * v.abs());
        assert!(((e.across_wires - across) / across).abs() < 100.0 * v.abs());
    }
}
