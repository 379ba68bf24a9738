//! The `gelsim` binary as a user runs it.

#[path = "common/process.rs"]
mod process;

use process::gelsim;

use std::path::Path;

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

/// The sub-models every run reports at start, each with its state and reason.
const SUBMODELS: [&str; 7] = [
    "photochemistry",
    "swelling",
    "magnetics",
    "gravity",
    "contact",
    "self_contact",
    "fluid",
];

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
        for name in SUBMODELS {
            assert!(stdout.contains(name), "{}: {stdout}", path.display());
        }
        // `solver.integrator: auto` (no shipped scene sets another) resolves to BDF2
        // with its contact-event sub-steps.
        assert!(
            stdout.contains("(bdf2, steps where contacts change cut into 0.25, 0.25, 0.5 of dt)"),
            "{}: {stdout}",
            path.display()
        );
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

/// Every shipped scene validates, runs from the CLI, and reports the sub-models a user
/// would expect it to need (DESIGN.md §5): no fluid in a dry scene, no contact without a
/// floor, no photochemistry without light.
#[test]
fn every_shipped_scene_runs_with_the_submodels_it_needs() {
    // (scene, photochemistry, magnetics, fluid, contact)
    let expected = [
        ("cantilever_elastica", false, true, false, false),
        ("strip_lit", true, false, false, false),
        ("strip_curl_bright", true, false, false, false),
        ("walker_shape_lit", true, true, false, false),
        ("walker_floor_lit", true, true, true, true),
        ("walker_floor_dark", false, true, true, true),
        ("walker_incline_up", true, true, true, true),
        ("walker_incline_down", true, true, true, true),
        ("walker_steering", true, true, true, true),
        ("walker_sp2_transient", true, true, true, true),
        ("swimmer_flat", false, true, true, false),
        ("swimmer_lit", true, true, true, false),
        ("swimmer_phototaxis", true, true, true, false),
        ("swimmer_stiff_wing", false, true, true, false),
    ];
    let mut shipped: Vec<String> = std::fs::read_dir("launch_configs")
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "yaml").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    shipped.sort();
    let mut listed: Vec<String> = expected.iter().map(|e| e.0.to_string()).collect();
    listed.sort();
    assert_eq!(shipped, listed, "every shipped scene is covered here");
    for (name, photo, magnetics, fluid, contact) in expected {
        let path = format!("launch_configs/{name}.yaml");
        let out =
            std::env::temp_dir().join(format!("gelsim-scene-{name}-{}.json", std::process::id()));
        let result = gelsim()
            .args(["run", &path, "--duration", "0.02", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            result.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&result.stderr)
        );
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        std::fs::remove_file(&out).unwrap();
        let active = |m: &str| json["submodels"][m]["active"].as_bool().unwrap();
        assert_eq!(active("photochemistry"), photo, "{name} photochemistry");
        assert_eq!(active("magnetics"), magnetics, "{name} magnetics");
        assert_eq!(active("fluid"), fluid, "{name} fluid");
        assert_eq!(active("contact"), contact, "{name} contact");
        // The sub-model report is printed at start, with a reason for each.
        let stderr = String::from_utf8_lossy(&result.stderr);
        for m in SUBMODELS {
            assert!(
                stderr.contains(m),
                "{name}: start report lacks {m}: {stderr}"
            );
        }
    }
}

/// A `gelsim bench` CSV report: its text, its cells, and the columns the tests read.
struct BenchCsv {
    text: String,
    rows: Vec<Vec<String>>,
    role: usize,
    dt: usize,
    segments: usize,
    tip: usize,
}

impl BenchCsv {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let rows: Vec<Vec<String>> = text
            .lines()
            .map(|l| l.split(',').map(str::to_owned).collect())
            .collect();
        let column = |name: &str| rows[0].iter().position(|h| h == name).unwrap();
        let (role, dt, segments, tip) = (
            column("role"),
            column("dt_s"),
            column("segments"),
            column("tip_err_m"),
        );
        BenchCsv {
            text,
            rows,
            role,
            dt,
            segments,
            tip,
        }
    }

    fn cell(&self, row: usize, column: usize) -> &str {
        &self.rows[row][column]
    }

    fn role(&self, row: usize) -> &str {
        self.cell(row, self.role)
    }

    fn dt(&self, row: usize) -> &str {
        self.cell(row, self.dt)
    }

    fn segments(&self, row: usize) -> &str {
        self.cell(row, self.segments)
    }

    fn tip_err(&self, row: usize) -> f64 {
        self.cell(row, self.tip).parse().unwrap()
    }
}

/// `gelsim bench` on the shipped cantilever over 0.02 s with `grid` options, its report
/// written to `dir`.
fn bench_cantilever(dir: &std::path::Path, grid: &[&str]) -> std::process::Output {
    gelsim()
        .args([
            "bench",
            "launch_configs/cantilever_elastica.yaml",
            "--duration",
            "0.02",
        ])
        .args(grid)
        .arg("--out-dir")
        .arg(dir)
        .output()
        .unwrap()
}

