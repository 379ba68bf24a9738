//! Light-only rest shapes through the whole pipeline (scene → chemistry → swelling →
//! rod network), and the rest shape of a uniform κ0: a circular arc of radius 1/κ0.

mod common;

use gelsim::model::body::{Attachment, Body, Sheet};
use gelsim::model::eigenstrain::RestShapeState;
use gelsim::model::integrator::{
    BodyState, Configuration, Dynamics, Loads, Mechanics, NewtonSettings, Scheme, Stepper,
};
use gelsim::model::material::Material;
use gelsim::scene::{Environment, FieldSpec, Scene};
use gelsim::sim::Simulation;
use nalgebra::Vector3;

const STRIP: &str = r#"
name: arc test
duration_s: 400
robot: {kind: strip, length_m: 0.02, width_m: 0.004, thickness_m: 0.0005, segments: 24}
material: {preset: sp1, swelling_time_s: 2}
lights:
  - {name: top, direction: [0, 0, -1], intensity_mw_per_cm2: 96}
environment: {gravity_m_per_s2: [0, 0, 0]}
solver: {dt_s: 0.05, chemistry_dt_s: 0.5, newton_tolerance: 1.0e-12}
"#;

#[test]
fn lit_strip_settles_to_its_rest_shape_curled_toward_the_light() {
    let scene = Scene::from_yaml_str(STRIP).unwrap();
    let mut sim = Simulation::from_scene(&scene).unwrap();
    sim.run_until(scene.duration_s, |_| {}).unwrap();
    let rest = sim.rest_shapes();
    // Curling tilts the outer segments away from the beam, so they get less light
    // (flux ∝ cos of the tilt) and curl less than the middle.
    let mid = rest[rest.len() / 2].curvature_per_m;
    assert!(mid > 50.0, "96 mW/cm² curls the strip, κ0 = {mid}");
    assert!(rest[0].curvature_per_m < mid);
    // Every joint has reached its rest rotation: with no field, gravity or contact the
    // settled strip carries no elastic load.
    let config = sim.configuration();
    for (joint, params) in sim.body().joints.iter().zip(&sim.mechanics().joints) {
        let Attachment::SegmentTip(p) = joint.parent else {
            unreachable!("a free strip")
        };
        let relative = config.orientation[p].inverse() * config.orientation[joint.child];
        let theta = relative.scaled_axis();
        let err = (theta - params.rest_rotation).norm() / params.rest_rotation.norm();
        // Newton tolerance 1e-12 plus the quasi-static lag behind the last, slow
        // rest-shape changes (dt 0.05 s against τ_sw = 2 s at steady light).
        assert!(
            err < 1e-6,
            "joint {}: {theta:?} vs rest {:?}",
            joint.child,
            params.rest_rotation
        );
    }
    // Lit from above, the strip curls toward the light: its ends rise above its middle.
    let obs = sim.observe();
    let middle_z = config.position_m[config.position_m.len() / 2].z;
    assert!(obs.limbs[0].tip_m[2] > middle_z);
    // Constant light and settled swelling (τ_sw = 2 s, 400 s run): the rest shape froze,
    // and a frozen rest shape no longer changes.
    let frozen = sim.rest_shape_frozen_at_s().expect("rest shape froze");
    assert!(frozen < scene.duration_s);
    let before = sim.rest_shapes().to_vec();
    sim.run_until(scene.duration_s + 10.0, |_| {}).unwrap();
    assert_eq!(sim.rest_shapes(), &before[..]);
}

