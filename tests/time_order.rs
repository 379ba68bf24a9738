//! Order of accuracy in time of the two integrators (`solver.integrator`), measured on
//! the shipped magnetic cantilever swinging up from rest (β ≈ 5, no contact, no fluid):
//! halving dt must divide the error by about 2 for backward Euler and 4 for BDF2.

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
