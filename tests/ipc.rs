//! `gelsim serve` and `gelsim::ipc::Client` against in-process `LocalSim` stepping: same
//! observations bit for bit, snapshots that restore exactly, rejected commands, and the
//! failure behaviour (a killed client, a second server, a killed server's stale resources).
//! Every test serves under its own prefix (pid + test name), so they run in parallel.

#[path = "common/lockstep.rs"]
mod lockstep;
#[path = "common/process.rs"]
mod process;

use gelsim::ipc::{Client, IpcError};
use gelsim::sim::lockstep::{Advance, Lockstep};
use gelsim::sim::observation::Observation;
use lockstep::{bits, light, local, scene_path, script, snapshot_script};
use std::io::{BufRead, BufReader, Read};
use std::path::Path;
use std::process::{Child, Command as Process, ExitStatus, Stdio};
use std::time::{Duration, Instant};

const CONNECT: Duration = Duration::from_secs(120);
const CHILD_PREFIX_ENV: &str = "GELSIM_IPC_TEST_CHILD_PREFIX";

fn prefix(test: &str) -> String {
    format!("gelsim-test-{}-{test}", std::process::id())
}

/// A `gelsim serve` child, stopped with SIGTERM (clean shutdown) when dropped.
struct Served {
    child: Option<Child>,
}

