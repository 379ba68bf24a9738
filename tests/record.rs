//! `gelsim run --record` and `gelsim node`'s recording: the MCAP file read by independent
//! readers (PyPI `mcap` with `mcap-ros2-support`, and `rosbags`, installed into the test
//! venv); SIGINT and SIGTERM finish it, SIGKILL leaves a file whose flushed part reads; an
//! unwritable path fails up front, a full disk mid-run keeps what was flushed.

#[path = "common/process.rs"]
mod process;
#[path = "common/python_env.rs"]
mod python_env;

use process::{gelsim, send};
use serde_json::Value;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    process::scratch("record", name)
}

/// Verified on PyPI (Dec 2026): mcap 1.6.0, mcap-ros2-support 0.6.0, rosbags 0.11.9.
const READERS: &[&str] = &["mcap==1.6.0", "mcap-ros2-support==0.6.0", "rosbags==0.11.9"];

const WALKER: &str = "launch_configs/walker_floor_lit.yaml";
/// The node tests' robot: the dark walker steps fastest (no photochemistry).
const DARK_WALKER: &str = "launch_configs/walker_floor_dark.yaml";
/// Rate of the state topics (pose, leg_span, /tf, applied_field), Hz: the default of
/// `gelsim run --record-hz` and `gelsim node --state-hz`.
const STATE_HZ: f64 = 50.0;
/// Last 8 bytes of a finished MCAP file (the end magic after the footer).
const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// `gelsim node <DARK_WALKER>` run from `cwd` on this test run's DDS domain (220–229:
/// apart from tests/ros_node.rs's 1–90 and the peer self-test's 100–219), stderr to
/// `cwd/stderr.txt`.
fn node(cwd: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gelsim"));
    c.current_dir(cwd)
        .arg("node")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join(DARK_WALKER))
        .args(["--domain-id", &(220 + std::process::id() % 10).to_string()])
        .args(args)
        .stdout(Stdio::null())
        .stderr(File::create(cwd.join("stderr.txt")).unwrap());
    c
}

fn stderr_of(cwd: &Path) -> String {
    std::fs::read_to_string(cwd.join("stderr.txt")).unwrap()
}

/// The one file in `dir`, if there is exactly one.
fn only_file(dir: &Path) -> Option<PathBuf> {
    let files: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .map(|e| e.unwrap().path())
        .collect();
    match files.as_slice() {
        [one] => Some(one.clone()),
        _ => None,
    }
}

/// Wait until the recording `find` returns has grown at least twice (two 1 s flushes
/// reached the file, so it holds data well past its setup) and 4 s have passed; panics if
/// `child` ends first.
fn wait_for_flushes(child: &mut Child, find: impl Fn() -> Option<PathBuf>) -> PathBuf {
    let started = Instant::now();
    let mut sizes = Vec::new();
    loop {
        std::thread::sleep(Duration::from_millis(250));
        let file = find();
        let size = file
            .as_ref()
            .and_then(|f| std::fs::metadata(f).ok())
            .map_or(0, |m| m.len());
        sizes.push(size);
        let grown = sizes.windows(2).filter(|w| w[1] > w[0]).count();
        if grown >= 2 && started.elapsed() > Duration::from_secs(4) {
            return file.unwrap();
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the recording never grew: {sizes:?}"
        );
        assert!(child.try_wait().unwrap().is_none(), "gelsim ended early");
    }
}

/// `gelsim run` of the walker for 600 s of sim time (minutes of wall time), recording
/// to `file`, with `extra` arguments and stderr to `stderr`; returned once two flushes
/// reached the file ([`wait_for_flushes`]).
fn recording_walker(file: &Path, extra: &[&std::ffi::OsStr], stderr: Stdio) -> Child {
    let mut child = gelsim()
        .args(["run", WALKER, "--duration", "600", "--record"])
        .arg(file)
        .args(extra)
        .stdout(Stdio::null())
        .stderr(stderr)
        .spawn()
        .unwrap();
    wait_for_flushes(&mut child, || Some(file.to_path_buf()));
    child
}

