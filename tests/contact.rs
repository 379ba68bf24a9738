//! rapier-detected contact resolved inside the implicit step: resting, Coulomb sliding
//! and sticking on an incline, box obstacles.

mod common;

use gelsim::scene::Scene;
use gelsim::sim::Simulation;

const G: f64 = 9.80665;

/// A dark, field-free single-piece plate (10 × 5 × 0.5 mm, sp1 gel) in a scene with the
/// given environment block.
fn plate_scene(environment: &str, dt_s: f64) -> Simulation {
    strip_scene(environment, dt_s, 1)
}

/// The plate cut into `segments` pieces along its length.
fn strip_scene(environment: &str, dt_s: f64, segments: u32) -> Simulation {
    let text = format!(
        "name: plate\nduration_s: 1\n\
         robot: {{kind: strip, length_m: 0.01, width_m: 0.005, thickness_m: 0.0005, segments: {segments}}}\n\
         material: {{preset: sp1}}\n\
         environment: {environment}\n\
         solver: {{dt_s: {dt_s}}}\n"
    );
    Simulation::from_scene(&Scene::from_yaml_str(&text).unwrap()).unwrap()
}

/// BDF2 (`solver.integrator: bdf2`) runs while the plate falls, falls back to backward
/// Euler on the step after its corners start to press on the floor (its velocity jumps
/// there: BDF2's two-step history does not hold across it), and runs again once the
/// same corners keep pressing. (`auto` cuts that step into sub-steps, each detecting the
/// contacts anew, so `contacts()` would list the last sub-step's.)
#[test]
fn bdf2_falls_back_to_backward_euler_only_when_the_pressing_contacts_change() {
    let text = "name: drop\nduration_s: 1\n\
         robot: {kind: strip, length_m: 0.01, width_m: 0.005, thickness_m: 0.0005, \
         segments: 1, position_m: [0, 0, 0.0005]}\n\
         material: {preset: sp1}\nenvironment: {floor: {}}\n\
         solver: {dt_s: 0.001, integrator: bdf2}\n";
    let mut sim = Simulation::from_scene(&Scene::from_yaml_str(text).unwrap()).unwrap();
    // (sim time at the step start, pressing at the step start, second order); a step's
    // contacts are detected at its start and then listed by `contacts()`.
    let mut steps = Vec::new();
    while sim.time_s() < 0.5 {
        let t = sim.time_s();
        let second_order = sim.step().unwrap().second_order;
        let pressing = sim.contacts().iter().any(|c| c.lagged_normal_force_n > 0.0);
        steps.push((t, pressing, second_order));
    }
    // 0.5 mm of free fall takes sqrt(2h/g) ≈ 10 ms: BDF2 from the second step on.
    let landing = steps.iter().position(|s| s.1).expect("the plate lands");
    assert!(landing > 5, "lands at step {landing}");
    assert!(steps[1..landing].iter().all(|s| s.2), "BDF2 in free fall");
    assert!(!steps[landing].2, "backward Euler on the landing step");
    // Resting on its four corners over the last 0.25 s (the penalty mode, ω·dt ≈ 36,
    // has long decayed): BDF2 throughout.
    let resting = steps.iter().filter(|s| s.0 >= 0.25);
    assert!(resting.clone().all(|s| s.1 && s.2), "BDF2 while resting");
    eprintln!(
        "drop: lands at step {landing}, {} of {} steps backward Euler",
        steps.iter().filter(|s| !s.2).count(),
        steps.len()
    );
}

fn weight_n(sim: &Simulation) -> f64 {
    sim.body().mass_kg() * G
}

/// On a flat floor the plate settles on its four bottom corners, which share the face's
/// penalty stiffness k_A·A: it sinks W / (k_A·A).
#[test]
fn resting_plate_sinks_by_weight_over_stiffness() {
    let mut sim = plate_scene("{floor: {}}", 1e-3);
    assert!(sim.submodels().contact.active);
    sim.run_until(0.5, |_| {}).unwrap();
    assert_eq!(
        sim.contacts().len(),
        4,
        "a box on a plane touches at 4 corners"
    );
    let k_per_area = 6.4e8; // solver default contact_stiffness_n_per_m3
    let sink = weight_n(&sim) / (k_per_area * 0.01 * 0.005);
    let z = sim.observe().centroid_m[2];
    let expected = 0.25e-3 - sink;
    // BDF2, L-stable like backward Euler, has damped the normal mode (ω·dt ≈ 36) to
    // rounding after 500 steps; the Newton tolerance (1e-9 of the piece length) bounds
    // the rest.
    assert!(
        (z - expected).abs() < 1e-3 * sink,
        "z = {z}, expected {expected} (sink {sink})"
    );
    let obs = sim.observe();
    assert!(
        obs.orientation_xyzw[3] > 1.0 - 1e-12,
        "the plate stays level"
    );
}

/// The floor's stiffness per face area does not depend on how finely the sheet is cut:
/// the plate in 1, 2, 4 and 8 pieces (4 corners each, each corner ≥ k_A·A/4 with the
/// per-point floor of 100 N/m below that down to 0.16 mm² pieces) sinks W / (k_A·A).
#[test]
fn a_flat_sheet_sinks_as_far_however_finely_it_is_cut() {
    let k_per_area = 6.4e8; // solver default contact_stiffness_n_per_m3
    for segments in [1, 2, 4, 8] {
        let mut sim = strip_scene("{floor: {}}", 1e-3, segments);
        sim.run_until(0.5, |_| {}).unwrap();
        assert_eq!(sim.contacts().len(), 4 * segments as usize);
        let sink = weight_n(&sim) / (k_per_area * 0.01 * 0.005);
        let z = sim.observe().centroid_m[2];
        // As in the one-piece case: the normal mode has decayed, the Newton tolerance
        // bounds the rest.
        assert!(
            (z - (0.25e-3 - sink)).abs() < 1e-3 * sink,
            "{segments} pieces: z = {z}, sink {sink}"
        );
    }
}

