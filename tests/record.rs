//! `gelsim run --record`: the MCAP file read by independent readers (PyPI `mcap` with
//! `mcap-ros2-support`, and `rosbags`, installed into the test venv), a run killed with
//! SIGKILL leaves a file whose flushed part reads, and an unwritable path fails up front.

#[path = "common/python_env.rs"]
mod python_env;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Verified on PyPI (Dec 2026): mcap 1.6.0, mcap-ros2-support 0.6.0, rosbags 0.11.9.
const READERS: &[&str] = &["mcap==1.6.0", "mcap-ros2-support==0.6.0", "rosbags==0.11.9"];

const WALKER: &str = "launch_configs/walker_floor_lit.yaml";

fn gelsim() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gelsim"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gelsim-record-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The reader script's JSON report on `file` (extra args: `--partial`).
fn read(python: &Path, file: &Path, extra: &[&str]) -> Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/record_readers/read_mcap.py");
    let out = Command::new(python)
        .arg(script)
        .args(extra)
        .arg(file)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "reader failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

/// Run `gelsim run WALKER --duration D` (with `extra` args), returning the summary JSON.
fn run_walker(duration: &str, extra: &[&str], dir: &Path, tag: &str) -> Value {
    let summary = dir.join(format!("{tag}.json"));
    let out = gelsim()
        .args(["run", WALKER, "--duration", duration])
        .args(extra)
        .arg("--out")
        .arg(&summary)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap()
}

