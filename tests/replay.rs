//! `gelsim replay FILE.mcap --rrd OUT.rrd`: the .rrd of a recorded walker run is verified
//! and printed by the real Rerun CLI (PyPI `rerun-sdk`, the version of the `rerun` crate),
//! with the expected entities; the raw recording converts with `rerun mcap convert`, the
//! standard ROS 2 types interpreted (pose, magnetic field, tf).

#[path = "common/process.rs"]
mod process;

use process::{gelsim, text};

#[path = "common/python_env.rs"]
mod python_env;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn scratch(name: &str) -> PathBuf {
    process::scratch("replay", name)
}

/// The Rerun CLI of the same version as the `rerun` crate in Cargo.toml (an .rrd is read
/// by the viewer of its own version).
const RERUN_SDK: &str = "rerun-sdk==0.36.3";
const WALKER: &str = "launch_configs/walker_floor_lit.yaml";
const NS: &str = "walker_floor_lit";

/// A 2 s recording of the lit walker, made once per test binary.
fn walker_recording() -> &'static Path {
    static FILE: OnceLock<PathBuf> = OnceLock::new();
    FILE.get_or_init(|| {
        let file = scratch("recording").join("walker.mcap");
        let out = gelsim()
            .args(["run", WALKER, "--duration", "2", "--record"])
            .arg(&file)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", text(&out));
        file
    })
}

/// The `rerun` CLI of the test venv, with its home and XDG dirs in a scratch folder (it
/// writes analytics ids and config there).
fn rerun(dir: &Path) -> Command {
    let python = python_env::python_with(&[RERUN_SDK]);
    let exe = python.parent().unwrap().join("rerun");
    let home = dir.join("home");
    std::fs::create_dir_all(&home).unwrap();
    let mut c = Command::new(exe);
    c.env("HOME", &home)
        .env("XDG_CONFIG_HOME", home.join("config"))
        .env("XDG_DATA_HOME", home.join("data"))
        .env("XDG_CACHE_HOME", home.join("cache"))
        .env("XDG_STATE_HOME", home.join("state"));
    c
}

fn ok(mut c: Command) -> String {
    let out = c.output().unwrap();
    assert!(out.status.success(), "{c:?} failed:\n{}", text(&out));
    text(&out)
}

/// `rerun <args> <file>` (it must succeed): its output.
fn rerun_on(dir: &Path, args: &[&str], file: &Path) -> String {
    let mut c = rerun(dir);
    c.args(args).arg(file);
    ok(c)
}

/// `gelsim replay <mcap> --rrd <rrd>` (it must succeed): its output.
fn replay_into(mcap: &Path, rrd: &Path) -> String {
    let mut c = gelsim();
    c.arg("replay").arg(mcap).arg("--rrd").arg(rrd);
    ok(c)
}

#[test]
fn replay_writes_an_rrd_that_rerun_verifies_and_prints_with_the_expected_entities() {
    let dir = scratch("rrd");
    let rrd = dir.join("walker.rrd");
    let said = replay_into(walker_recording(), &rrd);
    // 2 s at 50 Hz and 10 Hz, both from t = 0.
    assert!(said.contains("101 state and 21 body frames"), "{said}");
    // Not just a header: ~120 frames of ~20 entities, each a chunk of ≥ 600 B in `rrd print`.
    assert!(rrd.metadata().unwrap().len() > 10_000);

    let verified = rerun_on(&dir, &["rrd", "verify"], &rrd);
    assert!(verified.contains("verified without error"), "{verified}");

    let printed = rerun_on(&dir, &["rrd", "print", "--verbose"], &rrd);
    let world = |leaf: &str| format!("/world/{NS}/{leaf}");
    let plot = |group: &str, leaf: &str| format!("/plots/{group}/{NS}/{leaf}");
    let expected = [
        ("/world".to_string(), "ViewCoordinates"),
        (world("floor"), "Mesh3D"),
        (world("body"), "Boxes3D"),
        (world("centroid"), "Points3D"),
        (world("trajectory"), "LineStrips3D"),
        (world("field"), "Arrows3D"),
        (world("lights/bottom"), "Arrows3D"),
        (plot("span", "leg_m"), "Scalars"),
        (plot("span", "arm_m"), "Scalars"),
        (plot("pose", "x_m"), "Scalars"),
        (plot("pose", "y_m"), "Scalars"),
        (plot("pose", "z_m"), "Scalars"),
        (plot("heading", "heading_rad"), "Scalars"),
        (plot("travelled", "travelled_m"), "Scalars"),
        (plot("field", "x_mt"), "Scalars"),
        (plot("field", "z_mt"), "Scalars"),
        (plot("sp", "mean_sp_fraction"), "Scalars"),
        (plot("curvature", "leg_front"), "Scalars"),
        (plot("light", "bottom"), "Scalars"),
    ];
    for (entity, archetype) in &expected {
        let line = printed
            .lines()
            .find(|l| l.contains(&format!(" - {entity} - ")) && l.contains(archetype));
        assert!(
            line.is_some(),
            "no {archetype} chunk on {entity} in rrd print:\n{printed}"
        );
    }
    // Chunk headers (-vv): the data is indexed by sim_time, and the file carries the
    // default blueprint (its 3D view and 8 plots).
    let headers = rerun_on(&dir, &["rrd", "print", "-vv"], &rrd);
    assert!(
        headers.contains("index_name: sim_time"),
        "no sim_time timeline:\n{headers}"
    );
    assert!(
        headers.contains("archetype: ViewportBlueprint"),
        "no blueprint"
    );
    let views = headers
        .lines()
        .filter(|l| l.contains("index_name: blueprint") && l.contains("archetype: ViewBlueprint"))
        .count();
    assert_eq!(views, 9, "views in the blueprint");
}