/// Limit `child`'s file size to `bytes` (RLIMIT_FSIZE, as a full disk would): its next
/// write past that fails with EFBIG (gelsim ignores SIGXFSZ).
fn limit_file_size(child: &Child, bytes: u64) {
    let limit = libc::rlimit {
        rlim_cur: bytes,
        rlim_max: bytes,
    };
    // SAFETY: prlimit(2) on our own child, with a valid new limit and no old-limit output.
    let rc = unsafe {
        libc::prlimit(
            child.id() as libc::pid_t,
            libc::RLIMIT_FSIZE,
            &limit,
            std::ptr::null_mut(),
        )
    };
    assert_eq!(rc, 0, "prlimit: {}", std::io::Error::last_os_error());
}

/// A copy of `file` as it is now (what has been flushed so far, and maybe part of the
/// next chunk).
fn snapshot(file: &Path, dir: &Path) -> PathBuf {
    let copy = dir.join("flushed.mcap");
    std::fs::copy(file, &copy).unwrap();
    copy
}

/// The sim time `X` of the first stderr line containing `"<prefix>X s sim"`, s.
fn sim_time_after(log: &str, prefix: &str) -> f64 {
    let rest = &log[log
        .find(prefix)
        .unwrap_or_else(|| panic!("no `{prefix}` in:\n{log}"))
        + prefix.len()..];
    rest[..rest.find(" s sim").unwrap()].parse().unwrap()
}

/// A recording stopped by a signal at sim time `stop_s` is finished: both readers read it
/// through its summary and footer and decode every channel; the state topics of `ns` hold
/// every period from t = 0 up to the last one at or before the stop (at most one state
/// period, 20 ms of sim time, before it); and it holds at least what `flushed` (a copy
/// taken before the signal) had. Returns the full report.
fn assert_finished(python: &Path, file: &Path, flushed: &Path, ns: &str, stop_s: f64) -> Value {
    let report = read(python, file, &[]);
    let counts = &report["mcap_ros2"]["counts"];
    let poses = counts[format!("{ns}/pose")].as_u64().unwrap();
    for topic in [
        format!("{ns}/leg_span"),
        format!("{ns}/applied_field"),
        "/tf".into(),
    ] {
        assert_eq!(counts[&topic], poses, "{topic}: {counts}");
    }
    for topic in [
        format!("{ns}/body_state"),
        format!("{ns}/markers"),
        "/clock".into(),
        "/diagnostics".into(),
    ] {
        assert!(counts[&topic].as_u64().unwrap() > 0, "{topic}: {counts}");
    }
    let last_s = report["mcap_ros2"]["last_pose"]["log_time_ns"]
        .as_u64()
        .unwrap() as f64
        / 1e9;
    let period = 1.0 / STATE_HZ;
    // 1e-9 s: stamps are whole ns.
    assert!(
        last_s <= stop_s + 1e-9 && stop_s - last_s < period + 1e-9,
        "last pose at {last_s} s, stopped at {stop_s} s"
    );
    assert_eq!(
        poses,
        (last_s * STATE_HZ).round() as u64 + 1,
        "a pose every {period} s from 0 to {last_s} s"
    );
    let before = &read(python, flushed, &["--partial"])["partial"];
    let before_s = before["last_log_time_ns"].as_u64().unwrap() as f64 / 1e9;
    assert!(
        before_s <= last_s,
        "flushed before the signal to {before_s} s, finished to {last_s} s"
    );
    assert!(std::fs::read(file).unwrap().ends_with(MCAP_MAGIC));
    report
}

