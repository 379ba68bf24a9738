//! Flory–Huggins free swelling against independent checks of the reference-state energy
//! (thesis eq. 1.30, 1.31, 2.7, 2.9).

use gelsim::model::material::Material;
use gelsim::model::swelling::{
    SwellingLaw, chi_from_reference_fraction, reference_energy_density_f_pa,
    reference_energy_density_pa,
};
use nalgebra::Matrix3;

/// Energy of the isotropic state F = λ I, Pa.
fn isotropic_energy(m: &Material, chi: f64, lambda: f64, r: f64) -> f64 {
    reference_energy_density_pa(m, chi, [lambda; 3], r)
}

/// Central difference dW/dλ of the isotropic energy, Pa.
fn isotropic_slope(m: &Material, chi: f64, lambda: f64, r: f64, step: f64) -> f64 {
    (isotropic_energy(m, chi, lambda + step, r) - isotropic_energy(m, chi, lambda - step, r))
        / (2.0 * step)
}

#[test]
fn chi_of_table_2_1() {
    let m = Material::sp1();
    let chi =
        chi_from_reference_fraction(m.reference_polymer_fraction, m.segments_between_crosslinks);
    println!("χ = {chi:.9}");
    // The thesis quotes six digits: 0.511423 ± half a unit in the last place.
    assert!((chi - 0.511_423).abs() < 5e-7, "χ = {chi}");
}

#[test]
fn reference_state_is_free_swelling_equilibrium() {
    for m in [Material::sp1(), Material::sp2(), Material::pa()] {
        let law = SwellingLaw::new(&m);
        // χ from eq. 2.9 makes φ₀ the dark root: only the solver's rounding remains.
        assert!((law.stretch(0.0) - 1.0).abs() < 1e-8, "{}", m.name);
        assert!((law.polymer_fraction(0.0) / m.reference_polymer_fraction - 1.0).abs() < 1e-8);
    }
}

#[test]
fn shear_modulus_of_reference_state_from_energy() {
    let m = Material::sp1();
    let law = SwellingLaw::new(&m);
    let expected = m.dry_network_modulus_pa() * m.reference_polymer_fraction.cbrt();
    let g = 1e-2;
    let shear = |amount: f64| {
        let mut f = Matrix3::identity();
        f[(0, 1)] = amount;
        reference_energy_density_f_pa(&m, law.chi(), &f, 0.0)
    };
    let modulus = (shear(g) - 2.0 * shear(0.0) + shear(-g)) / (g * g);
    let error = (modulus / expected - 1.0).abs();
    println!(
        "G_FD = {modulus:.6} Pa, k_B T φ₀^(1/3)/(v_m N_x) = {expected:.6} Pa, rel. error {error:e}"
    );
    // DESIGN.md: ≈ 2021 Pa, close to the 2000 Pa measured in the thesis.
    assert!((expected - 2021.0).abs() < 1.0, "G_ref = {expected}");
    // Simple shear keeps det F = 1 and tr FᵀF = 3 + g², so W is exactly quadratic in g:
    // the FD has no truncation error, only rounding ε|W|/g² ≈ 1e-16·3e6/1e-4 Pa ≈ 1e-9 G.
    assert!(error < 1e-8, "relative error {error:e}");
    assert!((law.reference_shear_modulus_pa() / expected - 1.0).abs() < 1e-14);
}

#[test]
fn reference_state_is_stress_free() {
    for m in [Material::sp1(), Material::sp2(), Material::pa()] {
        let law = SwellingLaw::new(&m);
        let g_ref = m.dry_network_modulus_pa() * m.reference_polymer_fraction.cbrt();
        let slope = isotropic_slope(&m, law.chi(), 1.0, 0.0, 1e-5);
        // W(1 ± δ) often agree to the last bit (W' = 0, W ≈ 3e6 Pa), so 0 is typical.
        println!(
            "{}: dW/dλ at λ = 1 is {slope:e} Pa = {:e} G",
            m.name,
            slope / g_ref
        );
        // Truncation δ²W'''/6 ≈ 1e-10·(few G) and rounding ε|W|/δ ≈ 3e-5 Pa ≈ 1e-8 G;
        // a missing φ₀ factor in eq. 1.30 or 1.31 would give O(G) here.
        assert!(
            slope.abs() < 1e-6 * g_ref,
            "{}: dW/dλ = {slope:e} Pa",
            m.name
        );
    }
}

