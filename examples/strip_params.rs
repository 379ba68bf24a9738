//! The mechanical constants of a strip scene as gelsim builds them, as JSON on stdout,
//! so that a peer simulator (`benches/elastica_peer.py`, `benches/elastica_swimmer.py`)
//! models the same rod.
//!
//! `cargo run --release --example strip_params -- SCENE.yaml [KEY=VALUE ...]` (each
//! KEY=VALUE a change as `gelsim run --set` takes it)

use gelsim::model::fluid::PieceFluid;
use gelsim::scene::{Override, Robot, Scene};
use gelsim::sim::Simulation;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: strip_params SCENE.yaml [KEY=VALUE ...]")?;
    let changes = args
        .map(|a| a.parse::<Override>())
        .collect::<Result<Vec<_>, _>>()?;
    let scene = Scene::load_with(std::path::Path::new(&path), &changes)?;
    let Robot::Strip(strip) = &scene.robot else {
        return Err("strip_params takes a strip scene".into());
    };
    let sim = Simulation::from_scene(&scene)?;
    let s = &sim.body().segments[0];
    let length_m: f64 = sim.mechanics().length_m.iter().sum();
    let volume_m3 = s.width_m * s.thickness_m * s.length_m;
    // Every fluid coefficient is proportional to the piece length: a 1 m piece gives
    // them per metre.
    let per_metre = scene
        .environment
        .medium
        .resolve()
        .map(|medium| PieceFluid::plate(&medium, 1.0, s.width_m, s.thickness_m));
    let params = serde_json::json!({
        "length_m": length_m,
        "width_m": s.width_m,
        "thickness_m": s.thickness_m,
        "axial_modulus_pa": s.axial_modulus_pa,
        "shear_modulus_pa": s.shear_modulus_pa,
        "density_kg_per_m3": s.mass_kg / volume_m3,
        "magnetization_a_per_m": s.moment_body_am2.norm() / volume_m3,
        "magnetization": strip.magnetization,
        "field_t": sim.observe().field_t,
        "field": scene.field,
        "gravity_m_per_s2": scene.environment.gravity_m_per_s2,
        "fluid_per_metre": per_metre.map(|f| serde_json::json!({
            "linear_n_s_per_m2": f.drag.linear_n_s_per_m.as_slice(),
            "quadratic_n_s2_per_m3": f.drag.quadratic_n_s2_per_m2.as_slice(),
            "added_mass_kg_per_m": f.added_mass_kg.as_slice(),
        })),
        "duration_s": scene.duration_s,
    });
    println!("{params}");
    Ok(())
}
