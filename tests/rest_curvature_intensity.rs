//! Steady rest curvature of a 0.5 mm sp1 sheet lit from the top is not monotonic in
//! intensity (DESIGN.md §4.3): it peaks when the bleached front is inside the sheet and
//! collapses when the sheet bleaches through (4800 mW/cm²).

mod common;

use common::steady_column;
use gelsim::model::eigenstrain::section_eigenstrain;
use gelsim::model::layers::LayerGrid;
use gelsim::model::material::Material;
use gelsim::model::photochem::PhotoKinetics;
use gelsim::model::swelling::SwellingLaw;

const SHEET_M: f64 = 0.5e-3;
const INTENSITIES_MW_PER_CM2: [f64; 8] = [10.0, 30.0, 100.0, 300.0, 1000.0, 2000.0, 3000.0, 4800.0];

/// Depth from the top face where the SP fraction falls through 1/2 (linear between layer
/// centres), m; h if it never does.
fn half_bleached_depth(grid: &LayerGrid, sp: &[f64]) -> f64 {
    let z = grid.centres_m();
    for i in 1..sp.len() {
        if sp[i - 1] >= 0.5 && sp[i] < 0.5 {
            return z[i - 1] + (sp[i - 1] - 0.5) / (sp[i - 1] - sp[i]) * (z[i] - z[i - 1]);
        }
    }
    if sp[0] < 0.5 { 0.0 } else { SHEET_M }
}

#[test]
fn curvature_rises_then_falls_with_intensity() {
    // The chapter-2 gel: sp1 without the chapter-4 nanowires, so free swelling is isotropic.
    let m = Material {
        reinforcement_gamma: 0.0,
        ..Material::sp1()
    };
    let k = PhotoKinetics::from_material(&m);
    let law = SwellingLaw::new(&m);
    let ell = 1.0 / k.attenuation_per_m();
    let grid = LayerGrid::graded(SHEET_M, 200, 0.5e-6);
    println!("I [mW/cm²]   a₀      a₀ℓ/h   Z(r=½)/h   κ [1/m]     κh        ε̄         EI/EI_ref");
    let mut curvatures = Vec::new();
    let mut last_front = (0.0, 0.0);
    for intensity in INTENSITIES_MW_PER_CM2 {
        let flux = m.photon_flux_einstein(10.0 * intensity);
        let (column, _) = steady_column(&grid, &k, flux, 0.0);
        let strain: Vec<f64> = column
            .sp()
            .iter()
            .map(|&r| law.log_strains(r).volumetric())
            .collect();
        let modulus: Vec<f64> = column
            .sp()
            .iter()
            .map(|&r| law.shear_modulus_pa(r))
            .collect();
        let s = section_eigenstrain(&grid, &strain, &modulus, law.reference_shear_modulus_pa());
        let a0 = k.light_rate_per_s(flux) / k.dark_rate_per_s;
        let front = half_bleached_depth(&grid, column.sp());
        println!(
            "{intensity:>9.0}  {a0:>7.3}  {:>7.4}  {:>8.4}  {:>10.3}  {:>8.5}  {:>9.5}  {:>8.4}",
            a0 * ell / SHEET_M,
            front / SHEET_M,
            s.curvature_per_m,
            s.curvature_per_m * SHEET_M,
            s.axial_strain,
            s.bending_stiffness_factor
        );
        // Light on the top face contracts the top: the sheet curls toward the light.
        assert!(
            s.curvature_per_m > 0.0,
            "κ = {} at {intensity} mW/cm²",
            s.curvature_per_m
        );
        curvatures.push(s.curvature_per_m);
        last_front = (a0 * ell, front);
    }
    let (peak_index, peak) =
        curvatures
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::MIN),
                |best, (i, c)| if c > best.1 { (i, c) } else { best },
            );
    let last = curvatures[curvatures.len() - 1];
    println!(
        "peak κ = {peak:.3} 1/m at {} mW/cm²; κ(4800)/κ_peak = {:.3}",
        INTENSITIES_MW_PER_CM2[peak_index],
        last / peak
    );
    assert!(
        peak_index > 0 && peak_index < curvatures.len() - 1,
        "maximum at the end of the sweep: {curvatures:?}"
    );
    // Rising up to the peak, falling after it.
    assert!(curvatures[..=peak_index].windows(2).all(|w| w[1] > w[0]));
    assert!(curvatures[peak_index..].windows(2).all(|w| w[1] < w[0]));
    // A sharp front at depth Z_f gives κ ∝ Z_f (h − Z_f): ≈ 0.2 of the peak for
    // Z_f ≈ 0.95 h. Half the peak leaves room for the graded front and stiffening.
    assert!(last < 0.5 * peak, "κ(4800) = {last}, peak {peak}");
    // Bleach-through at 4800 mW/cm²: the front a₀ℓ and the r = ½ depth reach 0.9 h.
    let (front_closed_form, front_column) = last_front;
    assert!(
        front_closed_form >= 0.9 * SHEET_M,
        "a₀ℓ = {front_closed_form}"
    );
    assert!(front_column >= 0.9 * SHEET_M, "Z(r = ½) = {front_column}");
}
