//! `gelsim node --ipc`: the ROS 2 node serving `gelsim serve`'s iceoryx2 services. A
//! lockstep node (`--rate lockstep`) stepped by `gelsim::ipc::Client` against in-process
//! `LocalSim` stepping (bit for bit), seen from an independent DDS peer (PyPI `cyclonedds`,
//! tests/ros_peer/) and in its MCAP recording; a paced node refusing `step`; the errors
//! before anything runs. Each test serves under its own prefix (pid + test name) and runs
//! its node on a DDS domain of its own, so the tests run in parallel with the others.
#[path = "common/lockstep.rs"]
mod lockstep;
#[path = "common/process.rs"]
mod process;
#[path = "common/python_env.rs"]
mod python_env;

use gelsim::ipc::{Client, IpcError};
use gelsim::record::read::{RecordedMessage, Recording};
use gelsim::record::resim::resim;
use gelsim::ros::cdr::from_cdr;
use gelsim::ros::messages::{DiagnosticArray, DiagnosticStatus};
use gelsim::sim::lockstep::{Advance, Lockstep};
use gelsim::sim::observation::Observation;
use lockstep::{bits, field, local, scene_path, script, snapshot_script};
use process::{finish, scratch, terminate};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

const CYCLONEDDS: &str = "cyclonedds==11.0.1";
/// The node's first start in a cold debug build can be slow (DDS, scene, shared memory).
const CONNECT: Duration = Duration::from_secs(120);
const SCENE: &str = "strip_lit.yaml";
/// strip_lit.yaml's mechanics step, s: /clock (100 Hz of sim time) goes out every step.
const DT_S: f64 = 0.01;

fn prefix(test: &str) -> String {
    format!("gelsim-nodeipc-{}-{test}", std::process::id())
}

/// A DDS domain of this run (91–99: apart from tests/ros_node.rs's 1–90, the peer
/// self-test's 100–219 and tests/record.rs's 220–229, which share /tf, /clock and
/// /diagnostics); `slot` 0–2 keeps the tests of this file apart.
fn domain(slot: u32) -> u32 {
    91 + 3 * (std::process::id() % 3) + slot
}

/// A `gelsim node` child (stderr to `<dir>/node.stderr`), stopped with SIGTERM when
/// dropped.
struct Node {
    child: Option<Child>,
    stderr: PathBuf,
}

impl Node {
    fn start(dir: &Path, scenes: &[&str], domain: u32, args: &[&str]) -> Self {
        let stderr = dir.join("node.stderr");
        let child = process::gelsim()
            .arg("node")
            .args(scenes.iter().map(|s| scene_path(s)))
            .args(["--domain-id", &domain.to_string()])
            .args(args)
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&stderr).unwrap())
            .spawn()
            .unwrap();
        Node {
            child: Some(child),
            stderr,
        }
    }

    /// SIGTERM, then the exit status and what the node wrote on stderr.
    fn stop(mut self) -> (Option<std::process::ExitStatus>, String) {
        let status = terminate(self.child.as_mut().unwrap());
        self.child = None;
        (status, self.log())
    }

    fn log(&self) -> String {
        std::fs::read_to_string(&self.stderr).unwrap_or_default()
    }
}

impl Drop for Node {
    fn drop(&mut self) {
        if let Some(child) = &mut self.child {
            terminate(child);
        }
    }
}

/// `<prefix>/robot` served by a node in namespace /robot.
fn connect(prefix: &str) -> Client {
    Client::connect(prefix, "robot", CONNECT).unwrap()
}

fn lockstep_args(prefix: &str) -> Vec<String> {
    ["--namespace", "robot", "--rate", "lockstep", "--ipc"]
        .iter()
        .map(|s| s.to_string())
        .chain(["--ipc-prefix".to_string(), prefix.to_string()])
        .collect()
}

fn unix_s() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap()
        .as_secs_f64()
}

