//! Self-test of the independent ROS 2 peer (tests/ros_peer/, Python + PyPI cyclonedds),
//! without gelsim's node: the message types serialise exactly as ROS 2 does, and the
//! peer CLI exchanges every topic with a stand-in node (tests/ros_peer/loopback_node.py)
//! over Cyclone DDS on the loopback interface.

#[path = "common/process.rs"]
mod process;
#[path = "common/python_env.rs"]
mod python_env;

use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

use serde_json::Value;

fn scratch(name: &str) -> PathBuf {
    process::scratch("ros-peer", name)
}

const CYCLONEDDS: &str = "cyclonedds==11.0.1";
const ROSBAGS: &str = "rosbags==0.11.9";

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/ros_peer")
        .join(name)
}

fn python(requirements: &[&str]) -> PathBuf {
    let started = Instant::now();
    let python = python_env::python_with(requirements);
    python_env::progress(&format!(
        "python_with({requirements:?}) took {:.1} s -> {}",
        started.elapsed().as_secs_f64(),
        python.display()
    ));
    python
}

/// A DDS domain of this test run's own (another run on the machine picks another one,
/// most likely), offset per test. Domain ids above 232 have no port mapping.
fn domain(offset: u32) -> u32 {
    100 + (std::process::id() * 3 + offset) % 120
}