fn spawn_serve(scene: &Path, prefix: &str, options: &[&str]) -> Child {
    Process::new(env!("CARGO_BIN_EXE_gelsim"))
        .arg("serve")
        .arg(scene)
        .args(["--prefix", prefix, "--namespace", "robot"])
        .args(options)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

impl Served {
    fn start(scene: &str, prefix: &str) -> Self {
        Self::with_options(scene, prefix, &[])
    }

    fn with_options(scene: &str, prefix: &str, options: &[&str]) -> Self {
        Served {
            child: Some(spawn_serve(&scene_path(scene), prefix, options)),
        }
    }

    /// SIGKILL: the server leaves its shared-memory resources behind.
    fn kill(mut self) {
        let mut child = self.child.take().unwrap();
        child.kill().unwrap();
        child.wait().unwrap();
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        if let Some(child) = &mut self.child {
            process::terminate(child);
        }
    }
}

fn connect(prefix: &str) -> Client {
    Client::connect(prefix, "robot", CONNECT).unwrap()
}

#[test]
fn lockstep_over_iceoryx2_gives_the_in_process_observations_bit_for_bit() {
    let prefix = prefix("lockstep");
    let _server = Served::start("strip_lit.yaml", &prefix);
    let mut client = connect(&prefix);
    let over_ipc = script(&mut client);
    let in_process = script(&mut local("strip_lit.yaml"));
    assert_eq!(over_ipc, in_process);
    // The script moved the strip: the comparison is not between two initial states.
    assert_ne!(over_ipc[0], over_ipc[4]);
}

#[test]
fn lockstep_matches_in_process_on_a_floor_in_water() {
    let prefix = prefix("walker");
    let _server = Served::start("walker_floor_lit.yaml", &prefix);
    let mut client = connect(&prefix);
    let mut local = local("walker_floor_lit.yaml");
    let over_ipc = client.step(&[], Advance::Duration(0.1)).unwrap();
    let in_process = local.step(&[], Advance::Duration(0.1)).unwrap();
    assert_eq!(bits(&over_ipc), bits(&in_process));
    assert!(over_ipc.arm_span_m.is_some() && over_ipc.limbs.len() == 4);
}

#[test]
fn a_rollout_from_a_restored_snapshot_is_bit_identical() {
    let prefix = prefix("snapshot");
    let _server = Served::start("strip_lit.yaml", &prefix);
    let mut client = connect(&prefix);
    let (at_snapshot, restored, first, second) = snapshot_script(&mut client);
    assert_eq!(restored, at_snapshot);
    assert_eq!(second, first);
    assert_ne!(first, at_snapshot);
    assert_eq!(
        (at_snapshot, restored, first, second),
        snapshot_script(&mut local("strip_lit.yaml"))
    );
}

#[test]
fn the_server_keeps_the_newest_snapshots_and_says_so_for_older_ones() {
    let prefix = prefix("evict");
    let _server = Served::with_options("strip_lit.yaml", &prefix, &["--max-snapshots", "1"]);
    let mut client = connect(&prefix);
    let old = client.snapshot().unwrap();
    let new = client.snapshot().unwrap();
    assert_ne!(old.handle(), new.handle());
    let e = client.restore(&old).unwrap_err();
    assert!(matches!(e, IpcError::Failed(_)), "{e:?}");
    let text = e.to_string();
    assert!(
        text.contains("unknown") && text.contains("newest 1"),
        "{text}"
    );
    client.restore(&new).unwrap();
}

#[test]
fn a_bad_command_is_rejected_with_the_reason_counted_and_the_server_goes_on() {
    let prefix = prefix("reject");
    let _server = Served::start("strip_lit.yaml", &prefix);
    let mut client = connect(&prefix);
    let mut local = local("strip_lit.yaml");
    let commands = [light(1000.0), light(-5.0)];
    let over_ipc = client.step(&commands, Advance::Steps(4)).unwrap_err();
    let in_process = local.step(&commands, Advance::Steps(4)).unwrap_err();
    let IpcError::Rejected { index, reason } = &over_ipc else {
        panic!("expected a rejection, got {over_ipc:?}");
    };
    assert_eq!(*index, 1);
    assert!(reason.contains("light.intensity_w_per_m2 = -5"), "{reason}");
    assert_eq!(over_ipc.to_string(), in_process.to_string());
    // The first command was applied, no step taken; the server goes on and counts.
    let next = client.step(&[], Advance::Steps(4)).unwrap();
    assert_eq!(
        bits(&next),
        bits(&local.step(&[], Advance::Steps(4)).unwrap())
    );
    assert_eq!(client.server_rejections(), 1);
}

#[test]
fn the_state_stream_carries_the_observation_of_every_call() {
    let prefix = prefix("state");
    let _server = Served::start("strip_lit.yaml", &prefix);
    let mut client = connect(&prefix);
    let stream = client.subscribe_state().unwrap();
    let a = client.step(&[light(800.0)], Advance::Steps(2)).unwrap();
    let b = client.reset().unwrap();
    let received: Vec<Observation> = std::iter::from_fn(|| stream.try_next().unwrap()).collect();
    assert_eq!(received, vec![a, b]);
}

#[test]
fn connecting_without_a_server_fails_with_the_names() {
    let e = Client::connect(&prefix("nobody"), "robot", Duration::from_millis(200)).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, IpcError::NoServer { .. }), "{e:?}");
    assert!(
        text.contains(&format!("{}/robot", prefix("nobody"))),
        "{text}"
    );
}

/// Run by `a_client_killed_mid_request_leaves_the_server_serving` in a child process:
/// connects, says so, and asks for a long step (the parent kills it meanwhile).
#[test]
#[ignore = "a child process of another test"]
fn child_client_asks_for_a_long_step() {
    let prefix = std::env::var(CHILD_PREFIX_ENV).expect("run by the parent test");
    let mut client = connect(&prefix);
    println!("stepping");
    client.step(&[], Advance::Steps(LONG_STEPS)).unwrap();
}

const LONG_STEPS: u32 = 3000;

#[test]
fn a_client_killed_mid_request_leaves_the_server_serving() {
    let prefix = prefix("killed-client");
    let _server = Served::start("strip_lit.yaml", &prefix);
    let mut child = Process::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "child_client_asks_for_a_long_step",
            "--ignored",
            "--nocapture",
        ])
        .env(CHILD_PREFIX_ENV, &prefix)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let stdout = BufReader::new(child.stdout.take().unwrap());
    let said = stdout
        .lines()
        .map_while(Result::ok)
        .any(|line| line == "stepping");
    assert!(said, "the child client did not connect");
    std::thread::sleep(Duration::from_millis(300));
    child.kill().unwrap();
    child.wait().unwrap();
    // The server finishes the orphaned request, then answers a new client.
    let mut client = connect(&prefix);
    let after = client.step(&[], Advance::Steps(1)).unwrap();
    let mut local = local("strip_lit.yaml");
    local.step(&[], Advance::Steps(LONG_STEPS)).unwrap();
    assert_eq!(
        bits(&after),
        bits(&local.step(&[], Advance::Steps(1)).unwrap())
    );
}