/// After a failed write, `file` keeps everything `flushed` (a copy taken before the
/// failure) held, message for message, and nothing was written past the failure: no
/// summary, footer or end magic.
fn assert_keeps_flushed(python: &Path, file: &Path, flushed: &Path) {
    assert!(
        !std::fs::read(file).unwrap().ends_with(MCAP_MAGIC),
        "a summary was written after the failed write"
    );
    let before = &read(python, flushed, &["--partial"])["partial"];
    let after = &read(python, file, &["--partial"])["partial"];
    let (b, a) = (&before["counts"], &after["counts"]);
    assert!(
        !b.as_object().unwrap().is_empty(),
        "nothing flushed: {before}"
    );
    for (topic, n) in b.as_object().unwrap() {
        assert!(
            a[topic].as_u64().unwrap() >= n.as_u64().unwrap(),
            "{topic}: {a} vs {b}"
        );
    }
    assert!(after["last_log_time_ns"].as_u64() >= before["last_log_time_ns"].as_u64());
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
    let expected: [(&str, &str); 13] = [
        ("pose", "geometry_msgs/msg/PoseStamped"),
        ("odom", "nav_msgs/msg/Odometry"),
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
    for leaf in ["pose", "odom", "leg_span", "applied_field"] {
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
        13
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
    // The last odometry: the same pose; the twist in the base's axes, so its speed is the
    // final centroid velocity's (a rotation keeps the norm, up to rounding of a few ulps).
    let odom = &m["last_odom"];
    assert_eq!(odom["position_m"], *centroid);
    assert_eq!(odom["log_time_ns"], 2_000_000_000u64);
    assert_eq!(
        (odom["frame_id"].as_str(), odom["child_frame_id"].as_str()),
        (Some("world"), Some("walker_floor_lit/base_link"))
    );
    let norm = |v: &Value| {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap().powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let speed = norm(&summary["final_state"]["velocity_m_per_s"]);
    assert!(speed > 0.0, "the rocking walker moves at t = 2 s");
    let odom_speed = norm(&odom["linear_m_per_s"]);
    assert!(
        (odom_speed - speed).abs() <= 8.0 * f64::EPSILON * speed,
        "odom {odom_speed} m/s, final state {speed} m/s"
    );
    let spin = norm(&summary["final_state"]["angular_velocity_rad_per_s"]);
    let odom_spin = norm(&odom["angular_rad_per_s"]);
    assert!(
        (odom_spin - spin).abs() <= 8.0 * f64::EPSILON * spin,
        "odom {odom_spin} rad/s, final state {spin} rad/s"
    );
    assert!(
        odom["covariances"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c == 0.0)
    );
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
    assert_eq!(solver["dt_s"], 0.004);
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
    // Once the run is under way and at least two flushes have reached the file, kill it
    // without warning.
    let started = Instant::now();
    let mut child = recording_walker(&file, &[], Stdio::null());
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

/// Exit code 2 and the path with the OS's reason, before the simulation starts (its
/// sub-model lines never print): a missing folder, a parent that is a regular file (tests
/// run as root, so permission bits would not stop them), a full device (/dev/full:
/// ENOSPC at the first flush, which the setup forces), and an existing recording (refused
/// and left as it was).
#[test]
fn an_unwritable_recording_path_fails_before_the_run() {
    let dir = scratch("unwritable");
    let plain = dir.join("plain-file");
    std::fs::write(&plain, "not a folder").unwrap();
    let missing = dir.join("no/such/folder/run.mcap");
    let under_file = plain.join("run.mcap");
    let full = Path::new("/dev/full");
    // An earlier recording under the requested name: refused, and left as it was.
    let earlier = dir.join("earlier.mcap");
    std::fs::write(&earlier, "an earlier recording").unwrap();
    let exists = format!(
        "cannot record to {}: the file exists (recordings are never overwritten); remove it \
         or choose another name",
        earlier.display()
    );
    let no_dir = |p: &Path| {
        format!(
            "cannot record to {}: Not a directory (os error 20)",
            p.display()
        )
    };
    let no_space = format!(
        "recording to {} failed: No space left on device (os error 28)",
        full.display()
    );
    let cases: [(&str, &str, &Path, String); 8] = [
        (
            "run",
            "--record",
            &missing,
            format!(
                "cannot record to {}: No such file or directory (os error 2)",
                missing.display()
            ),
        ),
        ("run", "--record", &under_file, no_dir(&under_file)),
        ("run", "--record", full, no_space.clone()),
        ("node", "--record", &under_file, no_dir(&under_file)),
        (
            "node",
            "--record-dir",
            &plain.join("sub"),
            no_dir(&plain.join("sub")),
        ),
        ("node", "--record", full, no_space),
        ("run", "--record", &earlier, exists.clone()),
        ("node", "--record", &earlier, exists),
    ];
    for (command, flag, path, expected) in cases {
        let started = Instant::now();
        let out = match command {
            "run" => gelsim()
                .args(["run", WALKER, "--duration", "600"])
                .arg(flag)
                .arg(path)
                .output(),
            _ => {
                let mut c = node(&dir, &["--duration", "600"]);
                c.arg(flag).arg(path).stderr(Stdio::piped()).output()
            }
        }
        .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{command} {flag} {}: {stderr}",
            path.display()
        );
        assert!(
            stderr.contains(&expected),
            "{command} {flag}: expected `{expected}` in:\n{stderr}"
        );
        assert!(
            !stderr.contains("sub-models:"),
            "{command} {flag}: the simulation started before the error: {stderr}"
        );
        assert!(started.elapsed() < Duration::from_secs(60));
    }
    assert_eq!(
        std::fs::read_to_string(&earlier).unwrap(),
        "an earlier recording"
    );
    let bad_rate = gelsim()
        .args(["run", WALKER, "--record-hz", "0", "--record"])
        .arg(dir.join("x.mcap"))
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&bad_rate.stderr).contains("--record-hz = 0"));
    // The walker steps at 4 ms: more than 250 samples a second would be every step.
    let too_fast = gelsim()
        .args(["run", WALKER, "--record-hz", "251", "--record"])
        .arg(dir.join("x.mcap"))
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&too_fast.stderr).contains(
            "--record-hz = 251: must be in (0, 250] Hz, at most one sample per step (dt 0.004 s)"
        ),
        "{}",
        String::from_utf8_lossy(&too_fast.stderr)
    );
    assert!(!dir.join("x.mcap").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// SIGINT ends `gelsim run --record` early with exit 0: the file is finished, the summary
/// says `interrupted`.
#[test]
fn sigint_finishes_a_run_recording() {
    let python = python_env::python_with(READERS);
    let dir = scratch("sigint");
    let file = dir.join("run.mcap");
    let summary = dir.join("summary.json");
    let stderr = File::create(dir.join("stderr.txt")).unwrap().into();
    let child = recording_walker(&file, &["--out".as_ref(), summary.as_os_str()], stderr);
    let flushed = snapshot(&file, &dir);
    send(&child, libc::SIGINT);
    let status = process::finish(child, "gelsim run", Duration::from_secs(60));
    let log = stderr_of(&dir);
    assert_eq!(status.code(), Some(0), "{log}");
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(summary["interrupted"], true);
    let stop_s = sim_time_after(&log, "interrupted at t = ");
    assert!(
        (summary["sim_time_s"].as_f64().unwrap() - stop_s).abs() < 1e-3,
        "printed to 1 ms"
    );
    let report = assert_finished(&python, &file, &flushed, "/walker_floor_lit", stop_s);
    let recorded = summary["recording"]["messages"].as_object().unwrap();
    let total: u64 = recorded.values().map(|v| v.as_u64().unwrap()).sum();
    let read: u64 = report["mcap_ros2"]["counts"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(read, total, "every message the run counted is in the file");
    python_env::progress(&format!(
        "record: SIGINT at t = {stop_s:.3} s sim; {total} messages, finished"
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `gelsim node` with no recording flag records to `recordings/<ns>-<UTC start>.mcap`
/// under its working directory, and SIGTERM ends it with exit 0 and the file finished.
#[test]
fn sigterm_finishes_the_nodes_default_recording() {
    let python = python_env::python_with(READERS);
    let cwd = scratch("sigterm");
    let launched = chrono::Utc::now();
    let mut child = node(&cwd, &["--rate", "2"]).spawn().unwrap();
    let folder = cwd.join("recordings");
    let file = wait_for_flushes(&mut child, || only_file(&folder));
    let flushed = snapshot(&file, &cwd);
    send(&child, libc::SIGTERM);
    let status = process::finish(child, "gelsim node", Duration::from_secs(60));
    let log = stderr_of(&cwd);
    assert_eq!(status.code(), Some(0), "{log}");
    let name = file.file_name().unwrap().to_str().unwrap();
    assert!(
        log.contains(&format!("recording to recordings/{name}\n")),
        "{log}"
    );
    let stamp = name
        .strip_prefix("walker_floor_dark-")
        .and_then(|n| n.strip_suffix("Z.mcap"))
        .unwrap_or_else(|| panic!("{name}"));
    let started = chrono::NaiveDateTime::parse_from_str(stamp, "%Y%m%dT%H%M%S")
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .and_utc();
    // Whole seconds in the name; the node starts within seconds of its launch.
    let lag = (started - launched).num_seconds();
    assert!((-1..60).contains(&lag), "{name} for a launch at {launched}");
    let stop_s = sim_time_after(&log, "stopped at t = ");
    assert_finished(&python, &file, &flushed, "/walker_floor_dark", stop_s);
    python_env::progress(&format!(
        "record: node SIGTERMed at t = {stop_s:.3} s sim; {name} finished"
    ));
    std::fs::remove_dir_all(&cwd).unwrap();
}

/// `--record-dir` makes the folder and names the file as by default; `--no-record`
/// writes nothing; `--record` with either is refused.
#[test]
fn node_recording_flags() {
    let cwd = scratch("flags");
    let quick = ["--rate", "max", "--duration", "0.5"];
    let status = node(&cwd, &quick)
        .arg("--record-dir")
        .arg("a/b")
        .status()
        .unwrap();
    assert!(status.success(), "{}", stderr_of(&cwd));
    let file = only_file(&cwd.join("a/b")).expect("one recording in a/b");
    let name = file.file_name().unwrap().to_str().unwrap();
    assert!(
        name.starts_with("walker_floor_dark-") && name.ends_with("Z.mcap"),
        "{name}"
    );
    assert!(stderr_of(&cwd).contains(&format!("recording to a/b/{name}")));
    assert!(!cwd.join("recordings").exists());

    let status = node(&cwd, &quick).arg("--no-record").status().unwrap();
    let log = stderr_of(&cwd);
    assert!(status.success(), "{log}");
    assert!(!log.contains("recording to"), "{log}");
    assert!(
        !cwd.join("recordings").exists(),
        "--no-record wrote a recording"
    );

    for other in [["--no-record", ""], ["--record-dir", "c"]] {
        let out = node(&cwd, &quick)
            .args(["--record", "x.mcap"])
            .args(other.iter().filter(|a| !a.is_empty()))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("cannot be used with"), "{stderr}");
        assert!(!cwd.join("x.mcap").exists());
    }
    std::fs::remove_dir_all(&cwd).unwrap();
}

/// A full disk mid-run (a file-size limit: writes fail with EFBIG) stops `gelsim run` at
/// once with exit 2 and an error naming the file and the cause; what was flushed before
/// stays readable.
#[test]
fn a_full_disk_stops_the_run_and_keeps_what_was_flushed() {
    let python = python_env::python_with(READERS);
    let dir = scratch("full-run");
    let file = dir.join("run.mcap");
    let stderr = File::create(dir.join("stderr.txt")).unwrap().into();
    let child = recording_walker(&file, &[], stderr);
    let flushed = snapshot(&file, &dir);
    limit_file_size(&child, std::fs::metadata(&flushed).unwrap().len());
    // The next flush (≤ 1 s of wall time) fails; 600 s of sim time would take minutes.
    let status = process::finish(child, "gelsim run", Duration::from_secs(60));
    let log = stderr_of(&dir);
    assert_eq!(status.code(), Some(2), "{log}");
    let expected = format!(
        "error: recording to {} failed: File too large (os error 27); run stopped at t = ",
        file.display()
    );
    assert!(log.contains(&expected), "{log}");
    assert_keeps_flushed(&python, &file, &flushed);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The node, on a full disk, stops recording but keeps simulating to its end (the robots
/// stay on the ROS graph), and reports the failure on stderr when it happens and in its
/// exit code (2) at the end; what was flushed stays readable.
#[test]
fn a_full_disk_stops_the_nodes_recording_not_the_node() {
    let python = python_env::python_with(READERS);
    let cwd = scratch("full-node");
    let file = cwd.join("node.mcap");
    // 40 s of sim time at 4× real time: 10 s of wall time, the limit comes after ~4 s.
    let mut child = node(
        &cwd,
        &["--rate", "4", "--duration", "40", "--record", "node.mcap"],
    )
    .spawn()
    .unwrap();
    wait_for_flushes(&mut child, || Some(file.clone()));
    let flushed = snapshot(&file, &cwd);
    limit_file_size(&child, std::fs::metadata(&flushed).unwrap().len());
    let status = process::finish(child, "gelsim node", Duration::from_secs(60));
    let log = stderr_of(&cwd);
    assert_eq!(status.code(), Some(2), "{log}");
    let failed = "error: recording to node.mcap failed: File too large (os error 27) at t = ";
    let failed_s = sim_time_after(&log, failed);
    assert!(
        log.contains("recording stopped, the simulation goes on"),
        "{log}"
    );
    assert_eq!(
        sim_time_after(&log, "stopped at t = "),
        40.0,
        "ran to its end: {log}"
    );
    assert!(failed_s < 40.0, "{log}");
    assert_keeps_flushed(&python, &file, &flushed);
    std::fs::remove_dir_all(&cwd).unwrap();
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