/// Velocity along the slope, m/s (positive uphill), from the last step.
fn slope_speed(sim: &mut Simulation, incline_deg: f64) -> f64 {
    let before = sim.configuration().position_m[0];
    sim.step().unwrap();
    let after = sim.configuration().position_m[0];
    let a = incline_deg.to_radians();
    let uphill = nalgebra::Vector3::new(a.cos(), 0.0, a.sin());
    (after - before).dot(&uphill) / sim.dt_s()
}

/// Above the friction angle the plate slides with Coulomb's acceleration
/// g (sin a − μ cos a); backward Euler gives v = a·t exactly for a constant force.
#[test]
fn plate_slides_down_a_steep_incline_at_the_coulomb_rate() {
    let (incline, mu) = (9.0_f64, 0.1);
    let mut sim = plate_scene(
        &format!("{{floor: {{incline_deg: {incline}, friction: {mu}}}}}"),
        1e-3,
    );
    sim.run_until(0.3, |_| {}).unwrap();
    let v1 = slope_speed(&mut sim, incline);
    sim.run_until(0.6, |_| {}).unwrap();
    let v2 = slope_speed(&mut sim, incline);
    let a = incline.to_radians();
    let expected = -G * (a.sin() - mu * a.cos());
    let measured = (v2 - v1) / 0.3;
    // The lagged normal force equals the current one once the normal mode has settled
    // (≫ 1/ω); what remains is the Newton tolerance.
    assert!(
        (measured - expected).abs() < 1e-4 * expected.abs(),
        "acceleration {measured} m/s², Coulomb {expected}"
    );
}

/// Below the friction angle the plate sticks: it creeps at most at the regularisation
/// speed times |fₜ|/(μN) = tan a / μ.
#[test]
fn plate_sticks_on_an_incline_below_the_friction_angle() {
    let (incline, mu) = (9.0_f64, 2.0);
    let mut sim = plate_scene(
        &format!("{{floor: {{incline_deg: {incline}, friction: {mu}}}}}"),
        1e-3,
    );
    sim.run_until(0.5, |_| {}).unwrap();
    let v = slope_speed(&mut sim, incline);
    let slip = 1e-5; // solver default slip_speed_m_per_s
    let bound = slip * incline.to_radians().tan() / mu;
    assert!(v.abs() <= bound * 1.01, "creep {v} m/s, bound {bound}");
    assert!(v < 0.0, "any creep is downhill");
}

/// A box in the way stops a plate sliding on a frictionless floor: the plate does not
/// pass through it.
#[test]
fn box_obstacle_stops_a_sliding_plate() {
    // Floor tilted 9° down toward −x, box at x = −10 mm standing on it.
    let mut sim = plate_scene(
        "{floor: {incline_deg: 9, friction: 0}, obstacles: [{center_m: [-0.0125, 0, 0], \
         size_m: [0.005, 0.02, 0.02], yaw_deg: 0, friction: 0}]}",
        1e-3,
    );
    sim.run_until(1.0, |_| {}).unwrap();
    let x = sim.configuration().position_m[0].x;
    // The leading corner of the tilted plate (top edge of its end face) is the point
    // nearest the box face at x = −10 mm: L/2·cos a + h/2·sin a ahead of the centre.
    let a = 9.0_f64.to_radians();
    let corner = x - 0.005 * a.cos() - 0.00025 * a.sin();
    // It presses on the face with about m g sin a ≈ 1.2e-4 N, so the penalty lets it in
    // by ~1 µm (k = 100 N/m per point); 3 µm allows for the split between two corners.
    assert!(
        (corner + 0.010).abs() < 3e-6,
        "leading corner at {corner} m, box face at -0.010 m"
    );
    let v = slope_speed(&mut sim, 9.0);
    assert!(
        v.abs() < 1e-4,
        "the plate has come to rest against the box: {v} m/s"
    );
}

/// Without a floor or obstacle no collision detection runs at all.
#[test]
fn no_solids_means_no_contact_model() {
    let sim = plate_scene("{gravity_m_per_s2: [0, 0, 0]}", 1e-3);
    assert!(!sim.submodels().contact.active);
    assert!(!sim.submodels().self_contact.active);
    assert!(sim.contacts().is_empty());
}

/// Newton converges on every step of the shipped lit walker's minute, though its arm tips
/// keep crossing the narrow stick zone of their regularised friction (the Huber kink, ε =
/// v_slip·dt = 50 nm) as it rocks. Halving the line search's step there left Newton
/// zigzagging across the kink: one step (t = 29.105 s) used all 50 iterations and ended
/// 3e-4 piece lengths from its solution, and 814 took 9 or more. The search now brackets
/// the root of dΦ/dα, which puts the iterate in the zone; the bound is the solver's own
/// iteration limit (`solver.max_newton_iterations`), what "converged" means.
#[test]
fn newton_converges_on_every_step_of_the_rocking_walker() {
    let scene = common::shipped_scene("walker_floor_lit", &[]);
    let mut sim = Simulation::from_scene(&scene).unwrap();
    let (mut steps, mut most) = (0, 0);
    while sim.time_s() < scene.duration_s - 1e-9 {
        let stats = sim.step().unwrap();
        assert!(
            stats.converged,
            "step {steps} (t = {:.3} s): {} iterations, update {:.2e}",
            sim.time_s(),
            stats.iterations,
            stats.update_norm
        );
        steps += 1;
        most = most.max(stats.iterations);
    }
    eprintln!("{steps} steps, at most {most} Newton iterations");
}