/// Bisection on the sign of the central-difference slope dW/dλ.
fn minimise_isotropic(m: &Material, chi: f64, r: f64) -> f64 {
    // λ = 0.45 keeps det F = 0.09 > φ₀ (finite energy) and lies below λ_eq(1) ≈ 0.58.
    let (mut lo, mut hi) = (0.45, 1.2);
    assert!(
        isotropic_slope(m, chi, lo, r, 1e-6) < 0.0 && isotropic_slope(m, chi, hi, r, 1e-6) > 0.0
    );
    while hi - lo > 1e-12 {
        let mid = 0.5 * (lo + hi);
        if isotropic_slope(m, chi, mid, r, 1e-6) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// sp1's network without nanowires (γ = 0): free swelling is isotropic.
fn sp1_without_wires() -> Material {
    Material {
        reinforcement_gamma: 0.0,
        ..Material::sp1()
    }
}

#[test]
fn energy_minimiser_is_the_free_swelling_stretch() {
    // sp2 and pa share sp1's network and α, so one preset covers all three.
    let m = sp1_without_wires();
    let law = SwellingLaw::new(&m);
    for r in [0.0, 0.1, 0.37, 0.5, 0.8, 1.0] {
        let minimiser = minimise_isotropic(&m, law.chi(), r);
        let error = (minimiser - law.stretch(r)).abs();
        println!(
            "{} r = {r}: argmin W = {minimiser:.9}, λ_eq = {:.9}",
            m.name,
            law.stretch(r)
        );
        // Slope rounding ε|W|/δ ≈ 3e-4 Pa over W'' ≳ 1e3 Pa moves the sign change by
        // ≲ 1e-6 in λ.
        assert!(
            error < 1e-6,
            "{} r = {r}: {minimiser} vs {}",
            m.name,
            law.stretch(r)
        );
    }
}

/// With nanowires (eq. 4.2) the free-swelling state F = diag(λ_A, λ_⊥, λ_⊥) of the law is
/// a stationary point and a minimum of the full energy, checked by central differences of
/// `reference_energy_density_pa` (which writes U_aniso independently of the solver).
#[test]
fn reinforced_free_swelling_is_the_energy_minimum() {
    for gamma in [1.0, 4.0] {
        let m = Material {
            reinforcement_gamma: gamma,
            ..Material::sp1()
        };
        let law = SwellingLaw::new(&m);
        let g_ref = m.dry_network_modulus_pa() * m.reference_polymer_fraction.cbrt();
        for r in [0.2, 0.6, 1.0] {
            let e = law.log_strains(r);
            let (a, t) = (e.along_wires.exp(), e.across_wires.exp());
            let w = |a: f64, t: f64| reference_energy_density_pa(&m, law.chi(), [a, t, t], r);
            // Fourth-order central differences: truncation d⁴ W⁽⁵⁾/30 ≈ 1e-14 G.
            let d = 1e-4;
            let stencil = |f: &dyn Fn(f64) -> f64| {
                (8.0 * (f(d) - f(-d)) - (f(2.0 * d) - f(-2.0 * d))) / (12.0 * d)
            };
            let slope_a = stencil(&|h| w(a + h, t));
            let slope_t = stencil(&|h| w(a, t + h));
            println!(
                "γ {gamma} r {r}: λ_A {a:.6} λ_⊥ {t:.6} (λ_eq without wires {:.6}); \
                 dW/dλ_A {:e} G, dW/dλ_⊥ {:e} G",
                SwellingLaw::new(&sp1_without_wires()).stretch(r),
                slope_a / g_ref,
                slope_t / g_ref
            );
            // Rounding ≈ 1.5 ε|W|/d ≈ 1e-5 Pa ≈ 5e-9 G; a wrong stationarity condition gives
            // O(γ G ε) ≳ 1e-2 G.
            assert!(slope_a.abs() < 1e-7 * g_ref && slope_t.abs() < 1e-7 * g_ref);
            // A minimum: every move along and across (and both) raises W.
            let w0 = w(a, t);
            for (da, dt) in [(1e-3, 0.0), (0.0, 1e-3), (1e-3, -1e-3), (1e-3, 1e-3)] {
                assert!(w(a + da, t + dt) > w0 && w(a - da, t - dt) > w0);
            }
            // The wires take up less of the contraction than the transverse directions.
            assert!(e.across_wires < e.volumetric() && e.volumetric() < e.along_wires);
        }
    }
}

#[test]
fn light_contracts_monotonically() {
    let law = SwellingLaw::new(&Material::sp1());
    let strains: Vec<_> = (0..=1000)
        .map(|k| law.log_strains(k as f64 / 1000.0))
        .collect();
    assert!(
        strains.windows(2).all(|w| {
            w[1].along_wires < w[0].along_wires && w[1].across_wires < w[0].across_wires
        })
    );
    let end = strains[1000];
    println!(
        "sp1 at r = 1: λ_A = {:.6}, λ_⊥ = {:.6}",
        end.along_wires.exp(),
        end.across_wires.exp()
    );
}

#[test]
fn stiffening_laws() {
    let sp1 = SwellingLaw::new(&sp1_without_wires());
    let ratio = sp1.shear_modulus_pa(1.0) / sp1.shear_modulus_pa(0.0);
    println!("sp1 Flory–Rehner G(1)/G(0) = {ratio:.6}");
    // DESIGN.md §4: "Flory–Rehner alone gives at most ×1.7" — a value quoted to two
    // figures; the exact ratio 1/λ_eq(1) must round to 1.7.
    assert!((1.65..1.75).contains(&ratio), "ratio {ratio}");
    let pa = SwellingLaw::new(&Material::pa());
    assert_eq!(pa.reference_shear_modulus_pa(), 1500.0);
    // The empirical law is linear in r: G(1) = 4 G_ref up to rounding.
    assert!((pa.shear_modulus_pa(1.0) / pa.shear_modulus_pa(0.0) - 4.0).abs() < 1e-14);
    assert!((pa.shear_modulus_pa(0.5) / 1500.0 - 2.5).abs() < 1e-14);
}
