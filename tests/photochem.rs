//! Spiropyran column (eq. 2.1, 2.5) against independent solutions: the bleached-thickness
//! ODE integrated by RK4, and the Lambert-W steady profile.

mod common;

use common::steady_column;
use gelsim::model::layers::LayerGrid;
use gelsim::model::material::Material;
use gelsim::model::photochem::{PhotoColumn, PhotoKinetics};

const SHEET_M: f64 = 0.5e-3;

/// Principal branch of Lambert W for x ≥ 0 by Halley's iteration.
fn lambert_w(x: f64) -> f64 {
    assert!(x >= 0.0);
    // ln(1 + x) is within a factor ~2 of W on [0, e]; ln x − ln ln x beyond.
    let mut w = if x < std::f64::consts::E {
        x.ln_1p()
    } else {
        x.ln() - x.ln().ln()
    };
    for _ in 0..100 {
        let ew = w.exp();
        let f = w * ew - x;
        let step = f / (ew * (w + 1.0) - (w + 2.0) * f / (2.0 * w + 2.0));
        w -= step;
        if step.abs() <= 1e-15 * w.abs().max(1e-300) {
            break;
        }
    }
    w
}

#[test]
fn lambert_w_inverts_w_exp_w() {
    for x in [
        0.0, 1e-300, 1e-12, 1e-3, 0.5, 1.0, 2.7, 10.0, 1e3, 1e10, 1e27, 1e100,
    ] {
        let w = lambert_w(x);
        let back = w * w.exp();
        // Halley converges cubically; the residual is set by the rounding of w e^w.
        assert!(
            (back - x).abs() <= 1e-14 * x,
            "x = {x}: w = {w}, w e^w = {back}"
        );
    }
    assert!((lambert_w(1.0) - 0.567_143_290_409_783_8).abs() < 1e-15);
}

/// dQ/dt = (Ψ Φ/c_ref)(1 − exp(−ε' c_ref (h − Q))) − k_D Q, light on one face only.
fn bleached_thickness_rate(k: &PhotoKinetics, flux: f64, q: f64) -> f64 {
    k.quantum_yield * flux / k.concentration_mol_per_m3
        * (1.0 - (-k.attenuation_per_m() * (SHEET_M - q)).exp())
        - k.dark_rate_per_s * q
}

/// Q(t) at t = 1, 2, …, `seconds` s by classical RK4 with `steps_per_second` steps.
fn bleached_thickness_rk4(
    k: &PhotoKinetics,
    flux: f64,
    seconds: usize,
    steps_per_second: usize,
) -> Vec<f64> {
    let dt = 1.0 / steps_per_second as f64;
    let mut q = 0.0;
    let mut out = Vec::with_capacity(seconds);
    for _ in 0..seconds {
        for _ in 0..steps_per_second {
            let k1 = bleached_thickness_rate(k, flux, q);
            let k2 = bleached_thickness_rate(k, flux, q + 0.5 * dt * k1);
            let k3 = bleached_thickness_rate(k, flux, q + 0.5 * dt * k2);
            let k4 = bleached_thickness_rate(k, flux, q + dt * k3);
            q += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        out.push(q);
    }
    out
}

/// Largest relative deviation of the column's Q from `reference` over the samples.
fn column_q_error(
    grid: &LayerGrid,
    k: &PhotoKinetics,
    flux: f64,
    steps_per_second: usize,
    reference: &[f64],
) -> f64 {
    let mut column = PhotoColumn::new(grid);
    let dt = 1.0 / steps_per_second as f64;
    let mut worst = 0.0_f64;
    for q_ref in reference {
        for _ in 0..steps_per_second {
            column.step(grid, k, flux, 0.0, dt);
        }
        worst = worst.max((column.total_sp_m(grid) / q_ref - 1.0).abs());
    }
    worst
}

#[test]
fn bleached_thickness_follows_its_ode() {
    let m = Material::sp1();
    let k = PhotoKinetics::from_material(&m);
    // 60 mW/cm² on the top face for 200 s (a₀ ≈ 0.79, τ ≈ 11 s: near steady at the end).
    let flux = m.photon_flux_einstein(600.0);
    let grid = LayerGrid::graded(SHEET_M, 150, 0.25e-6);
    let reference = bleached_thickness_rk4(&k, flux, 200, 1000);
    // RK4 at 1 ms on a 0.1/s-rate ODE: error ~ (0.1·1e-3)⁵ ≈ 1e-20, far below the column's.
    let check = bleached_thickness_rk4(&k, flux, 200, 500);
    assert!(
        reference
            .iter()
            .zip(&check)
            .all(|(a, b)| (a / b - 1.0).abs() < 1e-12)
    );
    let mut errors = Vec::new();
    for steps_per_second in [10, 20, 40, 80] {
        let error = column_q_error(&grid, &k, flux, steps_per_second, &reference);
        println!(
            "chem dt = {:>6.4} s: max relative Q error over 200 s = {error:.3e}",
            1.0 / steps_per_second as f64
        );
        errors.push(error);
    }
    println!(
        "Q(200 s) = {:.4} µm (a₀ ℓ = {:.4} µm)",
        reference[199] * 1e6,
        k.light_rate_per_s(flux) / k.dark_rate_per_s / k.attenuation_per_m() * 1e6
    );
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        // First-order splitting: halving dt halves the error (ratio 2, ±20% for the
        // higher-order terms still present at the coarsest step).
        assert!((1.6..2.4).contains(&ratio), "error ratio {ratio}");
    }
    // The brief's accuracy target, met at dt = 0.05 s and finer.
    assert!(errors[1] <= 1e-3, "Q error {:e} at dt = 0.05 s", errors[1]);
}