#[test]
fn a_recorded_walker_run_decodes_on_every_channel_in_both_readers() {
    let python = python_env::python_with(READERS);
    let dir = scratch("walker");
    let file = dir.join("walker.mcap");
    let file_arg = file.to_str().unwrap();
    let summary = run_walker("2", &["--record", file_arg], &dir, "recorded");
    let report = read(&python, &file, &[]);
    let m = &report["mcap_ros2"];
    let r = &report["rosbags"];

    assert_eq!(m["profile"], "ros2");
    let ns = "/walker_floor_lit";
    let expected: [(&str, &str); 12] = [
        ("pose", "geometry_msgs/msg/PoseStamped"),
        ("leg_span", "gelsim_msgs/msg/LegSpan"),
        ("body_state", "gelsim_msgs/msg/BodyState"),
        ("markers", "visualization_msgs/msg/MarkerArray"),
        ("applied_field", "sensor_msgs/msg/MagneticField"),
        ("/tf", "tf2_msgs/msg/TFMessage"),
        ("/clock", "rosgraph_msgs/msg/Clock"),
        ("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray"),
        ("light", "gelsim_msgs/msg/LightCommand"),
        ("field", "gelsim_msgs/msg/FieldCommand"),
        ("magnetic_field", "sensor_msgs/msg/MagneticField"),
        ("command_outcomes", "diagnostic_msgs/msg/DiagnosticArray"),
    ];
    let channels = m["channels"].as_object().unwrap();
    assert_eq!(channels.len(), expected.len(), "{channels:?}");
    for (leaf, ty) in expected {
        let topic = if leaf.starts_with('/') {
            leaf.to_string()
        } else {
            format!("{ns}/{leaf}")
        };
        let c = &channels[&topic];
        assert_eq!(c["type"], ty, "{topic}");
        assert_eq!(c["message_encoding"], "cdr", "{topic}");
        let qos = c["qos"].as_str().unwrap();
        assert!(
            qos.contains("reliability: 1") && qos.contains("depth:"),
            "{topic}: {qos}"
        );
        assert_eq!(r["types"][&topic], ty, "rosbags: {topic}");
        assert!(
            !r["qos"][&topic].as_array().unwrap().is_empty(),
            "rosbags parsed no QoS for {topic}"
        );
    }
    for (name, encoding) in m["schemas"].as_object().unwrap() {
        assert_eq!(encoding, "ros2msg", "{name}");
    }

    // 2 s of sim time: the state topics at 50 Hz (t = 0, 0.02, ..., 2), body state and
    // markers at 10 Hz, diagnostics at 1 Hz; a scripted run receives no command.
    let counts = &m["counts"];
    for leaf in ["pose", "leg_span", "applied_field"] {
        assert_eq!(counts[format!("{ns}/{leaf}")], 101, "{leaf}: {counts}");
    }
    assert_eq!(counts["/tf"], 101);
    assert_eq!(counts["/clock"], 101);
    assert_eq!(counts[format!("{ns}/body_state")], 21);
    assert_eq!(counts[format!("{ns}/markers")], 21);
    assert_eq!(counts["/diagnostics"], 3);
    assert!(counts.get(format!("{ns}/field")).is_none());
    assert_eq!(r["counts"], m["counts"], "the two readers agree");
    let total: u64 = counts
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(
        summary["recording"]["messages"].as_object().unwrap().len(),
        12
    );
    assert_eq!(
        summary["recording"]["messages"]
            .as_object()
            .unwrap()
            .values()
            .map(|v| v.as_u64().unwrap())
            .sum::<u64>(),
        total
    );

    // The last pose is the run's final centroid, exactly, stamped with the final sim time.
    let centroid = &summary["final_state"]["centroid_m"];
    assert_eq!(m["last_pose"]["position_m"], *centroid);
    assert_eq!(r["last_pose"]["position_m"], *centroid);
    assert_eq!(m["last_pose"]["log_time_ns"], 2_000_000_000u64);
    assert_eq!(m["last_pose"]["stamp_ns"], 2_000_000_000u64);
    assert_eq!(m["last_pose"]["frame_id"], "world");
    assert_eq!(
        m["last_leg_span_m"], summary["final_state"]["leg_span_m"],
        "last leg span"
    );
    assert_eq!(m["last_applied_field_t"], summary["final_state"]["field_t"]);

    // The scene is attached as given; metadata says how to reproduce the run.
    let scene_text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(WALKER)).unwrap();
    assert_eq!(m["attachments"]["scene.yaml"], scene_text);
    let meta = &m["metadata"]["gelsim"];
    assert_eq!(meta["gelsim_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(meta["scene_name"], "walker on a floor, lit");
    assert_eq!(meta["scene_md5"].as_str().unwrap().len(), 32);
    assert_eq!(meta["namespace"], ns);
    let active = meta["submodels_active"].as_str().unwrap();
    for sub in ["photochemistry", "magnetics", "contact", "fluid"] {
        assert!(active.contains(sub), "{active}");
    }
    let solver: Value = serde_json::from_str(meta["solver"].as_str().unwrap()).unwrap();
    assert_eq!(solver["dt_s"], 0.005);
    let rosbag2 = m["metadata"]["rosbag2"]["serialized_metadata"]
        .as_str()
        .unwrap();
    assert!(
        rosbag2.contains(&format!("message_count: {total}")),
        "{rosbag2}"
    );

    let bytes = std::fs::metadata(&file).unwrap().len();
    python_env::progress(&format!(
        "record: {bytes} bytes for 2 s of sim time ({:.1} kB per sim second), {total} messages",
        bytes as f64 / 2e3
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_killed_recording_reads_up_to_its_last_flush() {
    let python = python_env::python_with(READERS);
    let dir = scratch("killed");
    let file = dir.join("killed.mcap");
    let mut child = gelsim()
        .args(["run", WALKER, "--duration", "600", "--record"])
        .arg(&file)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the run is under way and at least two flushes (1 s of wall time each)
    // have reached the file, then kill it without warning.
    let started = Instant::now();
    let mut sizes = Vec::new();
    loop {
        std::thread::sleep(Duration::from_millis(250));
        let size = std::fs::metadata(&file).map_or(0, |m| m.len());
        sizes.push(size);
        let grown = sizes.windows(2).filter(|w| w[1] > w[0]).count();
        if grown >= 2 && started.elapsed() > Duration::from_secs(4) {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the recording never grew: {sizes:?}"
        );
        assert!(child.try_wait().unwrap().is_none(), "gelsim ended early");
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();

    let report = read(&python, &file, &["--partial"]);
    let p = &report["partial"];
    let counts = p["counts"].as_object().unwrap();
    let ns = "/walker_floor_lit";
    let poses = counts[&format!("{ns}/pose")].as_u64().unwrap();
    assert!(poses > 1, "{p}");
    // The flushed part holds whole steps: every state topic has the same count (±1 for a
    // chunk closed between two of one step's messages).
    for topic in [format!("{ns}/leg_span"), "/tf".into(), "/clock".into()] {
        let n = counts[&topic].as_u64().unwrap();
        assert!(n.abs_diff(poses) <= 1, "{topic}: {n} vs {poses} poses");
    }
    let last_s = p["last_log_time_ns"].as_u64().unwrap() as f64 / 1e9;
    assert!(
        (last_s - (poses - 1) as f64 / 50.0).abs() < 0.05,
        "last log time {last_s} s for {poses} poses"
    );
    python_env::progress(&format!(
        "record: killed after {:.1} s wall; the flushed part holds {poses} poses (to t = {last_s:.2} s \
         sim); the reader stopped at: {}",
        started.elapsed().as_secs_f64(),
        p["stopped_by"]
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_recording_path_fails_before_the_run() {
    let dir = scratch("unwritable");
    let file = dir.join("no/such/folder/run.mcap");
    let started = Instant::now();
    let out = gelsim()
        .args(["run", WALKER, "--duration", "600", "--record"])
        .arg(&file)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("cannot record to {}", file.display())),
        "{stderr}"
    );
    assert!(
        !stderr.contains("sub-models:"),
        "the run started before the error: {stderr}"
    );
    assert!(started.elapsed() < Duration::from_secs(60));
    let bad_rate = gelsim()
        .args(["run", WALKER, "--record-hz", "0", "--record"])
        .arg(dir.join("x.mcap"))
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&bad_rate.stderr).contains("--record-hz = 0"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Logging overhead: walker throughput with and without recording (debug build figures
/// from the test profile; printed, not asserted, as timing on a shared machine is noisy).
#[test]
fn recording_overhead_is_reported() {
    let dir = scratch("overhead");
    let file = dir.join("overhead.mcap");
    let plain = run_walker("10", &[], &dir, "plain");
    let recorded = run_walker("10", &["--record", file.to_str().unwrap()], &dir, "rec");
    let rtf = |s: &Value| s["real_time_factor"].as_f64().unwrap();
    let bytes = std::fs::metadata(&file).unwrap().len();
    assert_eq!(
        plain["final_state"], recorded["final_state"],
        "recording changes nothing"
    );
    python_env::progress(&format!(
        "record: walker 10 s sim: real-time factor {:.2} without, {:.2} with --record \
         ({:+.1} %); {:.1} kB per sim second",
        rtf(&plain),
        rtf(&recorded),
        100.0 * (rtf(&recorded) / rtf(&plain) - 1.0),
        bytes as f64 / 10e3
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