#[test]
fn bench_compares_each_run_with_the_reference_and_writes_the_report() {
    let dir = std::env::temp_dir().join(format!("gelsim-cli-bench-{}", std::process::id()));
    // The cantilever's reference is dt/8 = 0.125 ms at 4 × 20 segments: a grid point at
    // that very setting must reproduce it exactly, a coarse one must not.
    let result = bench_cantilever(&dir, &["--dt", "0.000125", "--segments", "5,80"]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(
        result.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&result.stderr)
    );
    assert!(stdout.contains("| dt (ms) | segments |"), "{stdout}");
    let csv = BenchCsv::read(&dir.join("cantilever_elastica.csv"));
    assert_eq!(csv.rows.len(), 6, "{}", csv.text);
    assert_eq!((csv.role(1), csv.segments(1)), ("reference", "80"));
    assert_eq!(csv.cell(1, csv.tip), "", "the reference has no error");
    // The reference coarsened once in each resolution (no layers: no chemistry here),
    // each measured against it.
    assert_eq!(
        (csv.role(2), csv.dt(2), csv.segments(2)),
        ("reference_check_step_doubled", "0.00025", "80")
    );
    assert_eq!(
        (csv.role(3), csv.dt(3), csv.segments(3)),
        ("reference_check_segments_halved", "0.000125", "40")
    );
    assert!(csv.tip_err(2) > 0.0 && csv.tip_err(3) > 0.0);
    assert!(stdout.contains("Reference check: the reference coarsened once moves by"));
    assert_eq!((csv.segments(4), csv.tip_err(4) > 1e-9), ("5", true));
    assert_eq!((csv.segments(5), csv.tip_err(5)), ("80", 0.0));
    let svg = std::fs::read_to_string(dir.join("cantilever_elastica.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<circle").count() >= 2);
    // The report names the fastest run within the 2 % bound: the 5-segment run is 4.2 %
    // off in the leg-span amplitude (second order in the segments from 80), the run at
    // the reference's setting 0 %.
    assert!(
        stdout.contains("1 of 2 runs; the fastest is dt 0.125 ms, 80 segments"),
        "{stdout}"
    );
    let markdown = std::fs::read_to_string(dir.join("cantilever_elastica.md")).unwrap();
    assert!(markdown.contains("Within 2 %"), "{markdown}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bench_measures_against_the_reference_it_is_given() {
    let dir = std::env::temp_dir().join(format!("gelsim-cli-bench-ref-{}", std::process::id()));
    let run = |reference: &str| {
        bench_cantilever(
            &dir,
            &[
                "--dt",
                "0.00025",
                "--segments",
                "40",
                "--reference",
                reference,
            ],
        )
    };
    let result = run("0.00025,40,40");
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let csv = BenchCsv::read(&dir.join("cantilever_elastica.csv"));
    assert_eq!(
        (csv.role(1), csv.dt(1), csv.segments(1)),
        ("reference", "0.00025", "40")
    );
    // Its checks follow it, and the grid point at its very setting reproduces it.
    assert_eq!((csv.dt(2), csv.segments(2)), ("0.0005", "40"));
    assert_eq!((csv.dt(3), csv.segments(3)), ("0.00025", "20"));
    assert_eq!(csv.tip_err(4), 0.0, "{}", csv.text);
    std::fs::remove_dir_all(&dir).unwrap();
    // A count that is not whole is refused before anything runs, naming the value.
    let bad = run("0.00025,2.5,40");
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success());
    assert!(
        stderr.contains("--reference segments = 2.5: must be a whole number >= 1"),
        "{stderr}"
    );
    let bad = bench_cantilever(&dir, &["--within", "0"]);
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success());
    assert!(
        stderr.contains("--within = 0: must be a positive percentage"),
        "{stderr}"
    );
    // A step the scene refuses names the run and the flags it came from, and nothing
    // is written.
    let bad = bench_cantilever(&dir, &["--dt", "2"]);
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success());
    assert!(
        stderr.contains("the run at dt 2 s, 10 segments, 40 layers (from --dt, --segments")
            && stderr.contains("solver.dt_s = 2: must be in (1e-7, 1] s"),
        "{stderr}"
    );
    assert!(
        !dir.exists(),
        "nothing is written before the grid is checked"
    );
}

/// `--trace` writes one row per interval from t = 0, with every limb's tip after the
/// shared columns.
#[test]
fn trace_has_a_row_per_interval_and_each_limbs_tip() {
    let dir = std::env::temp_dir().join(format!("gelsim-cli-trace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (trace, summary) = (dir.join("trace.csv"), dir.join("summary.json"));
    let result = gelsim()
        .args([
            "run",
            "launch_configs/walker_floor_lit.yaml",
            "--duration",
            "0.2",
        ])
        .args(["--trace-interval", "0.05", "--trace"])
        .arg(&trace)
        .arg("--out")
        .arg(&summary)
        .output()
        .unwrap();
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let text = std::fs::read_to_string(&trace).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    let header = &rows[0];
    assert_eq!(header[0], "time_s");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let limbs = json["final_state"]["limbs"].as_array().unwrap();
    assert_eq!(limbs.len(), 4);
    // Five rows, each at the first 4 ms step at or after 0, 0.05, ..., 0.2 s (to the
    // rounding of the summed steps), each as wide as the header.
    let times: Vec<f64> = rows[1..].iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(times.len(), 5, "{text}");
    for (t, due) in times.iter().zip([0.0, 0.05, 0.1, 0.15, 0.2]) {
        assert!(
            *t > due - 1e-9 && *t < due + 0.004,
            "row at {t} s for {due} s"
        );
    }
    assert!(rows.iter().all(|r| r.len() == header.len()), "{text}");
    // The last row's tips are the summary's final tips (to the last bit but one: the
    // JSON reader's float parsing is not correctly rounded).
    let last = rows.last().unwrap();
    for limb in limbs {
        let name = limb["name"].as_str().unwrap();
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let column = format!("tip_{name}_{axis}_m");
            let at = header.iter().position(|h| *h == column).expect(&column);
            let value: f64 = last[at].parse().unwrap();
            let expected = limb["tip_m"][k].as_f64().unwrap();
            assert!(
                (value - expected).abs() <= 2.0 * f64::EPSILON * expected.abs(),
                "{column}: {value} against {expected}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
