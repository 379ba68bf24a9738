//! `gelsim node` against an independent DDS peer (PyPI `cyclonedds`, tests/ros_peer/):
//! two walkers in two namespaces driven by field commands from the peer, bad commands
//! rejected, counted and their outcomes published, every output topic received.
#[path = "common/process.rs"]
mod process;
#[path = "common/python_env.rs"]
mod python_env;

use process::{finish, send};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

const CYCLONEDDS: &str = "cyclonedds==11.0.1";
/// Sim time the node runs, s, and its pacing (real-time factor).
const SIM_S: f64 = 40.0;
const RATE: f64 = 4.0;
/// Walking is measured from here (the commands land within the first wall second, i.e.
/// by 4 s of sim time; the gait then needs ~10 s to settle), s.
const MEASURE_FROM_S: f64 = 15.0;

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gelsim-ros-node-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A shipped scene with its field removed: the field comes from the peer.
fn fieldless(name: &str, dir: &Path) -> PathBuf {
    let path = format!("{}/launch_configs/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    let (start, end) = (
        text.find("\nfield:").unwrap(),
        text.find("\nenvironment:").unwrap(),
    );
    let out = dir.join(format!("{name}.yaml"));
    std::fs::write(&out, format!("{}{}", &text[..start], &text[end..])).unwrap();
    out
}

/// A DDS domain for this run (for slots 0 and 1 another run on the machine most likely
/// picks another; slot 2 is always 231). `slot` 0, 1 or 2 gives 1–45, 46–90 or 231: disjoint from each other and from
/// tests/node_ipc.rs's 91–99, the peer self-test's 100–219, tests/record.rs's 220–229 and
/// tests/node_args.rs's 230 and 232, since all share /tf, /clock and /diagnostics.
fn domain(slot: u32) -> u32 {
    match slot {
        0 | 1 => 1 + 45 * slot + std::process::id() % 45,
        _ => 231,
    }
}

fn peer(python: &Path, domain: u32, ns: &str, args: &[&str], out: &Path) -> Child {
    Command::new(python)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ros_peer/peer.py"))
        .args(["--domain", &domain.to_string(), "--ns", ns])
        // Until the node's last samples, however long its start takes on a loaded
        // machine (the paced run itself takes SIM_S / RATE of wall time).
        .args(["--seconds", &(SIM_S / RATE + 60.0).to_string()])
        .args(["--until-stamp", &(SIM_S - 0.1).to_string()])
        .args(args)
        .arg("--out")
        .arg(out)
        .spawn()
        .unwrap()
}

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// (stamp, x) of every pose sample.
fn pose_x(result: &Value, ns: &str) -> Vec<(f64, f64)> {
    result["topics"][format!("rt{ns}/pose")]["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["stamp_s"].as_f64().unwrap(),
                s["data"]["pose"]["position"]["x"].as_f64().unwrap(),
            )
        })
        .collect()
}

/// Centroid displacement along x from MEASURE_FROM_S to the last sample, m.
fn walked(samples: &[(f64, f64)]) -> f64 {
    let first = samples.iter().find(|(t, _)| *t >= MEASURE_FROM_S).unwrap();
    let last = samples.last().unwrap();
    assert!(
        last.0 > SIM_S - 1.0,
        "pose samples up to the end: {}",
        last.0
    );
    last.1 - first.1
}

/// (stamp, centroid x, world-frame velocity x) of every odometry sample: the twist is in
/// the base's axes (REP-105), so it is turned back by the pose's orientation.
fn odom_x(result: &Value, ns: &str) -> Vec<(f64, f64, f64)> {
    let xyz = |v: &Value| {
        nalgebra::Vector3::new(
            v["x"].as_f64().unwrap(),
            v["y"].as_f64().unwrap(),
            v["z"].as_f64().unwrap(),
        )
    };
    result["topics"][format!("rt{ns}/odom")]["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let pose = &s["data"]["pose"]["pose"];
            let q = &pose["orientation"];
            let q = nalgebra::UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
                q["w"].as_f64().unwrap(),
                q["x"].as_f64().unwrap(),
                q["y"].as_f64().unwrap(),
                q["z"].as_f64().unwrap(),
            ));
            let v = q * xyz(&s["data"]["twist"]["twist"]["linear"]);
            (
                s["stamp_s"].as_f64().unwrap(),
                pose["position"]["x"].as_f64().unwrap(),
                v.x,
            )
        })
        .collect()
}

