//! Order of accuracy in time of the two integrators (`solver.integrator`), measured on
//! the shipped magnetic cantilever swinging up from rest (β ≈ 5, no contact, no fluid):
//! halving dt must divide the error by about 2 for backward Euler and 4 for BDF2; and
//! BDF2 stays second order when the step length changes from step to step. Then the
//! time-step error of the shipped walker, whose landings cut steps short.

mod common;

use common::{Cantilever, shipped_scene};
use gelsim::bench::{Setting, measure};
use gelsim::model::integrator::{Dynamics, Loads, NewtonSettings, Scheme, Stepper};
use gelsim::model::material::Material;
use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use nalgebra::Vector3;

const CANTILEVER: &str = include_str!("../launch_configs/cantilever_elastica.yaml");

/// Sim time at which the tip is compared, s: mid-swing, where the motion is fastest.
const AT_S: f64 = 0.2;

/// Tip position (limb tip) at [`AT_S`] with `integrator` and step `dt_s`, m.
fn tip_at(integrator: &str, dt_s: f64) -> Vector3<f64> {
    let text = format!("{CANTILEVER}\nsolver:\n  dt_s: {dt_s}\n  integrator: {integrator}\n");
    let scene = Scene::from_yaml_str(&text).unwrap();
    let mut sim = Simulation::from_scene(&scene).unwrap();
    sim.run_until(AT_S, |_| {}).unwrap();
    Vector3::from(sim.observe().limbs[0].tip_m)
}

/// Observed orders log₂(e(2dt)/e(dt)) over dt = 4, 2, 1 ms against dt = 1/16 ms.
fn observed_orders(integrator: &str) -> [f64; 2] {
    let reference = tip_at(integrator, 6.25e-5);
    let error: Vec<f64> = [4e-3, 2e-3, 1e-3]
        .iter()
        .map(|dt| (tip_at(integrator, *dt) - reference).norm())
        .collect();
    let shown: Vec<String> = error.iter().map(|e| format!("{e:.3e}")).collect();
    println!("{integrator}: tip errors at dt 4, 2, 1 ms: {shown:?} m");
    [(error[0] / error[1]).log2(), (error[1] / error[2]).log2()]
}

#[test]
fn backward_euler_is_first_order() {
    let orders = observed_orders("backward_euler");
    println!("backward Euler observed orders {orders:.2?}");
    // Asymptotic order 1; at these steps (ω dt ≈ 0.1–0.4 for the first mode) the
    // pre-asymptotic terms move it by a few tenths at most.
    assert!(orders.iter().all(|p| (0.7..1.3).contains(p)), "{orders:?}");
}

#[test]
fn bdf2_is_second_order() {
    let orders = observed_orders("bdf2");
    println!("BDF2 observed orders {orders:.2?}");
    // Asymptotic order 2 (same pre-asymptotic allowance). Damping the joints from the
    // strain of the extrapolated pose q̃ instead of the extrapolated strain, which differ
    // by O(dt²), measured 1.49 and 1.34 here: the check catches that slip.
    assert!(orders.iter().all(|p| (1.7..2.3).contains(p)), "{orders:?}");
}

/// Tip of a 20-segment sp1 cantilever swinging up from rest under a perpendicular field
/// (β = 5, vacuum, no gravity, undamped) after 0.2 s, stepped in the repeated pattern
/// `pattern` × `dt_s` with BDF2, over L.
fn tip_with_steps(pattern: &[f64], dt_s: f64) -> Vector3<f64> {
    let mut c = Cantilever::new(20);
    c.stepper = Stepper::new(&c.body, Scheme::Bdf2);
    let loads = Loads {
        field_t: Vector3::new(0.0, 0.0, c.field_for_beta(5.0)),
        gravity_m_per_s2: Vector3::zeros(),
        fluid: None,
        contact: None,
    };
    let settings = NewtonSettings {
        tolerance: 1e-12,
        max_iterations: 100,
    };
    let mut t = 0.0;
    for fraction in pattern.iter().cycle() {
        if t >= AT_S - 1e-12 {
            break;
        }
        let dt = fraction * dt_s;
        let stats = c.stepper.step(
            &c.body,
            &c.mech,
            Material::sp1().damping_time_s,
            &mut c.state,
            &loads,
            dt,
            Dynamics::Inertial,
            &settings,
        );
        assert!(stats.converged);
        t += dt;
    }
    c.tip_over_length()
}

