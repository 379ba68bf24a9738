//! The mechanical constants of a strip scene as gelsim builds them, as JSON on stdout,
//! so that a peer simulator (`benches/elastica_peer.py`) models the same rod.
//!
//! `cargo run --release --example strip_params -- launch_configs/cantilever_elastica.yaml`

use gelsim::scene::Scene;
use gelsim::sim::Simulation;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: strip_params SCENE.yaml")?;
    let scene = Scene::load(std::path::Path::new(&path))?;
    let sim = Simulation::from_scene(&scene)?;
    let s = &sim.body().segments[0];
    let length_m: f64 = sim.mechanics().length_m.iter().sum();
    let volume_m3 = s.width_m * s.thickness_m * s.length_m;
    let params = serde_json::json!({
        "length_m": length_m,
        "width_m": s.width_m,
        "thickness_m": s.thickness_m,
        "axial_modulus_pa": s.axial_modulus_pa,
        "shear_modulus_pa": s.shear_modulus_pa,
        "density_kg_per_m3": s.mass_kg / volume_m3,
        "magnetization_a_per_m": s.moment_body_am2.norm() / volume_m3,
        "field_t": sim.observe().field_t,
        "duration_s": scene.duration_s,
    });
    println!("{params}");
    Ok(())
}
