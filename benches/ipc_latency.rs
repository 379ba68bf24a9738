//! Round-trip latency of one lockstep `step` call: over iceoryx2 (`gelsim::ipc::Client`
//! to `gelsim serve`, and to a `gelsim node --rate lockstep --ipc`, each in a child
//! process) against the same call on an in-process `LocalSim`.
//!
//! `cargo bench --bench ipc_latency` prints, for `Steps(0)` (apply nothing, observe: the
//! transport and the observation copy) and `Steps(1)` (one mechanics step), the median,
//! 90th percentile and mean over `ROUNDS` calls after `WARMUP` calls, in µs.

use gelsim::ipc::Client;
use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use gelsim::sim::lockstep::{Advance, LocalSim, Lockstep};
use gelsim::sim::submodels::Drive;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const SCENE: &str = "launch_configs/strip_lit.yaml";
const WARMUP: usize = 200;
const ROUNDS: usize = 2000;

/// Median, 90th percentile and mean of `rounds` timed calls of `call`, µs.
fn measure(mut call: impl FnMut()) -> (f64, f64, f64) {
    for _ in 0..WARMUP {
        call();
    }
    let mut us: Vec<f64> = (0..ROUNDS)
        .map(|_| {
            let start = Instant::now();
            call();
            start.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    us.sort_by(f64::total_cmp);
    let mean = us.iter().sum::<f64>() / us.len() as f64;
    (us[us.len() / 2], us[us.len() * 9 / 10], mean)
}

fn report(what: &str, (median, p90, mean): (f64, f64, f64)) {
    println!("{what:<60} median {median:>9.1} µs   p90 {p90:>9.1} µs   mean {mean:>9.1} µs");
}

/// Start `gelsim ARGS SCENE` serving `prefix/robot` and connect to it.
fn start(args: &[&str], scene: &Path, prefix: &str) -> (Child, Client) {
    let child = Command::new(env!("CARGO_BIN_EXE_gelsim"))
        .args(args)
        .arg(scene)
        .args(["--namespace", "robot"])
        .stdout(Stdio::null())
        .spawn()
        .expect("start gelsim");
    let client =
        Client::connect(prefix, "robot", Duration::from_secs(120)).expect("connect to gelsim");
    (child, client)
}

/// End a server started by [`start`] as Ctrl-C would.
fn stop(mut child: Child) {
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let _ = child.wait();
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = root.join(SCENE);
    let prefix = format!("gelsim-bench-{}", std::process::id());
    // A DDS domain of its own, so the node meets no other ROS 2 graph on this machine.
    let domain = (200 + std::process::id() % 30).to_string();
    let servers: [(&str, Vec<&str>); 2] = [
        ("gelsim serve", vec!["serve", "--prefix", &prefix]),
        (
            "gelsim node --rate lockstep",
            vec![
                "node",
                "--rate",
                "lockstep",
                "--ipc",
                "--ipc-prefix",
                &prefix,
                "--domain-id",
                &domain,
                "--no-record",
            ],
        ),
    ];
    let loaded = Scene::load(&scene).expect("scene");
    let mut local = LocalSim::new(Simulation::from_scene_for(&loaded, Drive::Commanded).unwrap());

    println!("{SCENE}, {ROUNDS} calls after {WARMUP} warm-up calls");
    for (label, advance) in [
        ("Steps(0)", Advance::Steps(0)),
        ("Steps(1)", Advance::Steps(1)),
    ] {
        report(
            &format!("in-process LocalSim::step {label}"),
            measure(|| {
                local.step(&[], advance).unwrap();
            }),
        );
    }
    for (name, args) in &servers {
        let (child, mut client) = start(args, &scene, &prefix);
        for (label, advance) in [
            ("Steps(0)", Advance::Steps(0)),
            ("Steps(1)", Advance::Steps(1)),
        ] {
            report(
                &format!("iceoryx2 Client::step {label} ({name})"),
                measure(|| {
                    client.step(&[], advance).unwrap();
                }),
            );
        }
        drop(client);
        stop(child);
    }
}
