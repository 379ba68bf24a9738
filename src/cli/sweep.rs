//! `gelsim sweep SCENE --vary KEY=[V1, V2, …]…`: one run per combination of the values,
//! a table on stdout and, with `--out`, a CSV.

use super::output::LateFile;
use super::progress::{Planned, while_reporting};
use crate::bench::sweep::{Axis, Span, check_axes, combinations, measure_each};
use crate::bench::{Run, Setting};
use crate::scene::{Override, Scene, SceneSource, listed};
use crate::sim::submodels::SubModels;
use std::error::Error;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{Seek, SeekFrom, Write as _};
use std::path::Path;
use std::sync::Mutex;

/// Run every combination of `axes` on `source`'s scene over `span` on `jobs` threads
/// (0: one per core); print the table, write `out`. Every combination is validated
/// before anything runs; a run that fails is reported in its row, the others go on, and
/// the command then fails naming how many did.
pub fn sweep(
    source: &SceneSource,
    axes: &[Axis],
    span: Span,
    jobs: usize,
    out: Option<&Path>,
) -> Result<(), Box<dyn Error>> {
    let base = source.load()?;
    if let Some(d) = span.duration_s {
        super::positive_seconds("--duration", d)?;
    }
    check_axes(axes, &source.overrides, span)?;
    // The CSV is created before anything runs: an unwritable path fails now.
    let out = out
        .map(|p| LateFile::open(p).map(|file| (p, file)))
        .transpose()?;
    let runs = combinations(axes);
    let scenes = runs
        .iter()
        .map(|changes| {
            let all: Vec<Override> = source.overrides.iter().chain(changes).cloned().collect();
            let scene = Scene::load_with(&source.path, &all).map_err(|e| e.to_string());
            scene
                .and_then(|scene| span.of(&scene).map(|_| scene))
                // A contradictory choice of sub-models would fail only as its run starts.
                .and_then(|scene| {
                    SubModels::choose(&scene)
                        .map(|_| scene)
                        .map_err(|e| e.to_string())
                })
                .map_err(|e| {
                    // A schema error already names the changes it is in.
                    let run = listed(changes);
                    if e.contains(&run) {
                        e
                    } else {
                        format!("{e} (in the run {run})")
                    }
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let each = span
        .duration_s
        .map_or("its scene's duration_s".into(), |d| format!("{d} s"));
    let window = span
        .window_from_s
        .map_or("the second half of its run".into(), |s| {
            format!("{s} s to its end")
        });
    eprintln!(
        "sweep \"{}\": {} runs of {each}, each measured from {window}",
        base.name,
        scenes.len()
    );
    let planned = scenes
        .iter()
        .map(|scene| Planned {
            duration_s: span.of(scene).map_or(0.0, |(duration_s, _)| duration_s),
            cost_per_s: Setting::of(scene).relative_cost_per_s(),
        })
        .collect();
    let csv = out
        .map(|(path, file)| RowsAsTheyFinish::start(path, file, axes))
        .transpose()?;
    let results = while_reporting(planned, |progress| {
        let stepped = |i, dt| progress.advance(i, dt);
        measure_each(&scenes, span, jobs, &stepped, |i, result| {
            if let Some(csv) = &csv {
                csv.append(&csv_row(&runs[i], result));
            }
            let outcome = match result {
                Ok(run) => format!("real-time factor {:.1}", run.real_time_factor()),
                Err(e) => format!("failed: {e}"),
            };
            let line = format!(
                "  run {} of {} ({}): {outcome}",
                i + 1,
                runs.len(),
                listed(&runs[i])
            );
            progress.finished(i, &line);
        })
    })?;
    print!("{}", table(axes, &runs, &results));
    if let Some(csv) = csv {
        let rows: Vec<String> = runs
            .iter()
            .zip(&results)
            .map(|(c, r)| csv_row(c, r))
            .collect();
        let path = csv.finish(&rows)?;
        println!("written to {}", path.display());
    }
    let failed = results.iter().filter(|r| r.is_err()).count();
    if failed > 0 {
        return Err(format!("{failed} of {} runs failed (see their rows)", results.len()).into());
    }
    Ok(())
}

/// The table's columns after the swept keys.
const TABLE_COLUMNS: [&str; 6] = [
    "mean speed (mm/s)",
    "mean velocity x, y, z (mm/s)",
    "leg-span amplitude (µm)",
    "final heading (deg)",
    "real-time factor",
    "Newton/step",
];

/// The CSV's measured columns after the swept keys (then `error`).
const CSV_COLUMNS: [&str; 16] = [
    "mean_speed_m_per_s",
    "mean_vx_m_per_s",
    "mean_vy_m_per_s",
    "mean_vz_m_per_s",
    "leg_span_amplitude_m",
    "leg_span_fundamental_m",
    "final_x_m",
    "final_y_m",
    "final_z_m",
    "final_heading_rad",
    "real_time_factor",
    "newton_per_step",
    "unconverged_steps",
    "sim_time_s",
    "wall_s",
    "cpu_s",
];

fn table(axes: &[Axis], runs: &[Vec<Override>], results: &[Result<Run, String>]) -> String {
    let mut out = String::from("|");
    for name in axes.iter().map(|a| a.key.as_str()).chain(TABLE_COLUMNS) {
        let _ = write!(out, " {name} |");
    }
    out.push_str("\n|");
    out.push_str(&"---|".repeat(axes.len() + TABLE_COLUMNS.len()));
    out.push('\n');
    for (changes, result) in runs.iter().zip(results) {
        out.push('|');
        for change in changes {
            let _ = write!(out, " {} |", change.value_text());
        }
        match result {
            Ok(run) => {
                let speed = 1e3 * run.measures.mean_speed_m_per_s();
                let v = run.measures.mean_velocity_m_per_s.map(|c| 1e3 * c);
                let _ = writeln!(
                    out,
                    " {speed:.4} | {:.4}, {:.4}, {:.4} | {:.3} | {:.2} | {:.1} | {:.2} |",
                    v[0],
                    v[1],
                    v[2],
                    1e6 * run.measures.leg_span_amplitude_m,
                    run.measures.final_heading_rad.to_degrees(),
                    run.real_time_factor(),
                    run.newton_per_step
                );
            }
            Err(e) => {
                let rest = " |".repeat(TABLE_COLUMNS.len() - 1);
                let _ = writeln!(out, " failed: {} |{rest}", e.replace('|', "/"));
            }
        }
    }
    out
}

/// A CSV field: quoted when it holds a comma, a quote or a line break.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The CSV's header line: the swept keys, [`CSV_COLUMNS`], `error`.
fn csv_header(axes: &[Axis]) -> String {
    let mut header: Vec<String> = axes.iter().map(|a| field(&a.key)).collect();
    header.extend(CSV_COLUMNS.iter().chain(&["error"]).map(|c| c.to_string()));
    header.join(",") + "\n"
}

/// The CSV line of the run of `changes`.
fn csv_row(changes: &[Override], result: &Result<Run, String>) -> String {
    let mut row: Vec<String> = changes.iter().map(|c| field(c.value_text())).collect();
    match result {
        Ok(run) => {
            let m = &run.measures;
            let v = m.mean_velocity_m_per_s;
            let c = m.final_centroid_m;
            let measured: [f64; CSV_COLUMNS.len()] = [
                m.mean_speed_m_per_s(),
                v[0],
                v[1],
                v[2],
                m.leg_span_amplitude_m,
                m.leg_span_fundamental_m.unwrap_or(f64::NAN),
                c[0],
                c[1],
                c[2],
                m.final_heading_rad,
                run.real_time_factor(),
                run.newton_per_step,
                run.unconverged_steps as f64,
                run.sim_time_s,
                run.wall_s,
                run.cpu_s.unwrap_or(f64::NAN),
            ];
            row.extend(measured.map(|x| x.to_string()));
            row.push(String::new());
        }
        Err(e) => {
            row.extend(std::iter::repeat_n(String::new(), CSV_COLUMNS.len()));
            row.push(field(e));
        }
    }
    row.join(",") + "\n"
}

/// The sweep's CSV while its runs go: the header once the runs start, each row as its run
/// finishes (so an interrupted sweep keeps the rows of the runs done), and at the end the
/// whole file again with the rows in the order of the combinations. A failed write is
/// reported at the end; the runs go on.
struct RowsAsTheyFinish<'a> {
    path: &'a Path,
    header: String,
    file: Mutex<Result<File, String>>,
}

impl<'a> RowsAsTheyFinish<'a> {
    fn start(path: &'a Path, file: LateFile, axes: &[Axis]) -> Result<Self, String> {
        let header = csv_header(axes);
        let mut file = file.into_emptied()?;
        file.write_all(header.as_bytes())
            .map_err(|e| cannot_write(path, &e))?;
        Ok(RowsAsTheyFinish {
            path,
            header,
            file: Mutex::new(Ok(file)),
        })
    }

    fn append(&self, row: &str) {
        let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        if let Ok(f) = file.as_mut()
            && let Err(e) = f.write_all(row.as_bytes())
        {
            let error = cannot_write(self.path, &e);
            eprintln!("error: {error}; the runs go on, their rows only in the table");
            *file = Err(error);
        }
    }

    /// Write the header and `rows` in order over what was written (the same bytes in
    /// another order, so nothing is truncated and a failure here loses no row; a pipe or
    /// a terminal keeps the rows as they came); the path written.
    fn finish(self, rows: &[String]) -> Result<&'a Path, String> {
        let mut file = self.file.into_inner().unwrap_or_else(|e| e.into_inner())?;
        let failed = |e: std::io::Error| cannot_write(self.path, &e);
        if file.metadata().map_err(failed)?.is_file() {
            file.seek(SeekFrom::Start(0)).map_err(failed)?;
            file.write_all((self.header + &rows.concat()).as_bytes())
                .map_err(failed)?;
        }
        Ok(self.path)
    }
}

fn cannot_write(path: &Path, e: &std::io::Error) -> String {
    format!("cannot write {}: {e}", path.display())
}