/// Variable-step BDF2 (the contact-event sub-steps dt/4, dt/4, dt/2 between steps of
/// dt: ratios ¼, 1, 2, 2) keeps second order. With the equal-step weights (1/3, 2dt/3)
/// on unequal steps the scheme is only first order, which this check would see.
#[test]
fn bdf2_with_varying_steps_is_second_order() {
    let pattern = [1.0, 0.25, 0.25, 0.5];
    // The pattern covers 2 dt: 0.2 s is a whole number of them at every dt below.
    let reference = tip_with_steps(&pattern, 2.5e-4 / 4.0);
    let error: Vec<f64> = [4e-3, 2e-3, 1e-3]
        .iter()
        .map(|dt| (tip_with_steps(&pattern, *dt) - reference).norm())
        .collect();
    let orders = [(error[0] / error[1]).log2(), (error[1] / error[2]).log2()];
    let shown: Vec<String> = error.iter().map(|e| format!("{e:.3e}")).collect();
    println!("varying steps: tip errors {shown:?} (over L), observed orders {orders:.2?}");
    // The same allowance as the equal-step check above.
    assert!(orders.iter().all(|p| (1.7..2.3).contains(p)), "{orders:?}");
}

/// The shipped lit walker's time-step error: its leg-span amplitude and mean velocity
/// over the second half of its 60 s (the work–precision bench's measures) at the
/// shipped 4 ms against 0.5 ms, both at the shipped 6 pieces per limb and 40 layers.
/// `solver.integrator: auto` takes each step on which the pressing contacts change (≈ 9
/// landings and lift-offs per second) as dt/4 of backward Euler, then dt/4 and dt/2 of
/// BDF2. The bound is the 2 % of issue 7's target, for the step's share of the error
/// alone. The mean speed does not converge smoothly in the step: against 0.3125 ms it
/// is 0.1, 0.7, 0.7, 1.7, 2.4 and 0.0 % off at 2.5, 3.5, 4, 4.5, 5 and 5.5 ms
/// (`gelsim bench --reference 0.0003125,6,40`), which gait cycle a landing falls in
/// moving with it; the shipped step left 5 ms for 4 ms when the film's shear moved it
/// past the bound. Plain `bdf2`, backward Euler over each whole landing step, was 6.6 %
/// and 3.4 % off at 5 ms (README, "Speed against error").
#[test]
fn shipped_walker_time_step_error_is_within_two_percent() {
    let scene = shipped_scene("walker_floor_lit", &[]);
    let at = |dt_s: f64| {
        let setting = Setting {
            dt_s,
            segments: 6,
            layers: 40,
        };
        measure(&scene, &setting, scene.duration_s, 0.01, &|_| {})
            .unwrap()
            .measures
    };
    let (shipped, fine) = (at(scene.solver.dt_s), at(scene.solver.dt_s / 8.0));
    let amplitude = shipped.leg_span_amplitude_m / fine.leg_span_amplitude_m - 1.0;
    let speed = shipped.mean_velocity_m_per_s[0] / fine.mean_velocity_m_per_s[0] - 1.0;
    println!(
        "walker at 4 ms against 0.5 ms: leg-span amplitude {:+.2} %, mean velocity {:+.2} %",
        100.0 * amplitude,
        100.0 * speed
    );
    assert!(amplitude.abs() <= 0.02 && speed.abs() <= 0.02);
}