/// A pre-exposed body starts in its rest shape: at t = 0 every joint is at its rest
/// rotation, so without loads nothing moves.
#[test]
fn pre_exposed_strip_starts_in_its_rest_shape() {
    let text = STRIP.replace(
        "duration_s: 400",
        "duration_s: 1\ninitial: {pre_exposure_s: 400}",
    );
    let scene = Scene::from_yaml_str(&text).unwrap();
    let mut sim = Simulation::from_scene(&scene).unwrap();
    let kappa = sim.rest_shapes()[12].curvature_per_m;
    assert!(kappa > 20.0, "400 s of light curl it: κ0 = {kappa}");
    let start = sim.configuration().clone();
    sim.step().unwrap();
    let moved = start
        .position_m
        .iter()
        .zip(&sim.configuration().position_m)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    // Only the rest-shape change of one chemistry step drives it: the chemistry has
    // settled to e^{-20} (400 s against 1/k_D = 20 s) and the swelling with it.
    assert!(
        moved < 1e-9,
        "the pre-exposed strip moved {moved} m in its first step"
    );
}

#[test]
fn uniform_rest_curvature_is_a_circular_arc_of_radius_one_over_kappa0() {
    let material = Material::sp1();
    let sheet = Sheet {
        thickness_m: 5e-4,
        wire_angle_rad: 0.0,
    };
    let n = 24;
    let body = Body::strip(&material, sheet, 0.02, 0.004, n, false);
    // A strong, contracted rest state: κ0 = 150 1/m over 20 mm is a 172° arc.
    let kappa = 150.0;
    let rest = vec![
        RestShapeState {
            curvature_per_m: kappa,
            axial_strain: -0.03,
            ..RestShapeState::flat()
        };
        n
    ];
    let mech = Mechanics::new(&body, &rest);
    let placement = body.rest_placement(&vec![RestShapeState::flat(); body.segments.len()]);
    let mut state = BodyState::at_rest(Configuration {
        position_m: placement.position_m,
        orientation: placement.orientation,
    });
    let mut stepper = Stepper::new(&body, Scheme::BackwardEuler);
    let loads = Loads {
        field_t: Vector3::zeros(),
        gravity_m_per_s2: Vector3::zeros(),
        fluid: None,
        contact: None,
    };
    let newton = NewtonSettings {
        tolerance: 1e-13,
        max_iterations: 200,
    };
    // Long backward-Euler steps: the mass term only pins the free rigid-body modes.
    for _ in 0..5 {
        let stats = stepper.step(
            &body,
            &mech,
            0.0,
            &mut state,
            &loads,
            10.0,
            Dynamics::Inertial,
            &newton,
        );
        assert!(stats.converged);
    }
    let end = |i: usize, sign: f64| {
        state.config.position_m[i]
            + state.config.orientation[i] * Vector3::new(sign * 0.5 * mech.length_m[i], 0.0, 0.0)
    };
    let mut points: Vec<Vector3<f64>> = (0..n).map(|i| end(i, -1.0)).collect();
    points.push(end(n - 1, 1.0));
    let (a, b, c) = (points[0], points[n / 2], points[n]);
    let centre = circumcentre_xz(a, b, c);
    for p in &points {
        let r = ((p.x - centre.0).powi(2) + (p.z - centre.1).powi(2)).sqrt();
        // The discrete rest bend Σ asin(κ0 ℓ/2) puts the segment ends exactly on the
        // circle; what remains is the Newton tolerance 1e-13 and rounding.
        assert!(
            (r * kappa - 1.0).abs() < 1e-6,
            "point at radius {r}, 1/κ0 = {}",
            1.0 / kappa
        );
        assert!(p.y.abs() < 1e-12);
    }
    // The contracted length: ℓ = ds·e^{ε̄0}.
    assert!((mech.length_m[0] - 0.02 / n as f64 * (-0.03f64).exp()).abs() < 1e-15);
}