/// Steady SP fraction r = a/(1 + a), a(Z) = W(a₀ exp(a₀ − Z/ℓ)), light on the top face.
fn steady_closed_form(a0: f64, ell: f64, z: f64) -> f64 {
    let a = lambert_w(a0 * (a0 - z / ell).exp());
    a / (1.0 + a)
}

/// Layer average of the closed form by 3-point Gauss–Legendre on 64 sub-intervals.
fn layer_average(a0: f64, ell: f64, top: f64, bottom: f64) -> f64 {
    let nodes = [
        (-(0.6_f64).sqrt(), 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        ((0.6_f64).sqrt(), 5.0 / 9.0),
    ];
    let width = (bottom - top) / 64.0;
    let mut sum = 0.0;
    for s in 0..64 {
        let mid = top + (s as f64 + 0.5) * width;
        for (x, w) in nodes {
            sum += 0.5 * w * steady_closed_form(a0, ell, mid + 0.5 * width * x);
        }
    }
    sum / 64.0
}

#[test]
fn steady_profile_matches_lambert_w() {
    let m = Material::sp1();
    let k = PhotoKinetics::from_material(&m);
    let ell = 1.0 / k.attenuation_per_m();
    for intensity_w_per_m2 in [600.0, 20_000.0] {
        let flux = m.photon_flux_einstein(intensity_w_per_m2);
        let a0 = k.light_rate_per_s(flux) / k.dark_rate_per_s;
        let mut centre_errors = Vec::new();
        for layers in [25, 50, 100, 200, 400] {
            // First layer shrinks with the layer count so the whole grid refines.
            let grid = LayerGrid::graded(SHEET_M, layers, 25e-6 / layers as f64);
            let (column, steps) = steady_column(&grid, &k, flux, 0.0);
            let faces = grid.faces_m();
            let mut average_error = 0.0_f64;
            let mut centre_error = 0.0_f64;
            for (i, r) in column.sp().iter().enumerate() {
                let average = layer_average(a0, ell, faces[i], faces[i + 1]);
                average_error = average_error.max((r - average).abs());
                let centre = steady_closed_form(a0, ell, grid.centres_m()[i]);
                centre_error = centre_error.max((r - centre).abs());
            }
            println!(
                "{} mW/cm² (a₀ = {a0:.3}), {layers:>3} layers, {steps:>4} steps: \
                 max |r − layer mean| = {average_error:.1e}, max |r − r(Z_c)| = {centre_error:.3e}",
                intensity_w_per_m2 / 10.0
            );
            // The layer balance k_D r̄ Δz = (Ψ/c_ref)(Φ_in − Φ_out) and the layer decay
            // Φ_out = Φ_in e^{−(1−r̄)Δz/ℓ} hold for the layer mean of the exact profile too
            // (∫ a/(1+a) dZ = ℓ(a_in − a_out)), so the discrete steady state IS the layer
            // mean of the closed form on any grid: only quadrature and rounding remain.
            assert!(average_error <= 1e-12, "layer-mean error {average_error:e}");
            centre_errors.push(centre_error);
        }
        // Against point values at the centres the gap is the O(Δz²) midpoint error of a
        // smooth profile: it must shrink ≈ 4× per halving (accept ≥ 3×) once the layers
        // at the bleaching front (≈ 60 µm thick at 25 layers, front width ≈ 13 ℓ ≈ 90 µm)
        // resolve it, i.e. from 50 layers on.
        for w in centre_errors[1..].windows(2) {
            assert!(w[0] / w[1] >= 3.0, "centre errors {centre_errors:?}");
        }
        // 1% of the full range of r at the layer centres on the finest grid.
        assert!(centre_errors[centre_errors.len() - 1] <= 0.01);
    }
}

#[test]
fn any_step_keeps_r_in_unit_interval() {
    let m = Material::sp1();
    let k = PhotoKinetics::from_material(&m);
    let grid = LayerGrid::graded(SHEET_M, 100, 0.5e-6);
    let mut column = PhotoColumn::new(&grid);
    for (flux_top, flux_bottom, dt) in [
        (1e3, 1e3, 1e12),
        (0.0, 0.0, 1e300),
        (50.0, 0.0, f64::INFINITY),
        (1e-3, 1e6, 1e30),
    ] {
        column.step(&grid, &k, flux_top, flux_bottom, dt);
        assert!(
            column.sp().iter().all(|r| (0.0..=1.0).contains(r)),
            "{:?}",
            column.sp()
        );
    }
    // After a dark step of infinite length every layer is back to MCH⁺ exactly.
    column.step(&grid, &k, 0.0, 0.0, f64::INFINITY);
    assert!(column.sp().iter().all(|r| *r == 0.0));
    assert_eq!(
        column.transmittance(&grid, &k),
        (-k.attenuation_per_m() * SHEET_M).exp()
    );
}
