//! The `gelsim` binary as a user runs it.

use std::path::Path;
use std::process::Command;

fn gelsim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gelsim"))
}

#[test]
fn run_writes_a_summary_for_a_shipped_scene() {
    let out = std::env::temp_dir().join(format!("gelsim-cli-summary-{}.json", std::process::id()));
    let result = gelsim()
        .args([
            "run",
            "launch_configs/cantilever_elastica.yaml",
            "--duration",
            "0.2",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(
        result.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&result.stderr)
    );
    for line in ["leg span", "real-time factor", "bend curvature", "solver"] {
        assert!(stdout.contains(line), "summary lacks {line}: {stdout}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_file(&out).unwrap();
    // 0.2 s at dt = 1 ms is 200 steps.
    assert_eq!(json["solver"]["steps"], 200);
    assert!((json["sim_time_s"].as_f64().unwrap() - 0.2).abs() < 1e-9);
    assert!(json["real_time_factor"].as_f64().unwrap() > 0.0);
    assert_eq!(json["submodels"]["magnetics"]["active"], true);
    assert_eq!(json["submodels"]["photochemistry"]["active"], false);
    // The field bends the cantilever toward +z within 0.2 s.
    assert!(
        json["final_state"]["limbs"][0]["tip_m"][2]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

#[test]
fn check_reports_submodels_for_every_shipped_scene() {
    for entry in std::fs::read_dir("launch_configs").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let result = gelsim().arg("check").arg(&path).output().unwrap();
        let stdout = String::from_utf8_lossy(&result.stdout);
        assert!(
            result.status.success(),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&result.stderr)
        );
        for name in ["photochemistry", "swelling", "magnetics", "gravity"] {
            assert!(stdout.contains(name), "{}: {stdout}", path.display());
        }
    }
}

#[test]
fn a_bad_scene_stops_before_running_with_the_key_and_range() {
    let dir = std::env::temp_dir().join(format!("gelsim-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.yaml");
    let text = std::fs::read_to_string("launch_configs/cantilever_elastica.yaml")
        .unwrap()
        .replace("segments: 20", "segments: 0");
    std::fs::write(&bad, text).unwrap();
    let result = gelsim().arg("run").arg(&bad).output().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2));
    assert!(
        stderr.contains("robot.segments") && stderr.contains("2000"),
        "{stderr}"
    );
    // Nothing ran: no summary was printed.
    assert!(result.stdout.is_empty());
    assert!(!Path::new("summary.json").exists());
}
