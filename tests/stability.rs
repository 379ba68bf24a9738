//! Stability suite (issue 7, item 3): settings at and beyond the edges of the shipped
//! scenes. Each case states what passes, one of
//! - **finite**: every step stays finite (the run's divergence guard would stop it) and
//!   Newton meets its tolerance;
//! - **bounded energy**: in a passive run (loads constant in time, no contact) the
//!   mechanical energy E = kinetic + elastic + field/weight potential
//!   ([`gelsim::model::integrator::energy`]) never rises above its start: backward Euler
//!   with dampers and drag only removes energy, except through negative curvature of the
//!   potential along a step, of order (Δq)²;
//! - **convergence when dt halves**: an observable at dt, dt/2, dt/4 whose differences
//!   shrink at the scheme's first order;
//! - **a clear error** for a setting that cannot be honoured.
//!
//! Runs are short and coarse where the case allows (said per case) so the suite fits CI
//! (tests in debug, deps at opt-level 2).
mod common;

use common::{Cantilever, elastica, shipped_scene};
use gelsim::model::fluid::{Medium, PieceFluid};
use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// A clamped 15 × 5 × 0.5 mm sp1 cantilever (the shipped elastica scene's body) with
/// extra YAML for `material`, `field`, `environment` and `solver`.
fn cantilever(
    thickness_m: f64,
    material: &str,
    field: &str,
    environment: &str,
    solver: &str,
) -> Scene {
    let text = format!(
        "name: cantilever\nduration_s: 10\n\
         robot: {{kind: strip, length_m: 0.015, width_m: 0.005, thickness_m: {thickness_m}, \
         segments: 20, clamp: root}}\n\
         material: {{preset: sp1{material}}}\nfield: {field}\nenvironment: {environment}\n\
         solver: {solver}\n"
    );
    Scene::from_yaml_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Run `scene` for `duration_s`, calling `each` after every step; panics (naming the step
/// and quantity) if the run diverges, and asserts every Newton solve converged.
fn run_converged(scene: &Scene, duration_s: f64, each: impl FnMut(&Simulation)) -> Simulation {
    let mut sim = Simulation::from_scene(scene).unwrap();
    sim.run_until(duration_s, each)
        .unwrap_or_else(|e| panic!("{}: {e}", scene.name));
    let h = sim.health();
    assert_eq!(
        h.unconverged_steps, 0,
        "{}: {} of {} steps unconverged",
        scene.name, h.unconverged_steps, h.steps
    );
    sim
}

/// Energy record of a passive run, J: E(0), the largest E(t) − E(0), the largest rise over
/// one step, and the energy released E(0) − min E(t).
struct EnergyRecord {
    start_j: f64,
    above_start_j: f64,
    step_rise_j: f64,
    released_j: f64,
}

fn energy_record(scene: &Scene, duration_s: f64) -> EnergyRecord {
    let start_j = Simulation::from_scene(scene).unwrap().energy().total_j();
    let (mut hi, mut lo, mut last, mut step_rise) = (start_j, start_j, start_j, 0.0_f64);
    run_converged(scene, duration_s, |sim| {
        let e = sim.energy().total_j();
        assert!(e.is_finite());
        hi = hi.max(e);
        lo = lo.min(e);
        step_rise = step_rise.max(e - last);
        last = e;
    });
    EnergyRecord {
        start_j,
        above_start_j: hi - start_j,
        step_rise_j: step_rise,
        released_j: start_j - lo,
    }
}

/// Bounded energy: the energy released is positive and neither E(t) − E(0) nor any
/// one-step rise exceeds [`ENERGY_RISE`] of it.
fn assert_energy_bounded(case: &str, scene: &Scene, duration_s: f64) {
    let r = energy_record(scene, duration_s);
    eprintln!(
        "{case}: E(0) {:.3e} J, released {:.3e} J, max above E(0) {:.3e} J, max step rise {:.3e} J",
        r.start_j, r.released_j, r.above_start_j, r.step_rise_j
    );
    assert!(r.released_j > 0.0, "{case}: nothing moved");
    assert!(
        r.above_start_j <= ENERGY_RISE * r.released_j,
        "{case}: E rose above E(0)"
    );
    assert!(
        r.step_rise_j <= ENERGY_RISE * r.released_j,
        "{case}: E rose over a step"
    );
}

/// Backward Euler may raise E only where the potential curves down along a step, by
/// O(|Δq|²) per step; the Newton tolerance (1e-9 of the update) leaves a further rounding
/// of that order. A rise above 1e-6 of the energy the run released is neither.
const ENERGY_RISE: f64 = 1e-6;

/// The observable at the end of `duration_s` for steps dt, dt/2, dt/4 (`scene_for(dt)`),
/// with the two successive differences and the observed order log₂(d₁/d₂).
fn dt_convergence(
    scene_for: impl Fn(f64) -> Scene,
    dt_s: f64,
    duration_s: f64,
    observable: impl Fn(&Simulation) -> f64,
) -> ([f64; 3], f64) {
    let values: [f64; 3] = std::array::from_fn(|k| {
        let sim = run_converged(&scene_for(dt_s / f64::from(1 << k)), duration_s, |_| {});
        observable(&sim)
    });
    let (d1, d2) = ((values[0] - values[1]).abs(), (values[1] - values[2]).abs());
    (values, (d1 / d2).log2())
}

/// The differences must shrink: by at least √2 per halving (order ≥ 0.5). Backward Euler
/// is first order asymptotically; at coarse steps the next error term can make the
/// observed order lower or higher, but not zero or negative.
fn assert_converges(case: &str, values: [f64; 3], order: f64) {
    eprintln!("{case}: {values:?}, observed order {order:.2}");
    assert!(order >= 0.5, "{case}: {values:?} converge at order {order}");
}

/// Tip height of a clamped strip, m.
fn tip_z(sim: &Simulation) -> f64 {
    sim.observe().limbs[0].tip_m[2]
}

/// Ultra-soft gel (G = 20 Pa, 1 % of sp1): a cantilever collapsing under its own weight
/// in air (weight/bending ratio ρgAL³/EI ≈ 1e7, against 1e5 for sp1: it hangs straight
/// down). Passes on **bounded energy**: the run is passive, and a soft rod taking large
/// rotations in few steps is where an implicit integrator could pump energy.
#[test]
fn ultra_soft_gel_collapses_without_gaining_energy() {
    let scene = cantilever(
        0.0005,
        ", shear_modulus_pa: 20",
        "{kind: off}",
        "{}",
        "{dt_s: 0.001}",
    );
    assert_energy_bounded("ultra-soft", &scene, 1.0);
}

/// Stiff gel with strong reinforcement (G = 200 kPa, γ = 100: E along the wires 80 MPa,
/// first mode ≈ 100 Hz) released under gravity. Passes on **convergence when dt halves**
/// of the tip height after 40 ms: the stiff axial and shear modes are far above 1/dt and
/// must be damped out by backward Euler without spoiling the bending response.
#[test]
fn stiff_reinforced_gel_converges_in_dt() {
    let (values, order) = dt_convergence(
        |dt| {
            cantilever(
                0.0005,
                ", shear_modulus_pa: 2e5, reinforcement_gamma: 100",
                "{kind: off}",
                "{}",
                &format!("{{dt_s: {dt}}}"),
            )
        },
        4e-4,
        0.04,
        tip_z,
    );
    assert_converges("stiff reinforced", values, order);
}

/// Very strong field: β = A M B L²/EI = 300 (the elastica tests' definition) reached
/// with M = 1000 A/m and B = 0.39 T perpendicular to the rod, switched on at t = 0.
/// Passes on **bounded energy** (the field is constant, so the run is passive; the
/// magnetic Hessian is strongly indefinite where the rod turns through the field).
#[test]
fn very_strong_field_snaps_up_without_gaining_energy() {
    let beta = 300.0;
    let magnetization = 1000.0;
    // field_for_beta is for sp1's 150 A/m: the same β at M needs 150/M of its field.
    let b = Cantilever::new(20).field_for_beta(beta) * 150.0 / magnetization;
    assert!(b <= 1.0, "within the scene's field range: {b} T");
    let scene = cantilever(
        0.0005,
        &format!(", magnetization_a_per_m: {magnetization}"),
        &format!("{{kind: constant, vector_t: [0, 0, {b}]}}"),
        "{gravity_m_per_s2: [0, 0, 0]}",
        "{dt_s: 0.001}",
    );
    assert_energy_bounded("β = 300", &scene, 0.5);
}

/// Antiparallel field just around the buckling threshold β_c = π²/4, where the straight
/// rod's stiffness vanishes (the Newton matrix is singular at β_c). Passes on a converged
/// static solve: at 0.97 β_c a bent start returns to straight, at 1.05 β_c the rod sits on
/// the post-buckled branch of the shooting reference. Tolerance: the discrete threshold
/// differs from π²/4 by O(1/N²) (≈ 2e-3 at N = 20), which moves the small post-buckling
/// angle θ ∝ √(β − β_c) by ≈ 2e-3/(2 · 0.05) = 2 %; 5 % allows for it.
#[test]
fn antiparallel_field_near_the_buckling_threshold() {
    let beta_c = (PI / 2.0).powi(2);
    let solve = |factor: f64| {
        let mut c = Cantilever::new(20);
        c.bend_uniformly(0.05);
        let b = c.field_for_beta(factor * beta_c);
        assert!(
            c.solve_static(Vector3::new(-b, 0.0, 0.0)),
            "Newton at {factor} β_c"
        );
        c.tip_angle()
    };
    let below = solve(0.97);
    assert!(below.abs() < 1e-8, "straight below β_c: tip angle {below}");
    let above = solve(1.05);
    let reference = elastica(1.05 * beta_c, PI, (1e-3, 3.0 * beta_c)).tip_angle;
    eprintln!("1.05 β_c: tip angle {above:.5} rad, shooting {reference:.5} rad");
    assert!(((above.abs() - reference) / reference).abs() < 0.05);
}

/// Instant field reversal: the β ≈ 5 cantilever (shipped scene) settles under +z for
/// 0.25 s, then the field flips to −z in one step and the rod whips through the
/// antiparallel state. Passes on **convergence when dt halves** of the tip height 0.25 s
/// after the flip.
#[test]
fn instant_field_reversal_converges_in_dt() {
    let (values, order) = dt_convergence(
        |dt| {
            shipped_scene(
                "cantilever_elastica",
                &[
                    (
                        "  kind: constant\n  vector_t: [0, 0, 0.0436]",
                        "  kind: program\n  steps:\n\
                         \x20   - {duration_s: 0.25, field: {kind: constant, vector_t: [0, 0, 0.0436]}}\n\
                         \x20   - {duration_s: 10, field: {kind: constant, vector_t: [0, 0, -0.0436]}}",
                    ),
                    (
                        "gravity_m_per_s2: [0, 0, 0]",
                        &format!("gravity_m_per_s2: [0, 0, 0]\nsolver: {{dt_s: {dt}}}"),
                    ),
                ],
            )
        },
        2e-3,
        0.5,
        tip_z,
    );
    assert_converges("field reversal", values, order);
}

/// Rotation above the step-out frequency: a free 30 × 5 × 0.5 mm strip in water (10
/// pieces: coarse, it stays nearly straight) in a 5 mT field turning at 5 Hz in its plane.
/// Its drag-limited step-out m B/ζ is ≈ 0.75 Hz from the in-plane Stokes drag alone
/// (ζ = 16 μ L³/36; form drag lowers it further), so it cannot follow and rocks
/// back and forth (asynchronous regime): it turns at well under half the field's rate.
/// Passes on **convergence when dt halves** of its heading after 1 s, i.e. the time step
/// resolves the slipping, not only the field period.
#[test]
fn rotation_above_step_out_converges_in_dt() {
    let scene_for = |dt: f64| {
        Scene::from_yaml_str(&format!(
            "name: spinner\nduration_s: 10\n\
             robot: {{kind: strip, length_m: 0.03, width_m: 0.005, thickness_m: 0.0005, segments: 10}}\n\
             material: {{preset: sp1}}\n\
             field: {{kind: rotating, amplitude_t: 0.005, frequency_hz: 5, plane: xy}}\n\
             environment: {{gravity_m_per_s2: [0, 0, 0], medium: {{kind: water}}}}\n\
             solver: {{dt_s: {dt}}}\n"
        ))
        .unwrap()
    };
    // Unwrapped heading over 1 s at the finest step: the mean rate.
    let mut turned = 0.0;
    let mut last = 0.0;
    run_converged(&scene_for(2.5e-4), 1.0, |sim| {
        let h = sim.observe().heading_rad;
        turned += (h - last + PI).rem_euclid(TAU) - PI;
        last = h;
    });
    eprintln!(
        "above step-out: turned {turned:.3} rad in 1 s, field {:.3} rad",
        5.0 * TAU
    );
    assert!(turned.abs() < 0.5 * 5.0 * TAU, "slips behind the field");
    // From 1 ms: at 4 and 2 ms two error terms of opposite sign nearly cancel (the
    // differences go 5e-6 then 3e-5 rad), which is no test of convergence.
    let (values, order) = dt_convergence(scene_for, 1e-3, 1.0, |sim| sim.observe().heading_rad);
    assert_converges("above step-out", values, order);
}

/// 4800 mW/cm² from above on the 30 mm sp1 strip with self-contact (shipped
/// `strip_curl_bright`: `strip_lit` with τ_sw shortened to 10 s so the curl forms within
/// the run — 10 s of sim time instead of minutes): the bleaching front curls the strip
/// until its ends touch.
/// Passes on **finite** and on momentum: nothing outside acts on the strip (no gravity, no
/// fluid), so its centroid must stay put while it rolls up against itself. Before the
/// exact piece–piece contact coupling in Newton this case stalled (half the steps
/// unconverged) and the strip flew off at 40 mm/s. With up to 100 contact points
/// switching between stick and slip, the hardest steps take 21 Newton iterations.
#[test]
fn bright_light_curls_a_strip_into_a_closed_shape() {
    let scene = shipped_scene("strip_curl_bright", &[]);
    let mut closest = f64::INFINITY;
    let mut deepest = 0.0_f64;
    let sim = run_converged(&scene, 10.0, |sim| {
        closest = closest.min(sim.observe().leg_span_m);
        for c in sim.contacts() {
            let config = sim.configuration();
            deepest = deepest.min(c.gap_m(&config.position_m, &config.orientation));
        }
    });
    let drift = Vector3::from(sim.observe().displacement_m).norm();
    eprintln!(
        "4800 mW/cm²: ends {:.3} mm apart at closest, deepest overlap {:.2} µm, centroid drift {:.2e} m",
        1e3 * closest,
        -1e6 * deepest,
        drift
    );
    // Closed: the ends come within one sheet thickness (0.5 mm) of each other.
    assert!(closest < 0.5e-3);
    // The self-contact penalty holds: overlap below a tenth of the thickness.
    assert!(-deepest < 0.05e-3);
    // Momentum: Newton meets 1e-9 of each piece's update (1 mm pieces), so the centroid
    // may drift by up to ~1e-12 m per step: 1e-9 m over the 1000 steps.
    assert!(drift < 1e-9, "centroid drifted {drift} m");
}

/// A strip that curls shut at steps too long for Newton: the SP2 gel of the chapter-4
/// transient walker at its first estimate (Ψ = 0.2, which bleaches through more
/// slowly and curls the sheet tighter than the shipped Ψ = 0.8; with that one no step of
/// this case is hard) on the shipped `strip_lit` sheet (no wires, 10 pieces, in air
/// without gravity) under its walker's 23.5 mW/cm², at 25 ms steps. Its ends meet after ≈ 2
/// minutes; taken whole, 6 of its 12000 steps do not converge and it then drifts off
/// (0.28 mm by 300 s; at 50 ms it flew off at ≈ 1 m/s). Passes on **finite** and on
/// momentum, every step converged: the steps Newton cannot converge whole are taken again
/// in parts ([`gelsim::sim::RETAKE_PARTS`]), and this case needs that.
#[test]
fn a_strip_curling_shut_at_long_steps_takes_its_hard_steps_in_parts() {
    let scene = shipped_scene(
        "strip_lit",
        &[
            ("preset: sp1", "preset: sp2\n  quantum_yield: 0.2"),
            ("intensity_mw_per_cm2: 96", "intensity_mw_per_cm2: 23.5"),
            ("dt_s: 0.01", "dt_s: 0.025"),
            ("segments: 30", "segments: 10"),
        ],
    );
    let mut closest = f64::INFINITY;
    let sim = run_converged(&scene, 300.0, |sim| {
        closest = closest.min(sim.observe().leg_span_m);
    });
    let drift = Vector3::from(sim.observe().displacement_m).norm();
    let retaken = sim.health().retaken_steps;
    eprintln!(
        "SP2 strip at 25 ms: ends {:.3} mm apart at closest, {retaken} steps retaken in parts, \
         centroid drift {drift:.2e} m",
        1e3 * closest
    );
    // Closed: the ends come within one sheet thickness (0.5 mm) of each other.
    assert!(closest < 0.5e-3, "ends {closest} m apart");
    assert!(
        retaken > 0,
        "no step needed parts: the case no longer tests them"
    );
    // Momentum: Newton meets 1e-9 of each piece's update (3 mm pieces), which leaves each
    // step a velocity error up to ≈ 3e-12 m / 25 ms = 1.2e-10 m/s, kept for the rest of the
    // run (no drag in air). 12000 of them at random signs add up to ≈ √12000 × 1.2e-10
    // m/s × 150 s ≈ 2e-6 m. Taken whole, the unconverged steps drift it 0.28 mm.
    assert!(drift < 2e-6, "centroid drifted {drift} m");
}

/// Light pulse trains and long dark relaxation: the fast PA gel (τ_sw = 15 s, k_D = 0.5/s)
/// strip lit from above in three 5 s pulses, then 120 s (8 τ_sw) of dark. Mechanics at 50
/// ms and 10 pieces (coarse: the free strip only follows its rest shape). Passes on
/// **finite** and on the relaxation law: once the SP has reverted (at t = 60 s, 35 s after
/// the last pulse, e^{−k_D·35 s} ≈ 3e-8), the rest curvature decays exactly as
/// e^{−t/τ_sw} (the update is the exact exponential), to 1e-3.
#[test]
fn light_pulses_then_long_dark_relax_back_exponentially() {
    let pulses: String = (0..3)
        .map(|k| {
            format!(
                "  - {{name: p{k}, direction: [0, 0, -1], intensity_mw_per_cm2: 30, \
                 start_s: {}, stop_s: {}}}\n",
                10 * k,
                10 * k + 5
            )
        })
        .collect();
    let scene = Scene::from_yaml_str(&format!(
        "name: pulses\nduration_s: 150\n\
         robot: {{kind: strip, length_m: 0.03, width_m: 0.005, thickness_m: 0.0005, segments: 10}}\n\
         material: {{preset: pa}}\nlights:\n{pulses}\
         environment: {{gravity_m_per_s2: [0, 0, 0]}}\n\
         solver: {{dt_s: 0.05, chemistry_dt_s: 0.5}}\n"
    ))
    .unwrap();
    let tau = gelsim::model::material::Material::pa().swelling_time_s;
    let mut peak = 0.0_f64;
    let mut at_60 = None;
    let sim = run_converged(&scene, 150.0, |sim| {
        let k = sim.rest_shapes()[5].curvature_per_m;
        let sp = sim.observe().mean_sp_fraction;
        assert!((0.0..=1.0).contains(&sp), "SP fraction {sp}");
        peak = peak.max(k.abs());
        if at_60.is_none() && sim.time_s() >= 60.0 - 1e-9 {
            at_60 = Some((sim.time_s(), k));
        }
    });
    let (t1, k1) = at_60.unwrap();
    let k2 = sim.rest_shapes()[5].curvature_per_m;
    let ratio = k2 / k1;
    let expected = (-(sim.time_s() - t1) / tau).exp();
    eprintln!(
        "pulses: peak κ0 {peak:.2} 1/m, κ0(60 s) {k1:.3e}, ratio {ratio:.4e} vs {expected:.4e}"
    );
    assert!(peak > 1.0, "the pulses bend the strip");
    assert!((ratio / expected - 1.0).abs() < 1e-3);
}

/// Added mass 20× the body's: a cantilever 0.19 mm thick (plate added mass ρ_w π b²/4 per
/// length against ρ_s b h) in water, bent by a β ≈ 5 field and its net weight, both
/// constant. Passes on **bounded energy** (kinetic energy includes the added mass): the
/// added mass is treated implicitly, frozen in the world frame at the step start.
#[test]
fn heavy_added_mass_run_does_not_gain_energy() {
    let h = 0.00019;
    let (l, b) = (0.015 / 20.0, 0.005);
    let added = PieceFluid::plate(&Medium::water_20c(), l, b, h)
        .added_mass_kg
        .z;
    let ratio = added / (gelsim::model::material::Material::sp1().density_kg_per_m3 * l * b * h);
    assert!(ratio >= 20.0, "added-mass ratio {ratio}");
    // β ≈ 5 at this thickness: EI ∝ h³ and A M ∝ h, so B scales with h².
    let field = 0.0436 * (h / 0.0005_f64).powi(2);
    let scene = cantilever(
        h,
        "",
        &format!("{{kind: constant, vector_t: [0, 0, {field}]}}"),
        "{medium: {kind: water}}",
        "{dt_s: 0.001}",
    );
    eprintln!("added-mass ratio {ratio:.1}");
    assert_energy_bounded("added mass", &scene, 1.0);
}

/// 200 segments per limb (801 pieces, 12.5–15 µm segments of a 0.5 mm sheet): the lit
/// walker (shipped `walker_floor_lit`) settling onto the floor, 50 ms only (the cost is
/// per piece). Passes on **finite** and on resolution: its leg span at 50, 100 and 200
/// segments per limb converges (the arcs' chords are second order in ds; 1.5–3 in the
/// observed order admits contact points moving between resolutions).
#[test]
fn two_hundred_segments_per_limb() {
    let span = |n: u32| {
        let scene = shipped_scene(
            "walker_floor_lit",
            &[("segments_per_limb: 6", &format!("segments_per_limb: {n}"))],
        );
        run_converged(&scene, 0.05, |_| {}).observe().leg_span_m
    };
    let s: [f64; 3] = [span(50), span(100), span(200)];
    let order = ((s[0] - s[1]).abs() / (s[1] - s[2]).abs()).log2();
    eprintln!("leg span at 50/100/200 segments per limb: {s:?} m, observed order {order:.2}");
    assert!((1.5..3.0).contains(&order));
}

/// 20 ms steps (5× the shipped 4 ms) for the lit walker on its floor in water under the
/// rotating field, 3 s. Passes on **convergence when dt halves** of the leg span's mean
/// over the last field cycle before 3 s: its errors at 20 and 10 ms against 0.625 ms must
/// shrink at order ≥ 0.5, as in [`assert_converges`] (contact and lagged friction are
/// resolved inside the implicit step, so the coarse step is still consistent). Every run
/// samples the span at the same instants, every 20 ms. The span at one instant is no
/// measure here: the landings' ±4 µm spikes shift by fractions of a millisecond with the
/// step, so at 3 s it was 0.55 and 0.53 µm off at 20 and 10 ms, and a difference between
/// two fine steps sits at a 0.1 µm floor.
#[test]
fn twenty_millisecond_steps_converge() {
    const SAMPLE_S: f64 = 0.02;
    let cycle_start_s = 3.0 - 1.0 / 0.7;
    let mean_span = |dt: f64| {
        let scene = shipped_scene(
            "walker_floor_lit",
            &[("dt_s: 0.004", &format!("dt_s: {dt}"))],
        );
        let (mut sum, mut count) = (0.0, 0.0);
        run_converged(&scene, 3.0, |sim| {
            let t = sim.time_s();
            // The clock's rounding over these ≤ 4800 steps is ~1e-13 s, far inside 1e-9
            // and far below the finest step.
            let on_sample = ((t / SAMPLE_S).round() * SAMPLE_S - t).abs() < 1e-9;
            if on_sample && t > cycle_start_s {
                sum += sim.observe().leg_span_m;
                count += 1.0;
            }
        });
        sum / count
    };
    let reference = mean_span(0.000625);
    let values = [mean_span(0.02), mean_span(0.01)];
    let errors = values.map(|v| (v - reference).abs());
    let order = (errors[0] / errors[1]).log2();
    eprintln!(
        "20 ms steps: errors of the last cycle's mean leg span at 20 and 10 ms {:.3e}, {:.3e} m \
         against 0.625 ms",
        errors[0], errors[1]
    );
    assert_converges("20 ms steps", [values[0], values[1], reference], order);
}

/// Steep incline with high friction: the dark, field-free walker in water on a 60°
/// incline with μ = 5 (tan 60° = 1.7 < μ: it must stick). Passes on **finite** and on
/// sticking: friction is regularised so that a sticking contact creeps at most at
/// v_slip·|f_t|/(μN), with equality in the stick branch of the regularised friction,
/// and sliding past μN would move faster than v_slip itself, 2.9× the bound at μ = 5.
/// Friction carries the whole downhill load W sin a (W the net
/// weight), while the penalty's N is less than W cos a as long as the squeeze film under
/// the flat sheet still carries part of it, so the bound is v_slip·W sin a/(μ N) with the
/// penalty's N of each step, averaged over the window (the creep is the window's mean
/// speed): v_slip·tan a/μ = 3.5 µm/s once the film has drained. Measured over 1–3 s after
/// landing.
#[test]
fn steep_incline_with_high_friction_sticks() {
    let scene = shipped_scene(
        "walker_floor_dark",
        &[
            (
                "floor: {friction: 5}",
                "floor: {incline_deg: 60, friction: 5}",
            ),
            (
                "field:\n  kind: rotating\n  amplitude_t: 0.0145\n  frequency_hz: 0.7\n  plane: zx\n",
                "",
            ),
        ],
    );
    let incline = 60f64.to_radians();
    let v_slip = scene.solver.slip_speed_m_per_s;
    let water = Medium::water_20c();
    let mut at_1s = None;
    let (mut bound_sum, mut samples) = (0.0, 0usize);
    let sim = run_converged(&scene, 3.0, |sim| {
        if sim.time_s() < 1.0 - 1e-9 {
            return;
        }
        if at_1s.is_none() {
            at_1s = Some((sim.time_s(), Vector3::from(sim.observe().centroid_m)));
        }
        let net_weight_n: f64 = sim
            .body()
            .segments
            .iter()
            .zip(&sim.mechanics().length_m)
            .map(|(seg, len)| {
                let displaced = water.density_kg_per_m3 * len * seg.width_m * seg.thickness_m;
                (seg.mass_kg - displaced) * gelsim::model::constants::STANDARD_GRAVITY_M_PER_S2
            })
            .sum();
        let penalty_n: f64 = sim.contacts().iter().map(|c| c.lagged_normal_force_n).sum();
        bound_sum += v_slip * net_weight_n * incline.sin() / (5.0 * penalty_n);
        samples += 1;
    });
    let (t1, x1) = at_1s.unwrap();
    let speed = (Vector3::from(sim.observe().centroid_m) - x1).norm() / (sim.time_s() - t1);
    let bound = bound_sum / samples as f64;
    eprintln!(
        "60° incline: creep {:.3} µm/s, bound {:.3} µm/s (v_slip tan a/μ = {:.3})",
        1e6 * speed,
        1e6 * bound,
        1e6 * v_slip * incline.tan() / 5.0
    );
    // 5 %: the stick branch meets the bound itself, up to N lagging one step and the
    // film's share changing over the window.
    assert!(speed <= 1.05 * bound, "slides at {speed} m/s");
}

/// A 30-minute exposure: the shipped sp1 strip under 96 mW/cm² from above for 1800 s
/// (4 τ_sw: 3× the shipped 10 min). Mechanics at 1 s steps (coarse: the free strip only
/// follows its slowly swelling rest shape). Passes on **finite**, SP within [0, 1], and
/// **convergence when the chemistry dt halves** (4, 2, 1 s) of the rest curvature at
/// 30 min: the photochemistry freezes the flux over a step, first order.
#[test]
fn thirty_minute_exposure_converges_in_chemistry_dt() {
    let values: [f64; 3] = std::array::from_fn(|k| {
        let dt = 4.0 / f64::from(1 << k);
        let scene = shipped_scene(
            "strip_lit",
            &[
                ("dt_s: 0.01", "dt_s: 1"),
                ("chemistry_dt_s: 0.5", &format!("chemistry_dt_s: {dt}")),
            ],
        );
        let sim = run_converged(&scene, 1800.0, |sim| {
            let sp = sim.observe().mean_sp_fraction;
            assert!((0.0..=1.0).contains(&sp), "SP fraction {sp}");
        });
        sim.rest_shapes()[15].curvature_per_m
    });
    let order = ((values[0] - values[1]).abs() / (values[1] - values[2]).abs()).log2();
    assert_converges("30 min exposure", values, order);
}
