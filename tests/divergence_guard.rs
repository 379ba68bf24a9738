//! Run-time divergence guard (issue 7, item 4): a run that blows up stops with an error
//! naming the step and the quantity, its MCAP recording is finished and readable, and no
//! message in it holds a NaN or infinity.
//!
//! The trigger is honest: the scene validator bounds a shear modulus only below (> 0), and
//! 1e308 Pa makes the wire-direction modulus G(3 + 4γ) overflow f64, so the first step's
//! incremental potential is inf·0 = NaN. (BE with Newton and a line search on Φ, the
//! model's scheme, does not blow up from large steps or strong loads within the scene
//! ranges: see tests/stability.rs.)

#[path = "common/process.rs"]
mod process;

use gelsim::record::read::Recording;
use gelsim::ros::cdr::from_cdr;
use gelsim::ros::messages::{
    BodyState, Clock, DiagnosticArray, LegSpan, MagneticField, MarkerArray, Odometry, PoseStamped,
    TFMessage,
};
use gelsim::scene::Scene;
use gelsim::sim::{SimError, Simulation};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_norway::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The shipped lit walker with an overflowing modulus: walkers have arms, so no message
/// field is NaN by convention (a strip's arm span is).
fn overflowing_walker() -> String {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/launch_configs/walker_floor_lit.yaml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    text.replace(
        "preset: sp1_walker",
        "preset: sp1_walker\n  shear_modulus_pa: 1e308",
    )
}

fn scratch(name: &str) -> PathBuf {
    process::scratch("guard", name)
}

/// `gelsim COMMAND <dir>/overflow.yaml ARGS…` on the overflowing walker: it must exit
/// with 2; its stderr.
fn fails_on_the_overflowing_walker(dir: &Path, command: &str, args: &[&str]) -> String {
    let scene = dir.join("overflow.yaml");
    std::fs::write(&scene, overflowing_walker()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gelsim"))
        .arg(command)
        .arg(&scene)
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    stderr
}

#[test]
fn the_simulation_stops_at_the_first_non_finite_quantity() {
    let scene = Scene::from_yaml_str(&overflowing_walker()).unwrap();
    let mut sim = Simulation::from_scene(&scene).unwrap();
    let err = sim.run_until(1.0, |_| {}).unwrap_err();
    let SimError::Diverged { step, quantity, .. } = &err else {
        panic!("not a divergence: {err}");
    };
    assert_eq!(*step, 1);
    assert!(quantity.contains("Newton residual"), "{err}");
    let text = err.to_string();
    assert!(
        text.starts_with("diverged at step 1 (t = 0.004 s)"),
        "{text}"
    );
    // The state kept is the last finite iterate: what an adapter may still observe.
    assert_eq!(sim.observe().first_non_finite(), None);
}

/// Every float of a decoded message, depth first.
fn floats(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Number(n) => out.extend(n.as_f64()),
        Value::Sequence(s) => s.iter().for_each(|x| floats(x, out)),
        Value::Mapping(m) => m.values().for_each(|x| floats(x, out)),
        Value::Tagged(t) => floats(&t.value, out),
        _ => {}
    }
}

fn decoded_floats<M: DeserializeOwned + Serialize>(data: &[u8]) -> Vec<f64> {
    let msg: M = from_cdr(data).expect("decodes");
    let mut out = Vec::new();
    floats(&serde_norway::to_value(&msg).unwrap(), &mut out);
    out
}