fn circumcentre_xz(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> (f64, f64) {
    let d = 2.0 * (a.x * (b.z - c.z) + b.x * (c.z - a.z) + c.x * (a.z - b.z));
    let (a2, b2, c2) = (
        a.x * a.x + a.z * a.z,
        b.x * b.x + b.z * b.z,
        c.x * c.x + c.z * c.z,
    );
    (
        (a2 * (b.z - c.z) + b2 * (c.z - a.z) + c2 * (a.z - b.z)) / d,
        (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d,
    )
}

/// Thesis fig. 4.2B: with the nanowires along the walking legs, the lit cross bends its
/// legs less than its arms, so the legs span wider (equal limb lengths here, as in
/// `walker_shape_lit.yaml`). The wires resist the light's contraction along them (U_aniso,
/// eq. 4.2, in the swelling energy of §4.4).
#[test]
fn nanowires_along_the_legs_make_them_span_wider_than_the_arms() {
    // Field off and 150 s (5 τ_sw) of pre-exposure: the shape of the light alone.
    let scene = common::shipped_scene(
        "walker_shape_lit",
        &[
            ("kind: constant\n  vector_t: [0.0145, 0, 0]", "kind: off"),
            ("lights:", "initial: {pre_exposure_s: 150}\nlights:"),
        ],
    );
    let mut sim = Simulation::from_scene(&scene).unwrap();
    sim.run_until(0.05, |_| {}).unwrap();
    let o = sim.observe();
    let curvature = |name: &str| {
        o.limbs
            .iter()
            .find(|l| l.name == name)
            .unwrap()
            .bend_curvature_per_m
    };
    let (leg, arm) = (curvature("leg_front"), curvature("arm_left"));
    let arm_span = o.arm_span_m.unwrap();
    println!(
        "κ leg {leg:.1} 1/m, arm {arm:.1} 1/m; span legs {:.3} mm, arms {:.3} mm",
        1e3 * o.leg_span_m,
        1e3 * arm_span
    );
    // Small-strain split of the contraction at γ = 1: along the wires 3/7, across 9/7 of
    // the volumetric strain, so the arms curl about 3× as much; a model without the wire
    // term would curl both alike (ratio 1 up to the limbs' own light).
    assert!(arm > 2.0 * leg && leg > 0.0, "leg {leg}, arm {arm}");
    assert!(o.leg_span_m > arm_span);
}

/// The calibration of the SP2 gel (`Material::sp2`, its quantum yield): thesis fig. 4.4
/// B–C show the SP2 cross bend and then flatten under constant 23.5 mW/cm² within the
/// figure's 900 s, where the SP1 cross holds its bend. Here the cross of the transient
/// walker alone, level: no gravity, floor, water or field, lit from below as in its
/// scene, at 50 ms steps (the free cross only follows its rest shape).
#[test]
fn the_sp2_cross_lit_level_bends_then_flattens_within_900_s() {
    let mut scene = common::shipped_scene("walker_sp2_transient", &[]);
    scene.field = FieldSpec::default();
    scene.environment = Environment {
        gravity_m_per_s2: [0.0; 3],
        ..Environment::default()
    };
    scene.solver.dt_s = 0.05;
    let mut sim = Simulation::from_scene(&scene).unwrap();
    let mut peaks = common::limb_bends(&sim);
    sim.run_until(900.0, |sim| {
        common::track_peak_bends(&mut peaks, sim);
    })
    .unwrap();
    let names: Vec<String> = sim.observe().limbs.iter().map(|l| l.name.clone()).collect();
    for ((name, peak), end) in names.iter().zip(&peaks).zip(common::limb_bends(&sim)) {
        println!("{name}: bend peaks at {peak:.0} 1/m, {end:.1} 1/m at 900 s");
        // Bent at least as much as the legs the lit SP1 walker walks on (≈ 85 1/m).
        assert!(*peak > 85.0, "{name} bends only to {peak} 1/m");
        // Flat at 900 s, read from the figure's snapshots as a tenth of the peak bend.
        // Once the sheet has bleached through, the bend relaxes at τ_sw = 300 s, so a
        // peak at t_p leaves at least e^{−(900 s − t_p)/τ_sw}: 8 % for a peak at 150 s.
        assert!(
            end < 0.1 * peak,
            "{name}: {end} 1/m at 900 s, peak {peak} 1/m"
        );
    }
}
