//! `gelsim sweep`: one run per combination of values, each the run `gelsim run --set`
//! makes; a combination that does not fit stops it before anything runs; a run that
//! fails costs only its row; an interrupted one keeps the rows of the runs done.

#[path = "common/process.rs"]
mod process;

use process::{finish, gelsim, scratch, send, text};
use serde_json::Value;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Stdio;
use std::time::Duration;

const WALKER: &str = "launch_configs/walker_floor_lit.yaml";
const CANTILEVER: &str = "launch_configs/cantilever_elastica.yaml";

/// The CSV as a header and rows of cells (no cell these tests read holds a comma, so
/// none is quoted).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text
        .lines()
        .map(|l| l.split(',').map(String::from).collect());
    (lines.next().unwrap(), lines.collect())
}

/// `gelsim sweep` of the cantilever with `args`, which must exit 2; its stderr.
fn failing_sweep(args: &[&str]) -> String {
    let result = gelsim()
        .args(["sweep", CANTILEVER])
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr).into_owned();
    assert_eq!(result.status.code(), Some(2), "{stderr}");
    stderr
}

fn sweep_walker(out: &Path, jobs: &str) {
    let result = gelsim()
        .args(["sweep", WALKER, "--duration", "1", "--jobs", jobs])
        .args(["--vary", "field.frequency_hz=[0.5, 0.7]"])
        .args(["--set", "field.amplitude_t=0.016", "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(result.status.success(), "{}", text(&result));
}

/// Each row is the run `gelsim run --set` makes with that row's values (the same final
/// centroid), and the rows do not depend on how many run at a time.
#[test]
fn each_row_is_the_run_of_its_values_whatever_the_jobs() {
    let dir = scratch("sweep", "rows");
    let (two, one) = (dir.join("two.csv"), dir.join("one.csv"));
    sweep_walker(&two, "2");
    sweep_walker(&one, "1");
    let (header, rows) = read_csv(&two);
    assert_eq!(header[0], "field.frequency_hz");
    assert_eq!(rows.len(), 2);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    // Every column but the timing is the same on one thread and on two.
    let timing = ["real_time_factor", "wall_s", "cpu_s"].map(column);
    let (_, rows_one) = read_csv(&one);
    for (a, b) in rows.iter().zip(&rows_one) {
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                timing.contains(&k) || x == y,
                "{}: {x} against {y}",
                header[k]
            );
        }
    }
    for (row, frequency) in rows.iter().zip(["0.5", "0.7"]) {
        assert_eq!(row[0], frequency);
        assert_eq!(row[column("error")], "");
        let summary = dir.join(format!("run_{frequency}.json"));
        let run = gelsim()
            .args(["run", WALKER, "--duration", "1"])
            .args(["--set", "field.amplitude_t=0.016"])
            .args(["--set", &format!("field.frequency_hz={frequency}"), "--out"])
            .arg(&summary)
            .output()
            .unwrap();
        assert!(run.status.success(), "{}", text(&run));
        let json: Value =
            serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let swept: f64 = row[column(&format!("final_{axis}_m"))].parse().unwrap();
            let ran = json["final_state"]["centroid_m"][k].as_f64().unwrap();
            // The same bits, up to the JSON reader's float parsing (not correctly
            // rounded: within an ulp or two).
            assert!(
                (swept - ran).abs() <= 2.0 * f64::EPSILON * ran.abs(),
                "{frequency} Hz, {axis}: sweep {swept}, run {ran}"
            );
        }
    }
    let speeds: Vec<f64> = rows
        .iter()
        .map(|r| r[column("mean_speed_m_per_s")].parse().unwrap())
        .collect();
    assert_ne!(speeds[0], speeds[1], "the swept value changed the run");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A value that does not fit stops the sweep before any run, naming the run it is in;
