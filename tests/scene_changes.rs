//! `--set KEY=VALUE`: a run, check or recording of a shipped scene with some keys changed,
//! and the errors of a change that does not fit.

#[path = "common/process.rs"]
mod process;

use gelsim::record::read::Recording;
use gelsim::scene::{Override, Scene};
use process::{gelsim, scratch, text};
use serde_json::Value;
use std::path::Path;

const WALKER: &str = "launch_configs/walker_floor_lit.yaml";

fn changes(list: &[&str]) -> Vec<Override> {
    list.iter().map(|c| c.parse().unwrap()).collect()
}

/// A change goes through the YAML document, not the text: every shipped scene, changed
/// to what it already says, is the scene loaded as written.
#[test]
fn a_change_to_the_same_value_gives_the_scene_as_written() {
    for entry in std::fs::read_dir("launch_configs").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let plain = Scene::load(&path).unwrap();
        let same = format!("duration_s={}", plain.duration_s);
        let changed = Scene::load_with(&path, &changes(&[&same])).unwrap();
        assert_eq!(changed, plain, "{}", path.display());
    }
    // A real change is one: the walker at 8 ms and 3 pieces per limb.
    let path = Path::new(WALKER);
    let coarse = Scene::load_with(
        path,
        &changes(&["solver.dt_s=0.008", "robot.segments_per_limb=3"]),
    )
    .unwrap();
    assert_eq!(coarse.solver.dt_s, 0.008);
    assert_eq!(coarse.robot.piece_count(), 13);
    // Later changes win.
    let last = Scene::load_with(path, &changes(&["solver.dt_s=0.008", "solver.dt_s=0.002"]));
    assert_eq!(last.unwrap().solver.dt_s, 0.002);
}