/// Magnitude of the field the robot reports in its last body_state, T.
fn reported_field(result: &Value, ns: &str) -> f64 {
    let samples = result["topics"][format!("rt{ns}/body_state")]["samples"]
        .as_array()
        .unwrap();
    let last = &samples.last().unwrap()["data"]["field_t"];
    ["x", "y", "z"]
        .iter()
        .map(|k| last[k].as_f64().unwrap().powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The command outcomes a peer received live on `<ns>/command_outcomes`: (level, input
/// topic, message, input_index) per status, in the order received.
fn live_outcomes(result: &Value, ns: &str) -> Vec<(u64, String, String, String)> {
    let samples = result["topics"][format!("rt/{ns}/command_outcomes")]["samples"]
        .as_array()
        .unwrap();
    samples
        .iter()
        .flat_map(|s| s["data"]["status"].as_array().unwrap())
        .map(|st| {
            let index = st["values"]
                .as_array()
                .unwrap()
                .iter()
                .find(|kv| kv["key"] == "input_index")
                .map_or("(missing)", |kv| kv["value"].as_str().unwrap());
            (
                st["level"].as_u64().unwrap(),
                st["name"].as_str().unwrap().to_string(),
                st["message"].as_str().unwrap().to_string(),
                index.to_string(),
            )
        })
        .collect()
}

/// The last diagnostics value `key` for robot `ns`.
fn diagnostic(result: &Value, ns: &str, key: &str) -> String {
    let samples = result["topics"]["rt/diagnostics"]["samples"]
        .as_array()
        .unwrap();
    let status = samples.last().unwrap()["data"]["status"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["hardware_id"] == ns)
        .unwrap_or_else(|| panic!("no diagnostics for {ns}"))
        .clone();
    status["values"]
        .as_array()
        .unwrap()
        .iter()
        .find(|kv| kv["key"] == key)
        .unwrap()["value"]
        .as_str()
        .unwrap()
        .to_string()
}

#[test]
fn peer_drives_two_walkers_and_bad_commands_are_counted() {
    let python = python_env::python_with(&[CYCLONEDDS]);
    let dir = scratch();
    let lit = fieldless("walker_floor_lit", &dir);
    let dark = fieldless("walker_floor_dark", &dir);
    let d = domain(0);
    let rotating = |mt: f64| {
        format!(
            r#"{{"field": {{"kind": "ROTATING", "amplitude_t": {}, "frequency_hz": 0.7,
               "basis_u": [0, 0, 1], "basis_v": [1, 0, 0], "sense": 1}}}}"#,
            mt * 1e-3
        )
    };
    let (lit_out, dark_out, bad_out, frame_out) = (
        dir.join("lit.json"),
        dir.join("dark.json"),
        dir.join("bad.json"),
        dir.join("frame.json"),
    );
    // Each namespace gets its own field (16 and 14 mT): each robot must report its own.
    // 16 mT for the lit walker: its gait is clear there (tests/walker.rs).
    let peers = [
        peer(&python, d, "/lit", &["--field", &rotating(16.0)], &lit_out),
        peer(
            &python,
            d,
            "/dark",
            &["--field", &rotating(14.0)],
            &dark_out,
        ),
        // Malformed and absurd commands for /lit: NaN intensity, a 50 T raw field, a
        // sample too short for its type.
        peer(
            &python,
            d,
            "/lit",
            &[
                "--light",
                r#"{"source": "bottom", "intensity_w_per_m2": NaN}"#,
                "--magnetic-field",
                "50,0,0",
                "--truncated-field",
            ],
            &bad_out,
        ),
        // A raw field in another frame (rejected), and a dark light the scene lacks
        // (added, with a note: it leaves the walker as it is).
        peer(
            &python,
            d,
            "/lit",
            &[
                "--magnetic-field",
                "0,0,0.01",
                "--frame-id",
                "odom",
                "--light",
                r#"{"source": "uv", "intensity_w_per_m2": 0, "direction": [0, 0, -1]}"#,
            ],
            &frame_out,
        ),
    ];
    std::thread::sleep(Duration::from_millis(500));
    let recording = dir.join("node.mcap");
    let node = Command::new(env!("CARGO_BIN_EXE_gelsim"))
        .arg("node")
        .args([&lit, &dark])
        .arg("--record")
        .arg(&recording)
        .args(["--namespace", "lit", "--namespace", "dark"])
        .args(["--rate", &RATE.to_string(), "--domain-id", &d.to_string()])
        .args(["--duration", &SIM_S.to_string()])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let output = node.wait_with_output().unwrap();
    let log = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "node failed:\n{log}");
    for (p, what) in peers
        .into_iter()
        .zip(["lit peer", "dark peer", "bad peer", "frame peer"])
    {
        assert!(
            finish(p, what, Duration::from_secs(60)).success(),
            "{what} failed"
        );
    }
    let (lit_r, dark_r, bad_r) = (read(&lit_out), read(&dark_out), read(&bad_out));
    // Every output topic reached the peer.
    for topic in [
        "rt/lit/pose",
        "rt/lit/odom",
        "rt/lit/leg_span",
        "rt/lit/body_state",
        "rt/tf",
        "rt/clock",
        "rt/diagnostics",
    ] {
        let n = lit_r["topics"][topic]["count"].as_u64().unwrap();
        assert!(n > 0, "{topic}: no samples");
    }
    // The body as RViz draws it: one cube per piece (hub + 4 limbs × 6), sized like it.
    let markers = &lit_r["topics"]["rt/lit/markers"]["samples"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()["data"]["markers"];
    let markers = markers.as_array().unwrap();
    assert_eq!(markers.len(), 25);
    assert!(
        markers
            .iter()
            .all(|m| m["type"] == 1 && m["header"]["frame_id"] == "world")
    );
    assert!(
        (markers[0]["scale"]["z"].as_f64().unwrap() - 0.0005).abs() < 1e-12,
        "sheet thickness"
    );
    // Namespaces are separate: each robot runs the field sent to it.
    let (b_lit, b_dark) = (
        reported_field(&lit_r, "/lit"),
        reported_field(&dark_r, "/dark"),
    );
    assert!((b_lit - 0.016).abs() < 1e-12, "/lit field {b_lit}");
    assert!((b_dark - 0.014).abs() < 1e-12, "/dark field {b_dark}");
    // Driven this way, the lit walker walks and the flat one does not (tests/walker.rs:
    // ≈ 70 µm/s lit at 16 mT, < 1 nm/s flat).
    let (w_lit, w_dark) = (
        walked(&pose_x(&lit_r, "/lit")),
        walked(&pose_x(&dark_r, "/dark")),
    );
    eprintln!(
        "walked from {MEASURE_FROM_S} s: lit {:.1} µm, dark {:.3} µm",
        1e6 * w_lit,
        1e6 * w_dark
    );
    assert!(w_lit > 0.1e-3, "lit walker walked {w_lit} m");
    // Odometry: the pose topic's position at every sample, and a velocity whose integral
    // over the walk is the distance walked. The integral is by the trapezoid rule over
    // the 50 Hz samples (≈ 70 per gait cycle). The tolerance is the sum over the samples
    // of half their velocity difference times the interval: the rule's error bound where
    // the velocity is monotone between two samples. That is not guaranteed (a sample
    // holds the last 4 ms step's velocity, landings make it jump, a sample may be
    // missed), so it is a tolerance, not a bound; measured, the error is 1 % of the
    // distance and the tolerance 27 %, and a velocity in the wrong frame or of the wrong
    // sign or scale exceeds it.
    // (The two topics match the peer's readers at slightly different moments, so the
    // first sample of one may be missing: they are paired by stamp.)
    let odom = odom_x(&lit_r, "/lit");
    let poses = pose_x(&lit_r, "/lit");
    let paired = odom
        .iter()
        .filter_map(|o| poses.iter().find(|p| p.0 == o.0).map(|p| (o.1, p.1)))
        .collect::<Vec<_>>();
    assert!(
        paired.len() + 2 >= poses.len().max(odom.len()),
        "{}",
        paired.len()
    );
    assert!(paired.iter().all(|(o, p)| o == p));
    let window: Vec<&(f64, f64, f64)> = odom.iter().filter(|o| o.0 >= MEASURE_FROM_S).collect();
    let (mut integral, mut bound) = (0.0, 0.0);
    for pair in window.windows(2) {
        let dt = pair[1].0 - pair[0].0;
        integral += 0.5 * (pair[0].2 + pair[1].2) * dt;
        bound += 0.5 * (pair[1].2 - pair[0].2).abs() * dt;
    }
    let moved = window.last().unwrap().1 - window[0].1;
    eprintln!(
        "odometry: ∫v dt = {:.2} µm against {:.2} µm walked (bound {:.2} µm)",
        1e6 * integral,
        1e6 * moved,
        1e6 * bound
    );
    assert!(
        bound < 0.5 * moved.abs(),
        "the check can tell: bound {bound} m"
    );
    assert!(
        (integral - moved).abs() <= bound,
        "∫v dt {integral} m, walked {moved} m"
    );
    assert!(w_dark.abs() < 1e-6, "dark walker moved {w_dark} m");
    // The bad commands were rejected, counted, and did not stop anything.
    let rejected: u64 = diagnostic(&bad_r, "/lit", "rejected_commands")
        .parse()
        .unwrap();
    eprintln!("/lit rejected {rejected} command(s); node log:\n{log}");
    assert!(rejected >= 4, "rejected {rejected}; node log:\n{log}");
    assert_eq!(
        diagnostic(&dark_r, "/dark", "rejected_commands"),
        "0",
        "bad commands went to /lit only"
    );
    for field in [
        "intensity_w_per_m2",
        "MagneticField.header.frame_id = \"odom\"",
    ] {
        assert!(log.contains(field), "the warning names {field}:\n{log}");
    }
    assert!(
        log.contains("note: /lit/light: added light source \"uv\" (the robot had: bottom)"),
        "{log}"
    );
    // The recording holds every command received, with its outcome, read back by
    // mcap-ros2-support and rosbags.
    let readers = python_env::python_with(&[
        CYCLONEDDS,
        "mcap==1.6.0",
        "mcap-ros2-support==0.6.0",
        "rosbags==0.11.9",
    ]);
    let out = Command::new(&readers)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/record_readers/read_mcap.py"))
        .arg(&recording)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let m = &report["mcap_ros2"];
    let outcomes = m["command_outcomes"].as_array().unwrap();
    let errors: Vec<&serde_json::Value> = outcomes.iter().filter(|o| o["level"] == 2).collect();
    assert_eq!(errors.len() as u64, rejected, "{outcomes:?}");
    assert!(
        errors
            .iter()
            .all(|o| o["input"].as_str().unwrap().starts_with("/lit/"))
    );
    let accepted_fields = outcomes
        .iter()
        .filter(|o| o["level"] == 0 && o["input"].as_str().unwrap().ends_with("/field"))
        .count();
    assert!(accepted_fields >= 2, "{outcomes:?}");
    // The outcomes also went out live on /lit/command_outcomes. A peer's reader matches
    // the node's writer some time after the node took the peer's first commands (the
    // peer re-sends each for at least 200 ms after its writer matched), and a volatile
    // topic keeps nothing for a reader that was not there yet, so what a peer saw live
    // is the end of what the node recorded for /lit, in the same order and with the same content.
    let recorded: Vec<(u64, String, String, String)> = outcomes
        .iter()
        .filter(|o| o["input"].as_str().unwrap().starts_with("/lit/"))
        .map(|o| {
            (
                o["level"].as_u64().unwrap(),
                o["input"].as_str().unwrap().to_string(),
                o["message"].as_str().unwrap().to_string(),
                o["values"]["input_index"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let live = live_outcomes(&bad_r, "lit");
    assert!(
        recorded.ends_with(&live),
        "live {live:#?}\nis not the end of the recorded {recorded:#?}"
    );
    assert!(
        live.iter().any(|(level, input, message, _)| *level == 2
            && input == "/lit/light"
            && message.contains("intensity_w_per_m2")),
        "the NaN light's rejection, live: {live:#?}"
    );
    assert!(m["counts"]["/lit/field"].as_u64().unwrap() >= 1);
    assert!(m["counts"]["/dark/field"].as_u64().unwrap() >= 1);
    assert!(m["counts"]["/lit/light"].as_u64().unwrap() >= 1);
    assert!(m["attachments"]["lit.scene.yaml"].is_string());
    eprintln!(
        "node recording: {} command outcome(s), {} rejected",
        outcomes.len(),
        errors.len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A subscriber that joins late gets the current state: body_state published every 5 s
/// of sim time reaches a peer that joins between two publications. The node is on the
/// peer's domain through ROS_DOMAIN_ID alone (no --domain-id).
#[test]
fn a_late_subscriber_gets_the_current_state() {
    let python = python_env::python_with(&[CYCLONEDDS]);
    let dir = scratch().join("late");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = fieldless("walker_floor_dark", &dir);
    let d = domain(1);
    let node = Command::new(env!("CARGO_BIN_EXE_gelsim"))
        .arg("node")
        .arg(&scene)
        .args(["--namespace", "late", "--rate", "1"])
        // The domain as ROS 2 nodes take it, from the environment.
        .env("ROS_DOMAIN_ID", d.to_string())
        .args(["--duration", "4.5", "--body-hz", "0.2", "--no-record"])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // body_state goes out at t = 0 only (the next one would be at 5 s); join at ~1.5 s.
    std::thread::sleep(Duration::from_millis(1500));
    let out = dir.join("late.json");
    let late = Command::new(&python)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ros_peer/peer.py"))
        .args([
            "--domain",
            &d.to_string(),
            "--ns",
            "/late",
            "--seconds",
            "1.5",
            "--late-joiner",
        ])
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap();
    assert!(late.success());
    assert!(finish(node, "node", Duration::from_secs(30)).success());
    let r = read(&out);
    let samples = r["topics"]["rt/late/body_state"]["samples"]
        .as_array()
        .unwrap();
    assert_eq!(samples.len(), 1, "exactly the latched t = 0 body_state");
    assert_eq!(samples[0]["stamp_s"].as_f64().unwrap(), 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A subscriber that stops reading (here: a reliable peer frozen by SIGSTOP) does not
/// stop the node or hold up the others: every publisher keeps only its last samples
/// (keep-last history), so nothing waits for the frozen reader's acknowledgements.
#[test]
fn a_frozen_subscriber_does_not_stop_the_node() {
    let python = python_env::python_with(&[CYCLONEDDS]);
    let dir = scratch().join("frozen");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = fieldless("walker_floor_dark", &dir);
    let d = domain(2);
    let (frozen_out, healthy_out) = (dir.join("frozen.json"), dir.join("healthy.json"));
    let mut frozen = peer(&python, d, "/still", &[], &frozen_out);
    let healthy = peer(&python, d, "/still", &[], &healthy_out);
    std::thread::sleep(Duration::from_millis(500));
    let node = Command::new(env!("CARGO_BIN_EXE_gelsim"))
        .arg("node")
        .arg(&scene)
        .args(["--namespace", "still", "--no-record"])
        .args(["--rate", &RATE.to_string(), "--domain-id", &d.to_string()])
        .args(["--duration", &SIM_S.to_string()])
        .stderr(std::fs::File::create(dir.join("node.log")).unwrap())
        .spawn()
        .unwrap();
    // Frozen from ≈ 3 s of wall time (≈ 12 s of sim time) to the end of the node's run,
    // which takes SIM_S / RATE = 10 s of wall time when nothing holds it up.
    std::thread::sleep(Duration::from_secs(3));
    send(&frozen, libc::SIGSTOP);
    let status = finish(
        node,
        "node with a frozen subscriber",
        Duration::from_secs(60),
    );
    let log = std::fs::read_to_string(dir.join("node.log")).unwrap();
    let _ = frozen.kill();
    let _ = frozen.wait();
    assert!(status.success(), "node failed:\n{log}");
    assert!(
        log.contains(&format!("stopped at t = {SIM_S:.3} s sim")),
        "{log}"
    );
    assert!(
        finish(healthy, "healthy peer", Duration::from_secs(60)).success(),
        "healthy peer failed"
    );
    // The healthy peer stops half a second after any sample stamped SIM_S − 0.1 (its
    // --until-stamp), /clock's included. Alone, it gets every pose to the end; beside the
    // other tests of this file on two cores, its pose stream trailed /clock by up to
    // ≈ 1 s of wall time (the last pose read at 36.4 s), so the check is that poses kept
    // coming long after the freeze, not that the last one was read.
    let samples = pose_x(&read(&healthy_out), "/still");
    let last = samples.last().unwrap().0;
    eprintln!(
        "healthy peer: {} poses, the last at {last} s",
        samples.len()
    );
    assert!(
        last > 0.75 * SIM_S,
        "the healthy peer got poses up to {last} s"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
