//! `gelsim resim`: a fresh `gelsim run --record` recording and a recording with commands
//! (accepted and rejected, written through the recorder API as the node writes them) are
//! reproduced bit for bit; a changed model (a scene override) and a tampered message
//! report the first mismatch; a file that is not a gelsim recording gets a clear error;
//! the shipped sample recordings in `recordings/` still re-simulate.

#[path = "common/process.rs"]
mod process;

use process::{gelsim, text};

use gelsim::record::read::Recording;
use gelsim::record::resim::resim;
use gelsim::record::{
    Ending, InputIndices, Rates, Recorder, RobotRecording, outcome_message, topic,
};
use gelsim::ros::cdr::from_cdr;
use gelsim::ros::convert;
use gelsim::ros::messages::{
    FieldCommand, FieldStep, Header, LightCommand, MagneticField, PoseStamped, Vector3,
};
use gelsim::ros::node::WORLD_FRAME;
use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use gelsim::sim::submodels::Drive;
use std::borrow::Cow;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    process::scratch("resim", name)
}

const WALKER: &str = "launch_configs/walker_floor_lit.yaml";

fn record_walker(dir: &Path, seconds: &str) -> PathBuf {
    let file = dir.join("walker.mcap");
    let out = gelsim()
        .args(["run", WALKER, "--duration", seconds, "--record"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    file
}

#[test]
fn a_fresh_run_recording_is_reproduced_bit_for_bit() {
    let dir = scratch("fresh");
    let file = record_walker(&dir, "1");
    let json = dir.join("report.json");
    let out = gelsim()
        .arg("resim")
        .arg(&file)
        .arg("--out")
        .arg(&json)
        .output()
        .unwrap();
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    assert!(all.contains("match bit for bit"), "{all}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let matched = report["matched"].as_object().unwrap();
    let ns = "/walker_floor_lit";
    for topic in ["pose", "leg_span", "applied_field", "body_state", "markers"] {
        assert!(
            matched[&format!("{ns}/{topic}")].as_u64().unwrap() > 0,
            "{topic}: {report}"
        );
    }
    // 1 s at 50 Hz: 51 state samples (t = 0 included).
    assert_eq!(matched[&format!("{ns}/pose")], 51);
    assert_eq!(matched["/tf"], 51);
    assert_eq!(matched["/clock"], 51);
    assert_eq!(report["robots"][0]["drive"], "scripted");
    // The file says the run ran its duration.
    assert_eq!(
        report["notes"],
        serde_json::json!(["the recorded run ended: completed at t = 1.000 s sim"]),
        "{report}"
    );
    assert!(report["mismatch"].is_null());
}

fn light(source: &str, intensity: f64, direction: Option<[f64; 3]>) -> LightCommand {
    LightCommand {
        source: source.into(),
        intensity_w_per_m2: intensity,
        has_direction: direction.is_some(),
        direction: direction.map_or(Vector3::default(), Vector3::from),
        ..LightCommand::default()
    }
}

fn rotating(amplitude_t: f64, kind: u8) -> FieldCommand {
    FieldCommand {
        field: FieldStep {
            kind,
            amplitude_t,
            frequency_hz: 1.0,
            basis_u: Vector3::from([0.0, 0.0, 1.0]),
            basis_v: Vector3::from([1.0, 0.0, 0.0]),
            sense: 1,
            ..FieldStep::default()
        },
        ..FieldCommand::default()
    }
}

/// One command as the node takes it: recorded on its input, converted, applied at the
/// next step, its outcome recorded.
enum Cmd {
    Light(LightCommand),
    Field(FieldCommand),
    Magnetic(MagneticField),
}

/// Record `scene` driven by commands (as `gelsim node` builds and records a robot:
/// Drive::Commanded; observe at t, then take the commands of t, then step).
fn record_commanded(file: &Path, scene: &Scene, steps: usize, commands: &[(usize, Cmd)]) {
    let mut sim = Simulation::from_scene_for(scene, Drive::Commanded).unwrap();
    let ns = "/walker";
    let rates = Rates::default();
    let mut rec = Recorder::create(file).unwrap();
    rec.attach(
        "scene.yaml",
        "application/yaml",
        0.0,
        scene.to_yaml().as_bytes(),
    )
    .unwrap();
    rec.metadata(
        "gelsim",
        gelsim::record::run_metadata(scene, None, &sim, ns, &rates),
    )
    .unwrap();
    let mut robot = RobotRecording::new(&mut rec, ns, &rates).unwrap();
    let mut indices = InputIndices::default();
    for step in 0..=steps {
        robot.observe(&mut rec, &sim, 1.0).unwrap();
        if step == steps {
            break;
        }
        let t = sim.time_s();
        let mut taken = Vec::new();
        for (_, cmd) in commands.iter().filter(|(at, _)| *at == step) {
            let (leaf, command) = match cmd {
                Cmd::Light(m) => {
                    rec.write(&topic(ns, "light"), t, m).unwrap();
                    (
                        "light",
                        convert::light_command(m, WORLD_FRAME, sim.light_direction(&m.source))
                            .map_err(|e| e.to_string()),
                    )
                }
                Cmd::Field(m) => {
                    rec.write(&topic(ns, "field"), t, m).unwrap();
                    (
                        "field",
                        convert::field_command(m, WORLD_FRAME).map_err(|e| e.to_string()),
                    )
                }
                Cmd::Magnetic(m) => {
                    rec.write(&topic(ns, "magnetic_field"), t, m).unwrap();
                    (
                        "magnetic_field",
                        convert::magnetic_field_command(m, WORLD_FRAME).map_err(|e| e.to_string()),
                    )
                }
            };
            taken.push((leaf, command));
        }
        for (leaf, command) in taken {
            let outcome = command.and_then(|c| sim.apply(c).map_err(|e| e.to_string()));
            let index = indices.next(leaf, true);
            let message = outcome_message(ns, t, &topic(ns, leaf), &index, &outcome);
            rec.write(&topic(ns, "command_outcomes"), t, &message)
                .unwrap();
        }
        sim.step().unwrap();
    }
    rec.finish(Ending::Completed, sim.time_s()).unwrap();
}

fn walker_scene() -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(WALKER)).unwrap()
}

fn commands() -> Vec<(usize, Cmd)> {
    vec![
        // Light off (keeps its direction), a new source with no direction (rejected by
        // conversion), a negative intensity (rejected by validation).
        (20, Cmd::Light(light("bottom", 0.0, None))),
        (20, Cmd::Light(light("side", 10.0, None))),
        (40, Cmd::Light(light("bottom", -5.0, Some([0.0, 0.0, 1.0])))),
        (40, Cmd::Light(light("top", 100.0, Some([0.0, 0.0, -1.0])))),
        // A constant field, one in another frame (rejected by conversion), a rotating
        // one, and an unknown kind (rejected).
        (
            60,
            Cmd::Magnetic(MagneticField {
                magnetic_field: Vector3::from([0.0, 0.0, 0.01]),
                ..MagneticField::default()
            }),
        ),
        (
            60,
            Cmd::Magnetic(MagneticField {
                header: Header {
                    frame_id: "odom".into(),
                    ..Header::default()
                },
                magnetic_field: Vector3::from([0.0, 0.01, 0.0]),
                ..MagneticField::default()
            }),
        ),
        (80, Cmd::Field(rotating(0.01, FieldStep::ROTATING))),
        (80, Cmd::Field(rotating(0.01, 9))),
    ]
}

#[test]
fn a_recording_with_accepted_and_rejected_commands_is_reproduced() {
    let dir = scratch("commanded");
    let file = dir.join("commanded.mcap");
    record_commanded(&file, &walker_scene(), 120, &commands());
    let rec = Recording::read(&file).unwrap();
    let report = resim(&rec, None).unwrap();
    assert!(report.reproduced(), "{:?}", report.mismatch);
    let robot = &report.robots[0];
    assert_eq!(robot.drive, "commanded");
    assert_eq!(robot.commands_accepted, 4, "{report:?}");
    assert_eq!(robot.commands_rejected, 4, "{report:?}");
    assert_eq!(report.matched["/walker/command_outcomes"], 8);
    assert_eq!(robot.steps, 120);

    // The CLI says so too.
    let out = gelsim().arg("resim").arg(&file).output().unwrap();
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("8 command(s) re-applied (4 rejected again)"));

    // Without the commands the re-simulation departs at the first step after they land.
    let bare = dir.join("bare.mcap");
    record_commanded(&bare, &walker_scene(), 120, &[]);
    let mut tampered = Recording::read(&file).unwrap();
    let bare_rec = Recording::read(&bare).unwrap();
    tampered.attachments = bare_rec.attachments;
    tampered.messages.retain(|m| {
        !m.topic.ends_with("/command_outcomes")
            && !["/walker/light", "/walker/field", "/walker/magnetic_field"]
                .contains(&m.topic.as_str())
    });
    let report = resim(&tampered, None).unwrap();
    let m = report.mismatch.expect("the commands mattered");
    // Light is off from step 20: the chemistry, then the shape, respond.
    let light_off_ns = (20.0 * walker_scene().solver.dt_s * 1e9).round() as u64;
    assert!(m.log_time_ns > light_off_ns, "{m}");
}

