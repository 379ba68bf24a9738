//! The chapter-5 swimmer (thesis §5.4–5.5) in the shipped scenes `launch_configs/swimmer_*`.
//!
//! Magnetization mirrored about the middle and a 5 mT, 1 Hz field along z: the wings flap
//! together (see the scene headers). Displacements are measured between whole-cycle
//! boundaries after a start-up transient of 5 cycles, over the next 5 cycles. Print the
//! figures with `cargo test --test swimmer -- --nocapture`.
//!
//! Convergence (release, flat scene): halving `dt_s` (5 → 2.5 ms) changes the drift per
//! cycle by 0.6 %, doubling the pieces (30 → 60) by 1.3 %.

mod common;

use common::displacement_per_cycle;
use gelsim::scene::Scene;
use gelsim::sim::Simulation;

const FLAT: &str = include_str!("../launch_configs/swimmer_flat.yaml");
const LIT: &str = include_str!("../launch_configs/swimmer_lit.yaml");
const PHOTOTAXIS: &str = include_str!("../launch_configs/swimmer_phototaxis.yaml");
const STIFF_WING: &str = include_str!("../launch_configs/swimmer_stiff_wing.yaml");

/// Drive period, s (1 Hz in every scene).
const PERIOD_S: f64 = 1.0;
/// Body length, m.
const LENGTH_M: f64 = 0.030;
/// Start-up cycles left out, and cycles measured.
const SKIP: usize = 5;
const CYCLES: usize = 5;

fn sim(yaml: &str) -> Simulation {
    Simulation::from_scene(&Scene::from_yaml_str(yaml).expect("scene")).expect("sim")
}

/// Net displacement per cycle of a scene, m.
fn per_cycle(yaml: &str) -> nalgebra::Vector3<f64> {
    let mut s = sim(yaml);
    displacement_per_cycle(&mut s, PERIOD_S, SKIP, CYCLES).0
}

#[test]
fn flat_swimmer_has_no_net_displacement() {
    // Without gravity and bubble the flat strip and the field are symmetric under
    // z → −z over half a period (B(t + T/2) = −B(t) flips the flap): power and recovery
    // strokes cancel exactly, leaving rounding.
    let symmetric = FLAT
        .replace(
            "gravity_m_per_s2: [0, 0, -9.80665]",
            "gravity_m_per_s2: [0, 0, 0]",
        )
        .replace("  bubble: {volume_ul: 0.5}\n", "");
    let d = per_cycle(&symmetric);
    println!(
        "flat, no gravity or bubble: {:.2e} L per cycle",
        d.norm() / LENGTH_M
    );
    assert!(
        d.norm() / LENGTH_M < 1e-3,
        "{:.3e} L per cycle",
        d.norm() / LENGTH_M
    );
}

#[test]
fn lit_swimmer_moves_along_its_symmetry_axis() {
    // Curled toward the light from below (wings down), it swims up, +z (fig. 5.4b). The
    // shipped flat scene has the same field, gravity and bubble: its net weight sinks it
    // slowly while it flaps, so the light's doing is the difference of the two.
    let lit = per_cycle(LIT);
    let flat = per_cycle(FLAT);
    let effect = lit - flat;
    println!(
        "lit: per cycle ({:+.3e}, {:+.3e}, {:+.3e}) m = {:.2e} L along z; flat {:+.2e} L; \
         the light's effect {:.2e} L",
        lit.x,
        lit.y,
        lit.z,
        lit.z / LENGTH_M,
        flat.z / LENGTH_M,
        effect.z / LENGTH_M
    );
    // It rises where the unlit one sinks, by more than the no-motion bound of 1e-3 L per
    // cycle, along the axis: sideways drift under a tenth of it.
    assert!(lit.z > 0.0 && flat.z < 0.0, "lit {lit:?}, flat {flat:?}");
    assert!(effect.z / LENGTH_M > 1e-3, "{:.3e}", effect.z / LENGTH_M);
    assert!(effect.x.hypot(effect.y) < 0.1 * effect.z);
}

/// Per-cycle drift along x of `yaml` and of its mirror image, and the antisymmetric part
/// (the effect) and symmetric part (the mismatch) of the pair, m.
fn mirror_pair(yaml: &str, mirrored: &str) -> (f64, f64, f64, f64) {
    assert_ne!(mirrored, yaml);
    let (d, m) = (per_cycle(yaml).x, per_cycle(mirrored).x);
    (d, m, 0.5 * (d - m), 0.5 * (d + m).abs())
}

