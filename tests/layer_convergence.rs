//! Convergence of the rest shape in the chemistry layers (issue 7): the lit walker and the
//! lit swimmer are lit from BELOW, so their bleaching layer (a few penetration depths
//! ℓ ≈ 7 µm thin) sits at the bottom face. The layer grid is graded toward both faces;
//! the rest curvature after each scene's pre-exposure then converges in the layer count,
//! and the default 40 layers are within 1 % of a 320-layer run.

use gelsim::bench::{Setting, with_setting};
use gelsim::scene::Scene;
use gelsim::sim::Simulation;

/// Mean rest curvature of the photoactive pieces at t = 0 (after the pre-exposure),
/// 1/m, for `scene` at `layers`.
fn rest_curvature(scene: &Scene, layers: u32) -> f64 {
    let setting = Setting {
        dt_s: scene.solver.dt_s,
        segments: gelsim::bench::segments_of(scene),
        layers,
    };
    let sim = Simulation::from_scene(&with_setting(scene, &setting)).expect("builds");
    let active: Vec<f64> = sim
        .rest_shapes()
        .iter()
        .zip(&sim.body().segments)
        .filter(|(_, s)| s.photoactive)
        .map(|(r, _)| r.curvature_per_m)
        .collect();
    active.iter().sum::<f64>() / active.len() as f64
}

fn converges(yaml: &str) {
    let scene = Scene::from_yaml_str(yaml).expect("shipped scene");
    let counts = [10, 20, 40, 80, 160, 320];
    let kappa: Vec<f64> = counts.iter().map(|&l| rest_curvature(&scene, l)).collect();
    let finest = kappa[kappa.len() - 1];
    let errors: Vec<f64> = kappa.iter().map(|k| (k / finest - 1.0).abs()).collect();
    println!(
        "{}: rest curvature against layers (error against 320)",
        scene.name
    );
    for (i, (l, k)) in counts.iter().zip(&kappa).enumerate() {
        let order = (i > 0 && i + 1 < counts.len())
            .then(|| (errors[i - 1] / errors[i]).log2())
            .map_or(String::new(), |p| format!("  observed order {p:.2}"));
        println!(
            "{l:>4} layers: κ₀ = {k:>10.4} 1/m, error {:.2e}{order}",
            errors[i]
        );
    }
    // Monotone refinement: every doubling up to 160 reduces the error.
    for w in errors[..errors.len() - 1].windows(2) {
        assert!(w[1] < w[0], "errors {errors:?}");
    }
    // The scenes' own 40 layers: within 1 % of the finest grid.
    assert!(errors[2] < 0.01, "40 layers: {:.3e}", errors[2]);
}

#[test]
fn lit_walker_rest_curvature_converges_in_layers() {
    converges(include_str!("../launch_configs/walker_floor_lit.yaml"));
}

#[test]
fn lit_swimmer_rest_curvature_converges_in_layers() {
    converges(include_str!("../launch_configs/swimmer_lit.yaml"));
}