#[test]
fn a_diverged_recorded_run_fails_naming_step_and_quantity_and_keeps_a_clean_file() {
    let dir = scratch("run");
    let file = dir.join("overflow.mcap");
    let summary = dir.join("summary.json");
    let (file_arg, summary_arg) = (file.to_str().unwrap(), summary.to_str().unwrap());
    let stderr = fails_on_the_overflowing_walker(
        &dir,
        "run",
        &[
            "--duration",
            "1",
            "--record",
            file_arg,
            "--out",
            summary_arg,
        ],
    );
    assert!(
        stderr.contains("error: diverged at step 1 (t = 0.004 s): the Newton residual"),
        "{stderr}"
    );
    assert!(!summary.exists(), "no summary of a failed run");

    // Finished (the summary section is there, not a crash-truncated file) and readable.
    let rec = Recording::read(&file).unwrap();
    assert_eq!(rec.truncated, None);
    assert!(rec.attachment("scene.yaml").is_some());
    // It says how the run ended: a reader tells it from a run cut short on purpose.
    let end = rec.metadata_named("gelsim_end").next().expect("gelsim_end");
    assert_eq!(end["outcome"], "diverged");
    assert!(end["error"].starts_with("diverged at step 1"), "{end:?}");
    assert_eq!(rec.channels.len(), 13, "every topic declared");
    // It holds what was observed before the blow-up (t = 0, the only finite state), on
    // every state topic, and nothing after.
    for topic in [
        "pose",
        "odom",
        "leg_span",
        "body_state",
        "markers",
        "applied_field",
    ] {
        let topic = format!("/overflow/{topic}");
        assert!(rec.messages.iter().any(|m| m.topic == topic), "{topic}");
    }
    assert!(rec.messages.iter().all(|m| m.log_time_ns == 0));
    // No NaN or infinity in any float of any message.
    for m in &rec.messages {
        let ty = &rec.channel(&m.topic).unwrap().type_name;
        let values = match ty.as_str() {
            "geometry_msgs/msg/PoseStamped" => decoded_floats::<PoseStamped>(&m.data),
            "nav_msgs/msg/Odometry" => decoded_floats::<Odometry>(&m.data),
            "gelsim_msgs/msg/LegSpan" => decoded_floats::<LegSpan>(&m.data),
            "gelsim_msgs/msg/BodyState" => decoded_floats::<BodyState>(&m.data),
            "visualization_msgs/msg/MarkerArray" => decoded_floats::<MarkerArray>(&m.data),
            "sensor_msgs/msg/MagneticField" => decoded_floats::<MagneticField>(&m.data),
            "tf2_msgs/msg/TFMessage" => decoded_floats::<TFMessage>(&m.data),
            "rosgraph_msgs/msg/Clock" => decoded_floats::<Clock>(&m.data),
            "diagnostic_msgs/msg/DiagnosticArray" => decoded_floats::<DiagnosticArray>(&m.data),
            other => panic!("unexpected type {other} on {}", m.topic),
        };
        assert!(!values.is_empty() || ty.contains("Diagnostic") || ty.contains("Clock"));
        assert!(
            values.iter().all(|x| x.is_finite()),
            "{}: {values:?}",
            m.topic
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A paced node whose robot diverges stops with the divergence, naming the robot, and
/// its recording is finished saying `diverged` (as a `gelsim run` recording does).
#[test]
fn a_diverged_node_finishes_its_recording_saying_so() {
    let dir = scratch("node");
    let file = dir.join("node.mcap");
    // Domains 230–232: apart from the other tests' (tests/record.rs takes 220–229).
    let domain = (230 + std::process::id() % 3).to_string();
    let stderr = fails_on_the_overflowing_walker(
        &dir,
        "node",
        &[
            "--rate",
            "max",
            "--duration",
            "1",
            "--domain-id",
            &domain,
            "--record",
            file.to_str().unwrap(),
        ],
    );
    assert!(
        stderr.contains("error: robot /overflow: diverged at step 1"),
        "{stderr}"
    );
    let rec = Recording::read(&file).unwrap();
    assert_eq!(rec.truncated, None);
    let end = rec.metadata_named("gelsim_end").next().expect("gelsim_end");
    assert_eq!(end["outcome"], "diverged", "{end:?}");
    assert!(
        end["error"].starts_with("robot /overflow: diverged at step 1"),
        "{end:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