#[test]
fn a_server_killed_mid_request_fails_the_call_instead_of_hanging() {
    let prefix = prefix("killed-mid-call");
    let server = Served::start("strip_lit.yaml", &prefix);
    let mut client = connect(&prefix);
    let pid = server.child.as_ref().unwrap().id();
    let killer = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(300));
        server.kill();
    });
    let start = Instant::now();
    // Far more steps than the server can take before the kill at 300 ms, in any build
    // (3000 strip steps take under 300 ms in release).
    let e = client
        .step(&[], Advance::Steps(100_000_000))
        .expect_err("the server was killed during the call");
    killer.join().unwrap();
    assert!(
        matches!(e, IpcError::ServerGone(_)),
        "{e:?} (server pid {pid})"
    );
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "{:?}",
        start.elapsed()
    );
    // A server on the same names removes the killed one's shared memory.
    drop(client);
    let _next = Served::start("strip_lit.yaml", &prefix);
    connect(&prefix).step(&[], Advance::Steps(1)).unwrap();
}

fn wait_with_output(mut child: Child, limit: Duration) -> (ExitStatus, String, String) {
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(start.elapsed() < limit, "gelsim serve did not exit");
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut out = String::new();
    let mut err = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (status, out, err)
}

#[test]
fn a_second_server_on_the_same_names_exits_with_a_clear_error() {
    let prefix = prefix("second-server");
    let _first = Served::start("strip_lit.yaml", &prefix);
    let mut client = connect(&prefix);
    let second = spawn_serve(&scene_path("strip_lit.yaml"), &prefix, &[]);
    let (status, _, stderr) = wait_with_output(second, CONNECT);
    assert_eq!(status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "another gelsim server is already serving {prefix}/robot"
        )),
        "{stderr}"
    );
    // The first server is undisturbed.
    client.step(&[], Advance::Steps(1)).unwrap();
}

#[test]
fn a_killed_servers_stale_resources_are_cleaned_up_at_the_next_start() {
    let prefix = prefix("killed-server");
    let first = Served::start("strip_lit.yaml", &prefix);
    connect(&prefix).step(&[], Advance::Steps(2)).unwrap();
    first.kill();
    let mut second = Served::start("strip_lit.yaml", &prefix);
    let stdout = BufReader::new(second.child.as_mut().unwrap().stdout.take().unwrap());
    let lines: Vec<String> = stdout
        .lines()
        .map_while(Result::ok)
        .take_while(|l| !l.starts_with("serving"))
        .collect();
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("removed the stale resources of")),
        "{lines:?}"
    );
    // A fresh server: it starts from the scene's initial state.
    let obs = connect(&prefix).step(&[], Advance::Steps(1)).unwrap();
    assert_eq!(
        bits(&obs),
        bits(
            &local("strip_lit.yaml")
                .step(&[], Advance::Steps(1))
                .unwrap()
        )
    );
}

#[test]
fn a_robot_too_large_for_the_wire_is_refused_at_start() {
    let text = std::fs::read_to_string(scene_path("strip_lit.yaml"))
        .unwrap()
        .replace("segments: 30", "segments: 300");
    let dir = std::env::temp_dir().join(prefix("too-large"));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("strip_300.yaml");
    std::fs::write(&scene, text).unwrap();
    let (status, _, stderr) =
        wait_with_output(spawn_serve(&scene, &prefix("too-large"), &[]), CONNECT);
    assert_eq!(status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("pieces = 300 entries: at most 256 fit the wire"),
        "{stderr}"
    );
}