/// a list that is not one is refused by the command line.
#[test]
fn a_combination_that_does_not_fit_stops_the_sweep_before_it_runs() {
    let dir = scratch("sweep", "bad");
    let out = dir.join("never.csv");
    let out_arg = out.to_str().unwrap();
    let stderr = failing_sweep(&["--vary", "solver.dt_s=[0.001, -1]", "--out", out_arg]);
    assert!(
        stderr.contains("solver.dt_s = -1: must be in (1e-7, 1] s (in the run solver.dt_s=-1)"),
        "{stderr}"
    );
    assert!(!stderr.contains("run 1 of"), "{stderr}");
    assert!(!out.exists());
    // A choice of sub-models that contradicts the scene (fluid on, but the cantilever is
    // dry) is found before anything runs too, though the schema allows it.
    let stderr = failing_sweep(&["--vary", "models.fluid=[auto, on]", "--out", out_arg]);
    assert!(
        stderr.contains("models.fluid = on needs a fluid") && stderr.contains("models.fluid=on"),
        "{stderr}"
    );
    assert!(!stderr.contains("run 1 of"), "{stderr}");
    assert!(!out.exists());
    let stderr = failing_sweep(&["--vary", "solver.dt_s=0.001"]);
    assert!(
        stderr.contains("the values are a YAML list, as in solver.dt_s=[0.3, 0.5, 0.7]"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A run that diverges fails its row only: the other runs and the CSV are kept, and the
/// sweep then exits 2 saying how many failed. (A shear modulus of 1e308 Pa overflows the
/// first step: tests/divergence_guard.rs.)
#[test]
fn a_run_that_fails_costs_only_its_row() {
    let dir = scratch("sweep", "failed");
    let out = dir.join("sweep.csv");
    let stderr = failing_sweep(&[
        "--duration",
        "0.05",
        "--vary",
        "material.shear_modulus_pa=[2000, 1e308]",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        stderr.contains("error: 1 of 2 runs failed (see their rows)"),
        "{stderr}"
    );
    let (header, rows) = read_csv(&out);
    let error = header.iter().position(|h| h == "error").unwrap();
    let tip_x = header.iter().position(|h| h == "final_x_m").unwrap();
    assert_eq!(rows[0][error], "");
    assert!(rows[0][tip_x].parse::<f64>().unwrap().is_finite());
    assert!(
        rows[1][error].starts_with("diverged at step 1"),
        "{:?}",
        rows[1]
    );
    assert!(rows[1][tip_x].is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A swept `duration_s` is each run's own duration when `--duration` is not given.
#[test]
fn a_swept_duration_is_each_runs_own() {
    let dir = scratch("sweep", "duration");
    let out = dir.join("sweep.csv");
    let result = gelsim()
        .args([
            "sweep",
            CANTILEVER,
            "--vary",
            "duration_s=[0.02, 0.04]",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(result.status.success(), "{}", text(&result));
    let (header, rows) = read_csv(&out);
    let x = header.iter().position(|h| h == "final_x_m").unwrap();
    assert_ne!(rows[0][x], rows[1][x], "both ran the same time: {rows:?}");
    assert!(
        text(&result).contains("runs of its scene's duration_s"),
        "{}",
        text(&result)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A cell of the one-run sweep of the cantilever over 0.05 s measured from `from` s.
fn cantilever_measured_from(from: &str, dir: &Path) -> impl Fn(&str) -> f64 {
    let out = dir.join(format!("sweep-from-{from}.csv"));
    let result = gelsim()
        .args(["sweep", CANTILEVER, "--duration", "0.05", "--from", from])
        .args(["--vary", "robot.segments=[20]", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(result.status.success(), "{}", text(&result));
    let (header, rows) = read_csv(&out);
    move |name: &str| {
        rows[0][header.iter().position(|h| h == name).unwrap()]
            .parse()
            .unwrap()
    }
}

/// The first four columns (time, centroid) of every row of the cantilever's trace over
/// 0.05 s, a row every `interval` s.
fn cantilever_trace(interval: &str, dir: &Path) -> Vec<[f64; 4]> {
    let trace = dir.join(format!("trace-{interval}.csv"));
    let run = gelsim()
        .args([
            "run",
            CANTILEVER,
            "--duration",
            "0.05",
            "--trace-interval",
            interval,
        ])
        .arg("--trace")
        .arg(&trace)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", text(&run));
    std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let cells: Vec<f64> = l.split(',').take(4).map(|c| c.parse().unwrap()).collect();
            [cells[0], cells[1], cells[2], cells[3]]
        })
        .collect()
}

/// `--from` sets where every run's measuring window starts: from 0, the mean velocity is
/// the whole run's displacement over its duration (the initial state included), and a
/// window past the run's end is refused before anything runs.
#[test]
fn the_window_starts_where_from_says() {
    let dir = scratch("sweep", "from");
    let cell = cantilever_measured_from("0", &dir);
    let first_row = cantilever_trace("0.1", &dir)[0];
    assert_eq!(first_row[0], 0.0);
    // Over 0.05 s the centroid rises ≈ 0.66 mm. The two agree to rounding: the sim
    // clock's sum of 50 steps differs from 0.05 s by a few ulps, the division and the
    // product add a few more (3 ulps, 6.5e-16, measured); 1e-14 is tens of ulps.
    let moved = cell("final_z_m") - first_row[3];
    assert!(moved.abs() > 1e-6, "{moved}");
    let from_speed = cell("mean_vz_m_per_s") * 0.05;
    assert!(
        (from_speed - moved).abs() <= 1e-14 * moved.abs(),
        "{from_speed} against {moved}"
    );
    let stderr = failing_sweep(&[
        "--duration",
        "0.05",
        "--from",
        "0.05",
        "--vary",
        "robot.segments=[20]",
    ]);
    assert!(
        stderr.contains(
            "--from = 0.05: must be in [0, 0.0495] s, so that the window holds at least one \
             step (dt 0.001 s) of the 0.05 s run"
        ),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A window that starts between two steps is measured from its first sample (the step
/// nearest its start), and the velocity is over the time from that sample to the end:
/// from 0.0493 s of a 0.05 s run at 1 ms steps, the last step's displacement over 1 ms
/// (dividing by the 0.7 ms the flag names would make it 1/0.7 as large).
#[test]
fn a_window_between_steps_is_timed_from_its_first_sample() {
    let dir = scratch("sweep", "between");
    let vz = cantilever_measured_from("0.0493", &dir)("mean_vz_m_per_s");
    let rows = cantilever_trace("0.001", &dir);
    let (before, last) = (rows[rows.len() - 2], rows[rows.len() - 1]);
    // The two rows are the last two steps: the clock's sums of 49 and 50 steps of 1 ms
    // differ from 0.049 and 0.05 s by a few ulps (1e-17 s), far inside 1e-12.
    assert!((last[0] - 0.05).abs() < 1e-12 && (before[0] - 0.049).abs() < 1e-12);
    let expected = (last[3] - before[3]) / (last[0] - before[0]);
    // The same states at the same times (the trace writes round-trip digits), the same
    // arithmetic: equal to the bit.
    assert_eq!(vz, expected);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Each row is in the CSV as soon as its run is done: a sweep stopped by Ctrl-C (SIGINT)
/// in its second run leaves the header and the first run's row.
#[test]
fn an_interrupted_sweep_keeps_the_rows_of_the_runs_done() {
    let dir = scratch("sweep", "interrupted");
    let out = dir.join("sweep.csv");
    // The first run is 1000 steps; the second, 1e6 steps, is still going when stopped.
    let mut child = gelsim()
        .args(["sweep", CANTILEVER, "--duration", "1", "--jobs", "1"])
        .args(["--vary", "solver.dt_s=[0.001, 0.000001]", "--out"])
        .arg(&out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut log = String::new();
    for line in BufReader::new(child.stderr.take().unwrap()).lines() {
        let line = line.unwrap();
        log.push_str(&line);
        log.push('\n');
        if line.contains("run 1 of 2") {
            break;
        }
    }
    assert!(
        log.contains("run 1 of 2 (solver.dt_s=0.001): real-time factor"),
        "{log}"
    );
    send(&child, libc::SIGINT);
    let status = finish(child, "the interrupted sweep", Duration::from_secs(30));
    assert!(!status.success(), "the sweep was stopped");
    let (header, rows) = read_csv(&out);
    assert_eq!(header[0], "solver.dt_s");
    assert_eq!(rows.len(), 1, "{rows:?}");
    assert_eq!(rows[0][0], "0.001");
    let error = header.iter().position(|h| h == "error").unwrap();
    assert_eq!(rows[0][error], "");
    std::fs::remove_dir_all(&dir).unwrap();
}