/// Over IPC as in process, through resets and restores; the recording keeps its log
/// time moving forward across them and marks each jump of the clock.
#[test]
fn a_lockstep_node_over_ipc_gives_the_in_process_observations_bit_for_bit() {
    let dir = scratch("nodeipc", "bits");
    let prefix = prefix("bits");
    let recording = dir.join("bits.mcap");
    let mut args = lockstep_args(&prefix);
    args.extend(["--record".into(), recording.display().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let node = Node::start(&dir, &[SCENE], domain(0), &args);
    let mut client = connect(&prefix);
    let mut local = local(SCENE);
    // Light and field commands, steps and a duration, observe-only, reset.
    let over_ipc = script(&mut client);
    assert_eq!(over_ipc, script(&mut local), "node log:\n{}", node.log());
    assert_ne!(over_ipc[0], over_ipc[4], "the script moved the strip");
    // Snapshot, a field drive, restore, the same drive again: over IPC as in process.
    let (at_snapshot, restored, first, second) = snapshot_script(&mut client);
    assert_eq!(restored, at_snapshot);
    assert_eq!(second, first);
    assert_eq!(
        (at_snapshot, restored, first, second),
        snapshot_script(&mut local)
    );
    let (status, log) = node.stop();
    assert!(status.is_some_and(|s| s.success()), "node log:\n{log}");
    let rec = Recording::read(&recording).unwrap();
    let jumps: Vec<_> = rec.metadata_named("gelsim_clock_jump").collect();
    // The script resets once, the snapshot script resets and restores
    // (tests/common/lockstep.rs).
    assert_eq!(jumps.len(), 3, "{jumps:?}");
    assert!(
        jumps
            .iter()
            .any(|j| j["to_s"].parse::<f64>().unwrap() < j["from_s"].parse::<f64>().unwrap()),
        "no jump back: {jumps:?}"
    );
    let log_times: Vec<u64> = rec.messages.iter().map(|m| m.log_time_ns).collect();
    assert!(
        log_times.windows(2).all(|w| w[0] <= w[1]),
        "log time goes back in file order"
    );
    // The stamps themselves are sim time: /clock goes back at a reset.
    let clock: Vec<f64> = on(&rec, "/clock")
        .map(|m| {
            let c: gelsim::ros::messages::Clock = gelsim::ros::cdr::from_cdr(&m.data).unwrap();
            c.clock.to_seconds()
        })
        .collect();
    assert!(clock.windows(2).any(|w| w[1] < w[0]), "{clock:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The messages of `topic` in `rec`, in file order.
fn on<'a>(rec: &'a Recording, topic: &'a str) -> impl Iterator<Item = &'a RecordedMessage> {
    rec.messages.iter().filter(move |m| m.topic == topic)
}

/// Every sample of `topic` in the peer's result.
fn samples<'a>(result: &'a Value, topic: &str) -> &'a [Value] {
    result["topics"][topic]["samples"].as_array().unwrap()
}

#[test]
fn a_dds_peer_sees_the_stepped_clock_and_pose_and_a_field_topic_command_applies_at_the_next_step() {
    let python = python_env::python_with(&[CYCLONEDDS]);
    let dir = scratch("nodeipc", "peer");
    let prefix = prefix("peer");
    let d = domain(1);
    let recording = dir.join("lockstep.mcap");
    let mut args = lockstep_args(&prefix);
    args.extend(["--record".into(), recording.display().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let node = Node::start(&dir, &[SCENE], d, &args);
    let mut client = connect(&prefix);
    let mut local = local(SCENE);
    let first = client.step(&[], Advance::Duration(0.2)).unwrap();
    assert_eq!(
        bits(&first),
        bits(&local.step(&[], Advance::Duration(0.2)).unwrap())
    );
    let stream = client.subscribe_state().unwrap();
    // The peer joins now, listens, and sends a constant 12 mT field along z on the ROS
    // topic until the node's subscription has matched for 200 ms.
    let out = dir.join("peer.json");
    let ready = dir.join("peer.ready");
    let peer = Command::new(&python)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ros_peer/peer.py"))
        .args(["--domain", &d.to_string(), "--ns", "/robot"])
        // Until the last stepped /clock (and half a second for the rest), however long
        // its start takes on a loaded machine.
        .args(["--seconds", "60", "--until-stamp", "0.5", "--ready-file"])
        .arg(&ready)
        .args([
            "--field",
            r#"{"field": {"kind": "CONSTANT", "offset_t": [0, 0, 0.012]}}"#,
        ])
        .args(["--publish-for", "6"])
        .arg("--out")
        .arg(&out)
        .spawn()
        .unwrap();
    // Nobody steps until the peer has sent its command (its start and discovery take
    // seconds), and 0.2 s more for the sample to arrive.
    let waiting = Instant::now();
    while !ready.exists() {
        assert!(
            waiting.elapsed() < CONNECT,
            "the peer never sent its command"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(200));
    let idle: Vec<Observation> = std::iter::from_fn(|| stream.try_next().unwrap()).collect();
    assert!(
        idle.iter().all(|o| o.time_s == first.time_s),
        "the node advanced while nobody stepped it: {:?}",
        idle.iter().map(|o| o.time_s).collect::<Vec<_>>()
    );
    let stepped_at_unix_s = unix_s();
    // The field that arrived on the ROS topic is applied at the next step, before the
    // call's own commands (none here): as if the call had carried it.
    let next = client.step(&[], Advance::Steps(1)).unwrap();
    let constant = field("{kind: constant, vector_t: [0, 0, 0.012]}");
    assert_eq!(first.field_t, [0.0; 3]);
    assert_eq!(next.field_t, [0.0, 0.0, 0.012]);
    assert_eq!(
        bits(&next),
        bits(&local.step(&[constant], Advance::Steps(1)).unwrap())
    );
    let last = client.step(&[], Advance::Duration(0.29)).unwrap();
    assert_eq!(
        bits(&last),
        bits(&local.step(&[], Advance::Duration(0.29)).unwrap())
    );
    assert!(
        finish(peer, "peer", Duration::from_secs(60)).success(),
        "peer failed"
    );
    let (status, log) = node.stop();
    assert!(status.is_some_and(|s| s.success()), "node log:\n{log}");
    let result: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    // /clock: one sample per stepped step after the peer joined, 0.21 … 0.50 s, none of
    // them sent before the stepping resumed (the node published nothing while idle).
    // Stamps are whole nanoseconds (builtin_interfaces/Time), hence 1 ns.
    let clock = samples(&result, "rt/clock");
    let started_unix_s = result["started_unix_s"].as_f64().unwrap();
    let stamps: Vec<f64> = clock
        .iter()
        .map(|s| s["stamp_s"].as_f64().unwrap())
        .collect();
    let expected: Vec<f64> = (21..=50).map(|k| k as f64 * DT_S).collect();
    assert_eq!(stamps.len(), expected.len(), "{stamps:?}");
    for (got, want) in stamps.iter().zip(&expected) {
        assert!((got - want).abs() <= 1e-9, "clock {got} s, want {want} s");
    }
    assert!((stamps.last().unwrap() - last.time_s).abs() <= 1e-9);
    for s in clock {
        // The peer notes a sample within its 10 ms poll after it arrives; 20 ms covers
        // the two processes reading the system clock at different instants.
        let received_unix_s = started_unix_s + s["t_recv_s"].as_f64().unwrap();
        assert!(
            received_unix_s >= stepped_at_unix_s - 0.02,
            "a /clock sample came {} s before the stepping resumed",
            stepped_at_unix_s - received_unix_s
        );
    }
    // pose (50 Hz of sim time) at the last step is the IPC observation's centroid (CDR
    // and JSON carry the f64 exactly; 1e-12 m allows for the JSON parser's last digit).
    let pose = samples(&result, "rt/robot/pose").last().unwrap();
    assert!((pose["stamp_s"].as_f64().unwrap() - last.time_s).abs() <= 1e-9);
    let position = &pose["data"]["pose"]["position"];
    for (axis, want) in ["x", "y", "z"].iter().zip(last.centroid_m) {
        let got = position[*axis].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-12,
            "pose {axis} {got} m, IPC {want} m"
        );
    }
    // The recording holds the stepped messages: /clock at every step from 0 to 0.5 s
    // (log times in whole ns), the field command as received with its outcome; and it
    // re-simulates bit for bit (its only command came on a ROS topic).
    let rec = Recording::read(&recording).unwrap();
    let clock_ns: Vec<u64> = on(&rec, "/clock").map(|m| m.log_time_ns).collect();
    assert_eq!(clock_ns.len(), 51, "{clock_ns:?}");
    for (k, ns) in clock_ns.iter().enumerate() {
        let want_ns = k as f64 * DT_S * 1e9;
        assert!((*ns as f64 - want_ns).abs() <= 1.0, "/clock at {ns} ns");
    }
    let fields: Vec<u64> = on(&rec, "/robot/field").map(|m| m.log_time_ns).collect();
    assert!(!fields.is_empty(), "no field command recorded");
    assert!(
        fields.iter().all(|ns| (*ns as f64 - 0.2e9).abs() <= 1.0),
        "field commands recorded at {fields:?} ns, taken at the step from 0.2 s"
    );
    let poses = on(&rec, "/robot/pose").count();
    // 0, 0.02, …, 0.5 s.
    assert_eq!(poses, 26);
    let report = resim(&rec, None).unwrap();
    assert!(report.reproduced(), "{:?}", report.mismatch);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_paced_node_refuses_step_but_serves_snapshot_and_state_and_counts_the_refusals() {
    let dir = scratch("nodeipc", "paced");
    let prefix = prefix("paced");
    let recording = dir.join("paced.mcap");
    let record = recording.display().to_string();
    let node = Node::start(
        &dir,
        &[SCENE],
        domain(2),
        &[
            "--namespace",
            "robot",
            "--rate",
            "1",
            "--ipc",
            "--ipc-prefix",
            &prefix,
            "--record",
            &record,
        ],
    );
    let mut client = connect(&prefix);
    let stream = client.subscribe_state().unwrap();
    let refused = |e: IpcError, call: &str| {
        let IpcError::Failed(message) = &e else {
            panic!("{call}: expected a failure reply, got {e:?}");
        };
        assert!(
            message.starts_with(&format!(
                "{call} refused: this gelsim node is paced (--rate 1)"
            )) && message.contains("start it with --rate lockstep"),
            "{message}"
        );
    };
    refused(client.step(&[], Advance::Steps(1)).unwrap_err(), "step");
    refused(client.reset().unwrap_err(), "reset");
    let snapshot = client.snapshot().unwrap();
    refused(client.restore(&snapshot).unwrap_err(), "restore");
    assert_eq!(client.server_rejections(), 3);
    // The node goes on at real time: the state stream (50 Hz of sim time) keeps coming.
    // Over 1.5 s of wall time at least 0.3 s of sim time must pass (a loaded machine
    // may lag real time, but this strip costs ~2 % of a core at rate 1).
    let from = Instant::now();
    let mut seen: Vec<f64> = Vec::new();
    while from.elapsed() < Duration::from_millis(1500) {
        while let Some(o) = stream.try_next().unwrap() {
            seen.push(o.time_s);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert!(
        seen.last().unwrap() - seen.first().unwrap() >= 0.3,
        "{seen:?}"
    );
    let (status, log) = node.stop();
    assert!(status.is_some_and(|s| s.success()), "node log:\n{log}");
    assert!(
        log.contains("warning: /robot/ipc step: step refused"),
        "{log}"
    );
    // /diagnostics (1 Hz of wall time; the node ran > 1.5 s after the refusals) counts the
    // three refusals like rejected commands, and said WARN when they happened.
    let rec = Recording::read(&recording).unwrap();
    let statuses: Vec<DiagnosticStatus> = on(&rec, "/diagnostics")
        .flat_map(|m| from_cdr::<DiagnosticArray>(&m.data).unwrap().status)
        .filter(|s| s.hardware_id == "/robot")
        .collect();
    let value = |s: &DiagnosticStatus, key: &str| {
        s.values
            .iter()
            .find(|kv| kv.key == key)
            .unwrap()
            .value
            .clone()
    };
    let last = statuses.last().unwrap();
    assert_eq!(value(last, "rejected_commands"), "3");
    assert!(
        value(last, "last_rejection").starts_with("ipc restore: restore refused"),
        "{}",
        value(last, "last_rejection")
    );
    assert!(statuses.iter().any(|s| s.level == DiagnosticStatus::WARN));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Run `gelsim node` with `args` to its end; its exit code and stderr.
fn node_fails(args: &[&str]) -> (Option<i32>, String) {
    let out = process::gelsim().arg("node").args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn lockstep_needs_ipc_and_one_robot_and_a_second_node_on_the_same_names_is_refused() {
    let (code, err) = node_fails(&["launch_configs/strip_lit.yaml", "--rate", "lockstep"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("error: --rate lockstep needs --ipc"), "{err}");
    let (code, err) = node_fails(&[
        "launch_configs/strip_lit.yaml",
        "launch_configs/walker_floor_lit.yaml",
        "--rate",
        "lockstep",
        "--ipc",
        "--ipc-prefix",
        &prefix("two"),
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("error: --rate lockstep runs one robot, 2 scenes given"),
        "{err}"
    );
    // A second node (paced or not) on the names of a lockstep node stops before it runs.
    let dir = scratch("nodeipc", "second");
    let prefix = prefix("second");
    let args = lockstep_args(&prefix);
    let mut args: Vec<&str> = args.iter().map(String::as_str).collect();
    args.push("--no-record");
    let first = Node::start(&dir, &[SCENE], domain(0), &args);
    let mut client = connect(&prefix);
    let d = domain(0).to_string();
    let (code, err) = node_fails(&[
        "launch_configs/strip_lit.yaml",
        "--namespace",
        "robot",
        "--ipc",
        "--ipc-prefix",
        &prefix,
        "--domain-id",
        &d,
        "--no-record",
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains(&format!(
            "error: another gelsim server is already serving {prefix}/robot"
        )),
        "{err}"
    );
    // The first node is undisturbed, and it did not advance meanwhile.
    let obs = client.step(&[], Advance::Steps(0)).unwrap();
    assert_eq!(obs.time_s, 0.0);
    drop(first);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A lockstep node answers a client's back-to-back calls without sleeping between them,
/// but still looks at its `--duration` before each: stepped one mechanics step a call as
/// fast as the client can, it stops at the duration's step exactly, and the call after
/// that fails because the node is gone, not with a later time.
#[test]
fn a_lockstep_node_stops_at_its_duration_under_back_to_back_calls() {
    let dir = scratch("nodeipc", "duration");
    let prefix = prefix("duration");
    let args = lockstep_args(&prefix);
    let mut args: Vec<&str> = args.iter().map(String::as_str).collect();
    args.extend(["--no-record", "--duration", "0.3"]);
    let mut node = Node::start(&dir, &[SCENE], domain(0), &args);
    let mut client = connect(&prefix);
    let mut times = Vec::new();
    let ended = loop {
        match client.step(&[], Advance::Steps(1)) {
            Ok(obs) => times.push(obs.time_s),
            Err(e) => break e,
        }
        assert!(
            times.len() <= 100,
            "the node stepped past its duration: {times:?}"
        );
    };
    assert!(matches!(ended, IpcError::ServerGone(_)), "{ended}");
    // 0.3 s at the scene's DT_S: 30 calls, the last ending at 0.3 s (to the rounding of
    // the summed steps).
    let calls = (0.3 / DT_S).round() as usize;
    assert_eq!(times.len(), calls, "{times:?}");
    assert!((times[calls - 1] - 0.3).abs() < 1e-9, "{times:?}");
    let status = finish(node.child.take().unwrap(), "the lockstep node", CONNECT);
    assert!(status.success(), "{}", node.log());
    assert!(
        node.log().contains("stopped at t = 0.300 s"),
        "{}",
        node.log()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A lockstep node waiting for its first call still reports on /diagnostics once per wall
/// second, as ROS 2 monitors expect of a live node (they mark a silent one stale); its
/// sim time stays 0, so every report is stamped 0.
#[test]
fn a_waiting_lockstep_node_reports_diagnostics_every_wall_second() {
    let dir = scratch("nodeipc", "idle");
    let prefix = prefix("idle");
    let recording = dir.join("idle.mcap");
    let mut args = lockstep_args(&prefix);
    args.extend(["--record".into(), recording.display().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let node = Node::start(&dir, &[SCENE], domain(0), &args);
    // The node is up once its IPC services are (then it waits for calls).
    drop(connect(&prefix));
    let connected = Instant::now();
    std::thread::sleep(Duration::from_millis(3500));
    let waited_s = connected.elapsed().as_secs_f64();
    let (status, log) = node.stop();
    assert!(status.is_some_and(|s| s.success()), "node log:\n{log}");
    let rec = Recording::read(&recording).unwrap();
    let stamps: Vec<f64> = on(&rec, "/diagnostics")
        .map(|m| {
            let d = from_cdr::<DiagnosticArray>(&m.data).unwrap();
            f64::from(d.header.stamp.sec) + 1e-9 * f64::from(d.header.stamp.nanosec)
        })
        .collect();
    // One report at start, then one per wall second of the wait: at least the whole
    // seconds waited (the node may have started up to a second before the connection).
    assert!(
        stamps.len() >= waited_s.floor() as usize,
        "{} reports in {waited_s:.1} s of waiting",
        stamps.len()
    );
    assert!(stamps.iter().all(|&t| t == 0.0), "{stamps:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A peer's commands for `/order`, sent until the node's subscription has matched for
/// 200 ms (`--ready-file` then appears); it keeps listening for a minute (it is killed
/// when done).
fn command_peer(
    python: &Path,
    dir: &Path,
    d: u32,
    tag: &str,
    command: &[&str],
) -> (Child, PathBuf) {
    let ready = dir.join(format!("{tag}.ready"));
    let peer = Command::new(python)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ros_peer/peer.py"))
        .args([
            "--domain",
            &d.to_string(),
            "--ns",
            "/order",
            "--seconds",
            "60",
        ])
        .args(command)
        .args(["--publish-for", "6", "--ready-file"])
        .arg(&ready)
        .arg("--out")
        .arg(dir.join(format!("{tag}.json")))
        .spawn()
        .unwrap();
    (peer, ready)
}

fn wait_for(file: &Path) {
    let waiting = Instant::now();
    while !file.exists() {
        assert!(waiting.elapsed() < CONNECT, "no {}", file.display());
        std::thread::sleep(Duration::from_millis(50));
    }
    // And 0.2 s more for the last sample to arrive.
    std::thread::sleep(Duration::from_millis(200));
}

/// Commands that arrived on different topics while nobody stepped are applied in the
/// order they arrived: a raw field (sensor_msgs/MagneticField) and then a field command
/// leave the field command acting. (Taken topic by topic, the raw field, whose topic
/// comes last, would have won.)
#[test]
fn commands_on_different_topics_apply_in_the_order_they_arrived() {
    let python = python_env::python_with(&[CYCLONEDDS]);
    let dir = scratch("nodeipc", "order");
    let prefix = prefix("order");
    let d = domain(2);
    let args = [
        "--namespace",
        "order",
        "--rate",
        "lockstep",
        "--ipc",
        "--ipc-prefix",
        &prefix,
        "--no-record",
    ];
    let node = Node::start(&dir, &[SCENE], d, &args);
    let mut client = Client::connect(&prefix, "order", CONNECT).unwrap();
    let (raw, raw_ready) = command_peer(&python, &dir, d, "raw", &["--magnetic-field", "0,0,0.01"]);
    wait_for(&raw_ready);
    let program = r#"{"field": {"kind": "CONSTANT", "offset_t": [0.012, 0, 0]}}"#;
    let (later, later_ready) = command_peer(&python, &dir, d, "later", &["--field", program]);
    wait_for(&later_ready);
    let next = client.step(&[], Advance::Steps(1)).unwrap();
    assert_eq!(next.field_t, [0.012, 0.0, 0.0], "the later command acts");
    for mut peer in [raw, later] {
        let _ = peer.kill();
        let _ = peer.wait();
    }
    let (status, log) = node.stop();
    assert!(status.is_some_and(|s| s.success()), "node log:\n{log}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A lockstep robot whose step diverges fails that call and the node serves on (its idle
/// /diagnostics reads no observation, so a state left non-finite cannot stop it either),
/// until a reset. (A shear modulus of 1e308 Pa overflows the first step's Newton residual:
/// tests/divergence_guard.rs; the state itself stays finite here.)
#[test]
fn a_diverged_lockstep_robot_fails_its_call_and_the_node_serves_on() {
    let dir = scratch("nodeipc", "diverged");
    let prefix = prefix("diverged");
    let mut args = lockstep_args(&prefix);
    args.extend(["--no-record", "--set", "material.shear_modulus_pa=1e308"].map(String::from));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let node = Node::start(&dir, &[SCENE], domain(0), &args);
    let mut client = connect(&prefix);
    let err = client.step(&[], Advance::Steps(1)).unwrap_err();
    assert!(err.to_string().contains("diverged at step 1"), "{err}");
    // Two wall seconds idle, /diagnostics due twice, then another failing call.
    std::thread::sleep(Duration::from_millis(2200));
    let again = client.step(&[], Advance::Steps(1)).unwrap_err();
    assert!(again.to_string().contains("diverged"), "{again}");
    let reset = client.reset().unwrap();
    assert_eq!(reset.time_s, 0.0);
    let (status, log) = node.stop();
    assert!(status.is_some_and(|s| s.success()), "node log:\n{log}");
    std::fs::remove_dir_all(&dir).unwrap();
}