/// Wait for `child` (at most `limit`) and require success.
fn wait(child: Child, what: &str, limit: Duration) {
    let status = process::finish(child, what, limit);
    assert!(status.success(), "{what} failed: {status}");
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn f64_at(value: &Value, pointer: &str) -> f64 {
    value
        .pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no number at {pointer} in {value}"))
}

#[test]
fn types_serialise_as_ros2_cdr() {
    let python = python(&[CYCLONEDDS, ROSBAGS]);
    let output = Command::new(&python)
        .arg(script("check_layout.py"))
        .env("GELSIM_PEER_CHECK_DOMAIN", domain(0).to_string())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    eprintln!("{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(output.status.success(), "check_layout.py failed");
    assert!(
        stdout.contains("32 types match rosbags, 0 differ"),
        "{stdout}"
    );
}

/// What [`exchange`] ran: its scratch folder, the namespace and both JSON reports.
struct Exchange {
    dir: PathBuf,
    ns: String,
    peer: Value,
    node: Value,
}

/// The stand-in node on domain `domain(offset)` under `/<tag>_<pid>` for `node_s`
/// seconds, and from half a second later the peer for `peer_s` seconds with `peer_args`;
/// both must succeed.
fn exchange(tag: &str, offset: u32, node_s: &str, peer_s: &str, peer_args: &[&str]) -> Exchange {
    let python = python(&[CYCLONEDDS]);
    let dir = scratch(tag);
    let domain = domain(offset).to_string();
    let ns = format!("/{tag}_{}", std::process::id());
    let node_out = dir.join("node.json");
    let peer_out = dir.join("peer.json");
    let node = Command::new(&python)
        .arg(script("loopback_node.py"))
        .args(["--domain", &domain, "--ns", &ns, "--seconds", node_s])
        .arg("--out")
        .arg(&node_out)
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let peer = Command::new(&python)
        .arg(script("peer.py"))
        .args(["--domain", &domain, "--ns", &ns, "--seconds", peer_s])
        .args(peer_args)
        .arg("--out")
        .arg(&peer_out)
        .spawn()
        .unwrap();
    wait(peer, "peer.py", Duration::from_secs(60));
    wait(node, "loopback_node.py", Duration::from_secs(60));
    Exchange {
        peer: read_json(&peer_out),
        node: read_json(&node_out),
        dir,
        ns,
    }
}

#[test]
fn peer_exchanges_every_topic_with_a_stand_in_node() {
    let Exchange {
        dir,
        ns,
        peer,
        node,
    } = exchange(
        "selftest",
        1,
        "5",
        "3",
        &[
            "--field",
            r#"{"field": {"kind": "CONSTANT", "offset_t": [0, 0, 0.012]},
                "program": [{"kind": "ROTATING", "duration_s": 2, "amplitude_t": 0.012,
                             "frequency_hz": 0.5, "basis_u": [1, 0, 0], "basis_v": [0, 0, 1],
                             "sense": -1}],
                "repeat": true}"#,
            "--light",
            r#"{"source": "uv", "intensity_w_per_m2": 400, "direction": [0, 0, -1]}"#,
            "--magnetic-field",
            "0.001,-0.002,0.003",
        ],
    );
    assert_eq!(peer["errors"], Value::Array(vec![]), "peer errors");
    assert_eq!(node["errors"], Value::Array(vec![]), "node errors");

    // What the peer received: every topic, with the stand-in's values.
    let base = format!("rt{ns}");
    for topic in [
        format!("{base}/pose"),
        format!("{base}/leg_span"),
        format!("{base}/body_state"),
        "rt/tf".to_string(),
        "rt/clock".to_string(),
        "rt/diagnostics".to_string(),
    ] {
        let entry = &peer["topics"][&topic];
        let count = entry["count"].as_u64().unwrap();
        eprintln!("peer received {count} samples on {topic}");
        assert!(count >= 10, "too few samples on {topic}: {entry}");
        assert!(entry["matched_writers"].as_u64().unwrap() >= 1, "{topic}");
    }
    for sample in peer["topics"][format!("{base}/pose")]["samples"]
        .as_array()
        .unwrap()
    {
        // The stand-in's step k: stamp = 0.05 k s, x = 0.001 k m, y = -0.002 k m.
        let k = (f64_at(sample, "/stamp_s") / 0.05).round();
        assert!((f64_at(sample, "/data/pose/position/x") - 0.001 * k).abs() < 1e-12);
        assert!((f64_at(sample, "/data/pose/position/y") + 0.002 * k).abs() < 1e-12);
        assert_eq!(f64_at(sample, "/data/pose/orientation/w"), 1.0);
        assert_eq!(sample["data"]["header"]["frame_id"], "world");
    }
    let leg = &peer["topics"][format!("{base}/leg_span")]["samples"][0]["data"];
    assert!(
        leg["arm_span_m"].is_null(),
        "NaN arm span is written as null: {leg}"
    );
    let body = &peer["topics"][format!("{base}/body_state")]["samples"][0]["data"];
    assert_eq!(body["limbs"][1]["name"], "leg_back");
    assert_eq!(body["pieces"].as_array().unwrap().len(), 2);
    assert_eq!(f64_at(body, "/field_t/z"), 0.012);
    let diag = &peer["topics"]["rt/diagnostics"]["samples"][0]["data"]["status"][0];
    assert_eq!(diag["hardware_id"], "sim");
    assert_eq!(diag["values"][0]["key"], "step");

    // What the stand-in received: each command, intact; the peer saw it matched.
    for leaf in ["field", "light", "magnetic_field"] {
        let topic = format!("{base}/{leaf}");
        let published = &peer["published"][&topic];
        assert!(
            published["matched_readers"].as_u64().unwrap() >= 1,
            "{published}"
        );
        let writes = published["writes"].as_u64().unwrap();
        let received = node["topics"][&topic]["count"].as_u64().unwrap();
        eprintln!("{topic}: peer wrote {writes}, stand-in received {received}");
        assert!(received >= 1 && received <= writes, "{topic}");
    }
    let field = &node["topics"][format!("{base}/field")]["samples"][0]["data"];
    assert_eq!(field["field"]["kind"], 1);
    assert_eq!(f64_at(field, "/field/offset_t/z"), 0.012);
    assert_eq!(field["program"][0]["kind"], 2);
    assert_eq!(field["program"][0]["sense"], -1);
    assert_eq!(field["repeat"], true);
    let light = &node["topics"][format!("{base}/light")]["samples"][0]["data"];
    assert_eq!(light["source"], "uv");
    assert_eq!(light["has_direction"], true);
    assert_eq!(light["has_spot"], false);
    assert_eq!(f64_at(light, "/direction/z"), -1.0);
    let magnetic = &node["topics"][format!("{base}/magnetic_field")]["samples"][0]["data"];
    assert_eq!(f64_at(magnetic, "/magnetic_field/y"), -0.002);
    assert_eq!(
        magnetic["magnetic_field_covariance"]
            .as_array()
            .unwrap()
            .len(),
        9
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn peer_sends_malformed_samples() {
    let Exchange {
        dir,
        ns,
        peer,
        node,
    } = exchange(
        "malformed",
        2,
        "3",
        "1.5",
        &[
            "--truncated-field",
            "--raw-bytes",
            "field:deadbeef01",
            // Well-formed, absurd values (Python's json takes NaN and Infinity).
            "--light",
            r#"{"source": "uv", "intensity_w_per_m2": NaN}"#,
            "--magnetic-field",
            "inf,0,1e300",
        ],
    );
    let field = peer["published"][format!("rt{ns}/field")]
        .as_array()
        .expect("two things published on the field topic")
        .clone();
    assert_eq!(field[0]["kind"], "truncated");
    // Header (stamp 0 0, empty frame_id) and one byte: far short of a FieldCommand.
    assert_eq!(field[0]["hex"], "000100000000000000000000010000000001");
    assert_eq!(field[1]["kind"], "raw");
    assert_eq!(field[1]["hex"], "00010000deadbeef01");
    for entry in &field {
        assert!(entry["writes"].as_u64().unwrap() >= 1);
        assert_eq!(entry["type"], "gelsim_msgs::msg::dds_::FieldCommand_");
    }
    // The non-finite values went out, and are recorded as null.
    let light = &peer["published"][format!("rt{ns}/light")]["sample"];
    assert!(light["intensity_w_per_m2"].is_null());
    let got = &node["topics"][format!("rt{ns}/light")]["samples"][0]["data"];
    assert!(got["intensity_w_per_m2"].is_null(), "{got}");
    let got = &node["topics"][format!("rt{ns}/magnetic_field")]["samples"][0]["data"];
    assert!(got["magnetic_field"]["x"].is_null() && f64_at(got, "/magnetic_field/z") == 1e300);
    // Another Cyclone reader does not match the wrong-shaped writers (its type check
    // refuses them): the stand-in saw no field command and no decoding error.
    assert_eq!(node["topics"][format!("rt{ns}/field")]["count"], 0);
    assert_eq!(node["errors"], Value::Array(vec![]));
    let _ = std::fs::remove_dir_all(&dir);
}