#[test]
fn swimmer_moves_toward_the_stiffer_wing() {
    // Thesis fig. 5.7c: flat, dark, the +x wing 4× stiffer, no light-induced bend: the
    // stiffer wing flaps less and thrusts less, and the swimmer goes toward it. Turned by
    // 180° (stiffer wing at −x) it must go the other way by the same amount.
    let turned = STIFF_WING.replace(
        "  magnetization: mirrored\n",
        "  magnetization: mirrored\n  heading_deg: 180\n",
    );
    let (d, m, effect, mismatch) = mirror_pair(STIFF_WING, &turned);
    println!(
        "stiffer +x wing: {:+.2e} L per cycle along x; turned 180°: {:+.2e} L; mismatch {:.1e} L",
        d / LENGTH_M,
        m / LENGTH_M,
        mismatch / LENGTH_M
    );
    assert!(
        d > 0.0 && m < 0.0,
        "toward the stiffer wing: {d:.3e}, {m:.3e}"
    );
    // Clearly beyond the flat swimmer's no-motion bound of 1e-3 L per cycle.
    assert!(effect / LENGTH_M > 1e-3, "{:.3e} L", effect / LENGTH_M);
    // The turn is an exact symmetry of the model; only rounding may differ.
    assert!(mismatch < 1e-3 * effect, "mismatch {mismatch:.3e} m");
}

#[test]
fn side_spot_stiffens_its_wing_and_the_swimmer_follows_it() {
    // A spot that brings the +x wing to the lit modulus (fig. 5.6; see the scene header)
    // steers the swimmer toward it, as the thesis's swimmer follows its side light (fig.
    // 5.7b), and the mirrored spot the mirrored way.
    let s = sim(PHOTOTAXIS);
    let rest = s.rest_shapes();
    let half = rest.len() / 2;
    let mean = |r: &[gelsim::model::eigenstrain::RestShapeState]| {
        r.iter().map(|p| p.bending_stiffness_factor).sum::<f64>() / r.len() as f64
    };
    let (dim, lit) = (mean(&rest[..half]), mean(&rest[half..]));
    println!("phototaxis: wing bending stiffness ×{lit:.3} (lit, +x) vs ×{dim:.3}");
    // The spot covers 13 of the wing's 15 mm and the wing's root stays dim, so its mean
    // is below the ×4 of a fully lit gel; at least twice the dim wing's.
    assert!(lit > 2.0 * dim, "the lit wing is stiffer");
    let mirrored = PHOTOTAXIS.replace("center_m: [0.0085, 0]", "center_m: [-0.0085, 0]");
    let (d, m, effect, mismatch) = mirror_pair(PHOTOTAXIS, &mirrored);
    println!(
        "phototaxis: {:+.2e} L per cycle along x (spot on +x), {:+.2e} L (spot on −x); \
         effect {:.2e} L, mismatch {:.2e} L",
        d / LENGTH_M,
        m / LENGTH_M,
        effect.abs() / LENGTH_M,
        mismatch / LENGTH_M
    );
    assert!(d > 0.0 && m < 0.0, "toward the spot: {d:.3e}, {m:.3e}");
    // The mirror pair would cancel exactly if the run kept the x → −x symmetry; what it
    // does not cancel (rounding amplified by the flapping) must stay below half the
    // spot's effect, and that effect beyond the no-motion bound of 1e-3 L per cycle.
    assert!(effect / LENGTH_M > 1e-3, "{:.3e} L", effect / LENGTH_M);
    assert!(
        mismatch < 0.5 * effect.abs(),
        "effect {effect:.3e} m, mismatch {mismatch:.3e} m"
    );
}

#[test]
fn same_scene_twice_is_bit_identical() {
    let run = || {
        let mut s = sim(LIT);
        let mut out = Vec::new();
        for k in 1..=20 {
            s.run_until(k as f64 * 0.1, |_| {}).expect("run");
            out.push(s.observe());
        }
        out
    };
    // Same inputs, same order of floating-point operations: exactly equal.
    assert_eq!(run(), run());
}