/// Copy `from` to `to` with `edit` applied to every message payload.
fn copy_mcap(from: &Path, to: &Path, mut edit: impl FnMut(&str, u64, &mut Vec<u8>)) {
    let bytes = std::fs::read(from).unwrap();
    let rec = Recording::read(from).unwrap();
    let file = std::fs::File::create(to).unwrap();
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .create(BufWriter::new(file))
        .unwrap();
    for (name, data) in &rec.attachments {
        w.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: name.clone(),
            media_type: "application/yaml".into(),
            data: Cow::Borrowed(data),
        })
        .unwrap();
    }
    for (name, entries) in &rec.metadata {
        w.write_metadata(&mcap::records::Metadata {
            name: name.clone(),
            metadata: entries.clone(),
        })
        .unwrap();
    }
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let mut m = m.unwrap();
        let mut data = m.data.into_owned();
        edit(&m.channel.topic, m.log_time, &mut data);
        m.data = Cow::Owned(data);
        w.write(&m).unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn a_tampered_message_is_the_first_mismatch() {
    let dir = scratch("tampered");
    let file = record_walker(&dir, "0.5");
    let copy = dir.join("tampered.mcap");
    copy_mcap(&file, &copy, |topic, t, data| {
        if topic == "/walker_floor_lit/leg_span" && t == 200_000_000 {
            // The leg span's last byte: a 1-ulp change of the last float.
            let n = data.len();
            data[n - 8] ^= 1;
        }
    });
    // An untampered copy still reproduces (the copy itself changes nothing).
    let plain = dir.join("plain.mcap");
    copy_mcap(&file, &plain, |_, _, _| {});
    let out = gelsim().arg("resim").arg(&plain).output().unwrap();
    assert!(out.status.success(), "{}", text(&out));

    let out = gelsim().arg("resim").arg(&copy).output().unwrap();
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(
        all.contains("first mismatch  /walker_floor_lit/leg_span at t = 0.200000000 s"),
        "{all}"
    );
    assert!(all.contains("NOT reproduced"), "{all}");
}