#[test]
fn the_raw_recording_converts_with_rerun_mcap_convert_and_interprets_ros2_types() {
    let dir = scratch("convert");
    let rrd = dir.join("converted.rrd");
    let mut convert = rerun(&dir);
    convert
        .args(["mcap", "convert"])
        .arg(walker_recording())
        .arg("-o")
        .arg(&rrd);
    ok(convert);

    rerun_on(&dir, &["rrd", "verify"], &rrd);

    let printed = rerun_on(&dir, &["rrd", "print"], &rrd);
    for (entity, column) in [
        (format!("/{NS}/pose"), "InstancePoses3D:translations"),
        (format!("/{NS}/applied_field"), "Arrows3D:vectors"),
        ("/tf".to_string(), "Transform3D:translation"),
        (
            format!("/{NS}/body_state"),
            "gelsim_msgs.msg.BodyState:message",
        ),
    ] {
        assert!(
            printed
                .lines()
                .any(|l| l.contains(&format!(" - {entity} - ")) && l.contains(column)),
            "no {column} on {entity} in the converted recording:\n{printed}"
        );
    }
}

#[test]
fn replay_of_a_file_that_is_not_mcap_fails_clearly() {
    let dir = scratch("bad");
    let bad = dir.join("not.mcap");
    std::fs::write(&bad, "not an mcap file").unwrap();
    let out = gelsim()
        .arg("replay")
        .arg(&bad)
        .arg("--rrd")
        .arg(dir.join("out.rrd"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(said.contains("is not an MCAP file"), "{said}");

    let missing = gelsim()
        .args(["replay", "no/such/file.mcap", "--rrd", "x.rrd"])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("no/such/file.mcap"));
}

#[test]
fn the_shipped_sample_recordings_replay_into_rrds_that_rerun_verifies() {
    let dir = scratch("samples");
    for (sample, ns, seconds) in [
        ("walker_floor_lit", "walker_floor_lit", "15.000"),
        ("swimmer_lit", "swimmer_lit", "10.000"),
    ] {
        let rrd = dir.join(format!("{sample}.rrd"));
        let mcap = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("recordings/{sample}.mcap"));
        let said = replay_into(&mcap, &rrd);
        assert!(said.contains(&format!("{seconds} s of sim time")), "{said}");
        rerun_on(&dir, &["rrd", "verify"], &rrd);
        let printed = rerun_on(&dir, &["rrd", "print"], &rrd);
        assert!(
            printed.contains(&format!("/world/{ns}/body")),
            "no body of {ns} in {sample}.rrd:\n{printed}"
        );
    }
}

/// Entity paths in `rerun rrd print` output (lines ` … - /path - …`).
fn entities(printed: &str) -> std::collections::BTreeSet<String> {
    printed
        .lines()
        .filter_map(|l| l.split(" - ").nth(1))
        .filter(|p| p.starts_with("/world") || p.starts_with("/plots"))
        .map(str::to_string)
        .collect()
}

#[test]
fn run_rerun_streams_live_what_replay_shows_of_the_same_run() {
    let dir = scratch("live");
    let mcap = dir.join("walker.mcap");
    let live = dir.join("live.rrd");
    let out = gelsim()
        .args(["run", WALKER, "--duration", "1", "--record"])
        .arg(&mcap)
        .arg("--rerun-save")
        .arg(&live)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let replayed = dir.join("replayed.rrd");
    replay_into(&mcap, &replayed);
    let print = |rrd: &Path| rerun_on(&dir, &["rrd", "print"], rrd);
    let (live_entities, replayed_entities) = (entities(&print(&live)), entities(&print(&replayed)));
    assert!(
        live_entities.contains(&format!("/world/{NS}/body")),
        "{live_entities:?}"
    );
    assert_eq!(live_entities, replayed_entities);
}
