//! `gelsim serve`: load a scene and serve it in lockstep over iceoryx2.

use crate::ipc::{Server, ServiceNames};
use crate::scene::SceneSource;
use crate::sim::Simulation;
use crate::sim::lockstep::LocalSim;
use crate::sim::submodels::Drive;
use std::error::Error;
use std::io::Write;

/// Serve `source`'s scene under `<prefix>/<namespace>` (default namespace: the scene
/// file stem) until SIGINT or SIGTERM.
pub fn serve(
    source: &SceneSource,
    prefix: &str,
    namespace: Option<&str>,
    max_snapshots: usize,
) -> Result<(), Box<dyn Error>> {
    let loaded = source.load()?;
    let sim = Simulation::from_scene_for(&loaded, Drive::Commanded)?;
    let namespace = match namespace {
        Some(ns) => ns.to_string(),
        None => source
            .path
            .file_stem()
            .map_or("robot".into(), |s| s.to_string_lossy().into_owned()),
    };
    let names = ServiceNames::new(prefix, &namespace)?;
    let pieces = sim.body().segments.len();
    // iceoryx2 logs its own view of every failure; the error below says what it means.
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Fatal);
    let mut server = Server::start(LocalSim::new(sim), names, max_snapshots)?;
    if server.cleaned_dead_nodes() > 0 {
        println!(
            "removed the stale resources of {} dead node(s)",
            server.cleaned_dead_nodes()
        );
    }
    println!(
        "serving \"{}\"{} ({pieces} pieces) on {}/{{step,reset,snapshot,restore,state}}",
        loaded.name,
        super::run::changed_by(source),
        server.names().root()
    );
    std::io::stdout().flush()?;
    server.run()?;
    println!("stopped");
    Ok(())
}
