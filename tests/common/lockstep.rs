//! Lockstep scripts shared by the IPC tests (`gelsim serve`, `gelsim node --ipc`): the
//! same calls run over iceoryx2 and in process, compared bit for bit.
// Each test binary uses only some of these.
#![allow(dead_code)]

use gelsim::scene::{Command, Light, Scene};
use gelsim::sim::Simulation;
use gelsim::sim::lockstep::{Advance, LocalSim, Lockstep};
use gelsim::sim::observation::Observation;
use gelsim::sim::submodels::Drive;
use std::path::{Path, PathBuf};

/// `launch_configs/<name>`.
pub fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("launch_configs")
        .join(name)
}

/// The scene built as `gelsim serve` and `gelsim node` build it.
pub fn local(scene: &str) -> LocalSim {
    let scene = Scene::load(&scene_path(scene)).unwrap();
    LocalSim::new(Simulation::from_scene_for(&scene, Drive::Commanded).unwrap())
}

/// Debug text of an observation: equal strings ⇔ bit-identical f64s (shortest round-trip
/// formatting, and −0 and 0 differ).
pub fn bits(obs: &Observation) -> String {
    format!("{obs:?}")
}

/// The `top` light from above at `intensity_w_per_m2`.
pub fn light(intensity_w_per_m2: f64) -> Command {
    Command::Light(Light::new(
        "top",
        [0.0, 0.0, -1.0],
        intensity_w_per_m2,
        None,
    ))
}

/// A field command from its scene YAML.
pub fn field(yaml: &str) -> Command {
    Command::Field(serde_norway::from_str(yaml).unwrap())
}

/// A planner-like script: commands, steps, a duration, observe-only, reset.
pub fn script<L: Lockstep>(sim: &mut L) -> Vec<String> {
    let rotating = field("{kind: rotating, amplitude_t: 0.005, frequency_hz: 2, plane: zx}");
    let program = field(
        "{kind: program, repeat: true, steps: [{duration_s: 0.05, field: {kind: constant, \
         vector_t: [0, 0, 0.004]}}, {duration_s: 0.05, field: {kind: off}}]}",
    );
    let calls: Vec<(Vec<Command>, Advance)> = vec![
        (vec![light(2000.0)], Advance::Steps(5)),
        (vec![rotating], Advance::Duration(0.1)),
        (vec![], Advance::Steps(0)),
        (vec![light(500.0), program], Advance::Steps(12)),
    ];
    let mut out = Vec::new();
    for (commands, advance) in calls {
        out.push(bits(&sim.step(&commands, advance).unwrap()));
    }
    out.push(bits(&sim.reset().unwrap()));
    out.push(bits(&sim.step(&[], Advance::Steps(3)).unwrap()));
    out
}

/// Snapshot after 10 steps, go on, restore, go on again: both continuations and the
/// restored state are bit-identical, over IPC and in process alike.
pub fn snapshot_script<L: Lockstep>(sim: &mut L) -> (String, String, String, String) {
    let at_snapshot = bits(&sim.step(&[light(3000.0)], Advance::Steps(10)).unwrap());
    let snapshot = sim.snapshot().unwrap();
    let drive = field("{kind: oscillating, axis: [0, 0, 1], amplitude_t: 0.01, frequency_hz: 5}");
    let first = bits(
        &sim.step(std::slice::from_ref(&drive), Advance::Steps(25))
            .unwrap(),
    );
    sim.reset().unwrap();
    let restored = bits(&sim.restore(&snapshot).unwrap());
    let second = bits(&sim.step(&[drive], Advance::Steps(25)).unwrap());
    (at_snapshot, restored, first, second)
}