/// `gelsim run --set` runs the changed scene, says so at start and in its summary, and
/// records the changed scene, which `gelsim resim` then reproduces bit for bit.
#[test]
fn a_changed_run_is_reported_recorded_and_reproduced() {
    let dir = scratch("scene-changes", "run");
    let (file, summary) = (dir.join("run.mcap"), dir.join("summary.json"));
    let out = gelsim()
        .args(["run", WALKER, "--duration", "0.2"])
        .args([
            "--set",
            "solver.dt_s=0.002",
            "--set",
            "lights[0].intensity_mw_per_cm2=48",
        ])
        .arg("--record")
        .arg(&file)
        .arg("--out")
        .arg(&summary)
        .output()
        .unwrap();
    let log = text(&out);
    assert!(out.status.success(), "{log}");
    assert!(
        log.contains(
            "(changed by solver.dt_s=0.002, lights[0].intensity_mw_per_cm2=48): 0.2 s of \
             sim time, dt 0.002 s"
        ),
        "{log}"
    );
    let json: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(
        json["scene_changes"],
        serde_json::json!(["solver.dt_s=0.002", "lights[0].intensity_mw_per_cm2=48"])
    );
    // 0.2 s at 2 ms (the shipped 4 ms would take 50), none of them cut at a contact
    // event of the standing walker.
    assert_eq!(json["solver"]["steps"], 100, "{json}");

    let rec = Recording::read(&file).unwrap();
    let attached = String::from_utf8(rec.attachment("scene.yaml").unwrap().to_vec()).unwrap();
    assert!(
        attached.starts_with(&format!(
            "# {WALKER} changed by solver.dt_s=0.002, lights[0].intensity_mw_per_cm2=48\n"
        )),
        "{attached}"
    );
    let scene = Scene::from_yaml_str(&attached).unwrap();
    assert_eq!(scene.solver.dt_s, 0.002);
    // 48 mW/cm² is 480 W/m² in the normalised scene.
    assert_eq!(scene.lights[0].intensity_w_per_m2(), 480.0);
    let meta = rec.metadata_named("gelsim").next().unwrap();
    assert_eq!(
        meta["scene_changes"],
        "solver.dt_s=0.002, lights[0].intensity_mw_per_cm2=48"
    );
    let resim = gelsim().arg("resim").arg(&file).output().unwrap();
    assert!(resim.status.success(), "{}", text(&resim));
    assert!(
        text(&resim).contains("match bit for bit"),
        "{}",
        text(&resim)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A change that does not fit stops the command before anything runs (no sub-model
/// report, no recording file), with exit 2 and a message naming the change and what is
/// wrong: a value out of range, a key the schema lacks, a list index past its end, a
/// change that is not KEY=VALUE.
#[test]
fn a_change_that_does_not_fit_stops_before_anything_runs() {
    let dir = scratch("scene-changes", "bad");
    let file = dir.join("never.mcap");
    for (change, expected) in [
        (
            "solver.dt_s=-1",
            format!("error: {WALKER}: solver.dt_s = -1: must be in (1e-7, 1] s"),
        ),
        (
            "solver.dt=0.008",
            format!("error: {WALKER}: solver: unknown field `dt`, expected one of `dt_s`"),
        ),
        (
            "lights[1].intensity_mw_per_cm2=5",
            format!(
                "error: {WALKER}: the change lights[1].intensity_mw_per_cm2=5: lights has \
                 no index 1 (indices 0 to 0)"
            ),
        ),
        (
            "solver.dt_s",
            "error: invalid value 'solver.dt_s' for '--set <KEY=VALUE>': expected \
             KEY=VALUE, e.g. solver.dt_s=0.008"
                .to_string(),
        ),
    ] {
        let out = gelsim()
            .args(["run", WALKER, "--set", change, "--record"])
            .arg(&file)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{change}: {stderr}");
        assert!(stderr.starts_with(&expected), "{change}: {stderr}");
        assert!(!stderr.contains("sub-models"), "{change}: {stderr}");
        assert!(!file.exists(), "{change}");
    }
    // A value of the wrong type names its key, as in the file; a file's own error is
    // not blamed on a change that does not touch it.
    let out = gelsim()
        .args(["check", WALKER, "--set", "solver.dt_s=abc"])
        .output()
        .unwrap();
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim_end(),
        format!(
            "error: {WALKER}: solver.dt_s: invalid type: string \"abc\", expected f64, in \
             the scene as changed by solver.dt_s=abc"
        )
    );
    let broken = dir.join("broken.yaml");
    std::fs::write(&broken, "name: x\nduration_s: abc\n").unwrap();
    let out = gelsim()
        .arg("check")
        .arg(&broken)
        .args(["--set", "name=y"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("duration_s: invalid type: string \"abc\", expected f64 at line 2"),
        "{stderr}"
    );
    assert!(!stderr.contains("changed by"), "{stderr}");
    // `check`, `bench`, `serve` and `node` take the same changes.
    for command in [
        &["check", WALKER][..],
        &["bench", WALKER],
        &["serve", WALKER],
        &["node", WALKER, "--no-record"],
    ] {
        let out = gelsim()
            .args(command)
            .args(["--set", "solver.dt_s=-1"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{command:?}: {stderr}");
        assert!(
            stderr.contains("solver.dt_s = -1: must be in (1e-7, 1] s"),
            "{command:?}: {stderr}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The node runs the changed scene and says so; its recording attaches the scene as it
/// ran, changes included.
#[test]
fn a_node_runs_the_changed_scene_and_says_so() {
    let dir = scratch("scene-changes", "node");
    let file = dir.join("node.mcap");
    // A DDS domain of its own: tests/ros_node.rs has 1–90, node_ipc 91–99, the peer
    // self-test 100–219, record 220–229.
    let domain = (230 + std::process::id() % 3).to_string();
    let out = gelsim()
        .args(["node", WALKER, "--rate", "max", "--duration", "0.1"])
        .args([
            "--domain-id",
            &domain,
            "--set",
            "solver.dt_s=0.002",
            "--record",
        ])
        .arg(&file)
        .output()
        .unwrap();
    let log = text(&out);
    assert!(out.status.success(), "{log}");
    assert!(
        log.contains(&format!("{WALKER}: changed by solver.dt_s=0.002")),
        "{log}"
    );
    let rec = Recording::read(&file).unwrap();
    let attached = rec.attachment("scene.yaml").unwrap();
    let scene = Scene::from_yaml_str(std::str::from_utf8(attached).unwrap()).unwrap();
    assert_eq!(scene.solver.dt_s, 0.002);
    std::fs::remove_dir_all(&dir).unwrap();
}