#[test]
fn a_changed_model_reports_the_first_mismatch_and_the_scene_hash() {
    let dir = scratch("perturbed");
    let file = record_walker(&dir, "0.5");
    let scene = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(WALKER))
        .unwrap()
        .replace("floor: {friction: 5}", "floor: {friction: 4}");
    let changed = dir.join("changed.yaml");
    std::fs::write(&changed, scene).unwrap();
    let json = dir.join("report.json");
    let out = gelsim()
        .arg("resim")
        .arg(&file)
        .arg("--scene")
        .arg(&changed)
        .arg("--out")
        .arg(&json)
        .output()
        .unwrap();
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(all.contains("scene hash differs"), "{all}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let m = &report["mismatch"];
    // The first sample after t = 0 that the friction changes: the pose at the first state
    // instant after contact sliding starts; its field and both values are named.
    assert_eq!(m["channel"], "/walker_floor_lit/pose", "{report}");
    assert!(m["log_time_ns"].as_u64().unwrap() > 0);
    assert!(
        m["field"].as_str().unwrap().starts_with("pose."),
        "{report}"
    );
    assert_ne!(m["recorded"], m["resimulated"]);
}

#[test]
fn a_file_that_is_not_a_gelsim_recording_is_a_clear_error() {
    let dir = scratch("foreign");
    let out = gelsim().args(["resim", "Cargo.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out).contains("is not an MCAP file"), "{}", text(&out));

    // A valid ROS 2 MCAP file without gelsim metadata.
    let file = dir.join("foreign.mcap");
    let mut rec = Recorder::create(&file).unwrap();
    rec.write("/chatter", 0.0, &PoseStamped::default()).unwrap();
    rec.finish(Ending::Completed, 0.0).unwrap();
    let out = gelsim().arg("resim").arg(&file).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("not a gelsim recording: no `gelsim` metadata record"),
        "{}",
        text(&out)
    );
    let out = gelsim()
        .args(["resim", "no/such/file.mcap"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out).contains("cannot read no/such/file.mcap"));
}

#[test]
fn the_shipped_sample_recordings_still_read_and_re_simulate() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings");
    for name in ["walker_floor_lit.mcap", "swimmer_lit.mcap"] {
        let path = root.join(name);
        let size = std::fs::metadata(&path)
            .unwrap_or_else(|e| panic!("recordings/{name}: {e}; run recordings/make.sh"))
            .len();
        assert!(size < 4_000_000, "recordings/{name} is {size} bytes");
        let rec = Recording::read(&path).unwrap();
        assert_eq!(rec.profile, "ros2");
        assert!(rec.truncated.is_none());
        // Every observation payload decodes.
        for m in rec.messages.iter().filter(|m| m.topic.ends_with("/pose")) {
            let _: PoseStamped = from_cdr(&m.data).unwrap();
        }
        let report = resim(&rec, None).unwrap();
        assert!(
            report.reproduced(),
            "stale sample recording recordings/{name}: it no longer re-simulates bit for bit \
             with this build ({}; notes: {:?}). If the model changed on purpose, regenerate the \
             samples with recordings/make.sh (see recordings/README.md) and commit them.",
            report.mismatch.as_ref().unwrap(),
            report.notes
        );
        assert!(report.matched_messages() > 1000, "{report:?}");
        // pose, odom, leg_span, applied_field, body_state, markers, /tf, /clock.
        assert_eq!(report.matched.len(), 8);
    }
}
