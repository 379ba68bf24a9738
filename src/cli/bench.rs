//! `gelsim bench SCENE`: the work–precision report (table on stdout, CSV, Markdown and SVG
//! plot in the output folder).

use super::progress::{Planned, while_reporting};
use crate::bench::{self, Grid, Report, Run, plot};
use crate::scene::{Scene, SceneSource};
use crate::sim::Simulation;
use std::error::Error;
use std::fmt::Write as _;
use std::path::Path;

/// Grid overrides from the command line (`None`: the default grid around the scene).
#[derive(Debug, Default)]
pub struct GridArgs {
    /// Sim time of every run, s.
    pub duration_s: Option<f64>,
    /// Mechanics steps, s.
    pub dt_s: Option<Vec<f64>>,
    /// Segments per limb or strip.
    pub segments: Option<Vec<u32>>,
    /// Chemistry layers.
    pub layers: Option<Vec<u32>>,
    /// The reference's step (s), segments and layers.
    pub reference: Option<Vec<f64>>,
}

/// Measure the grid for `path`, print the table and the fastest run within
/// `within_percent` of the reference, write `<stem>.csv`, `<stem>.md` and `<stem>.svg`
/// into `out_dir`.
pub fn bench(
    source: &SceneSource,
    args: GridArgs,
    within_percent: f64,
    out_dir: &Path,
) -> Result<(), Box<dyn Error>> {
    if !(within_percent.is_finite() && within_percent > 0.0) {
        return Err(format!("--within = {within_percent}: must be a positive percentage").into());
    }
    let scene = source.load()?;
    let path = source.path.as_path();
    let has_chemistry = Simulation::from_scene(&scene)?
        .submodels()
        .photochemistry
        .active;
    let mut grid = Grid::around(&scene, has_chemistry);
    if let Some(d) = args.duration_s {
        grid.duration_s = super::positive_seconds("--duration", d)?;
    }
    grid.dt_s = args.dt_s.unwrap_or(grid.dt_s);
    grid.segments = args.segments.unwrap_or(grid.segments);
    grid.layers = args.layers.unwrap_or(grid.layers);
    if let Some(r) = args.reference {
        grid.set_reference(reference_setting(&r)?, has_chemistry);
    }
    let checks = grid.reference_checks.iter().map(|(_, s)| s);
    for setting in grid
        .settings()
        .iter()
        .chain([&grid.reference])
        .chain(checks)
    {
        // Every value must pass the scene's own checks.
        Scene::from_yaml_str(&serde_norway::to_string(&bench::with_setting(
            &scene, setting,
        ))?)
        .map_err(|e| {
            format!(
                "the run at dt {} s, {} segments, {} layers (from --dt, --segments, --layers \
                 or --reference, or the reference's checks at twice its dt and half its \
                 segments and layers): {e}",
                setting.dt_s, setting.segments, setting.layers
            )
        })?;
    }
    // The output folder is made before anything runs: an unwritable path fails now.
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    eprintln!(
        "bench \"{}\": {} runs of {} s and a reference at dt {} ms, {} segments, {} layers \
         (and {} checks of it)",
        scene.name,
        grid.settings().len(),
        grid.duration_s,
        grid.reference.dt_s * 1e3,
        grid.reference.segments,
        grid.reference.layers,
        grid.reference_checks.len()
    );
    let runs = grid.runs();
    let planned = runs
        .iter()
        .map(|setting| Planned {
            duration_s: grid.duration_s,
            cost_per_s: setting.relative_cost_per_s(),
        })
        .collect();
    let report = while_reporting(planned, |progress| {
        let stepped = |i, dt| progress.advance(i, dt);
        bench::work_precision(&scene, &grid, &stepped, |i, run| {
            let setting = runs[i];
            let outcome = match run {
                Ok(run) => format!("real-time factor {:.1}", run.real_time_factor()),
                Err(e) => format!("failed: {e}"),
            };
            let line = format!(
                "  dt {:>7.3} ms  {:>3} segments  {:>3} layers: {outcome}",
                setting.dt_s * 1e3,
                setting.segments,
                setting.layers,
            );
            progress.finished(i, &line);
        })
    })?;
    let changed = if source.overrides.is_empty() {
        String::new()
    } else {
        format!(
            "Scene {} changed by {}.\n\n",
            path.display(),
            source.changes()
        )
    };
    let markdown = changed + &table(&report) + &fastest_within(&report, within_percent);
    print!("{markdown}");
    let stem = path
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy());
    let write = |ext: &str, text: &str| {
        let file = out_dir.join(format!("{stem}.{ext}"));
        std::fs::write(&file, text).map_err(|e| format!("cannot write {}: {e}", file.display()))
    };
    write("md", &markdown)?;
    write("csv", &csv(&report))?;
    write("svg", &plot::svg(&report)?)?;
    Ok(())
}

fn percent(e: Option<f64>) -> String {
    e.map_or("n/a".into(), |e| format!("{:.2} %", 100.0 * e))
}

fn cpu(run: &Run) -> String {
    run.cpu_s.map_or("n/a".into(), |c| format!("{c:.2}"))
}

/// The `--reference DT,SEGMENTS,LAYERS` setting; the counts must be whole and positive
/// (the scene's own checks then bound every value).
fn reference_setting(values: &[f64]) -> Result<bench::Setting, String> {
    let count = |name: &str, v: f64| {
        if v.fract() == 0.0 && v >= 1.0 && v <= f64::from(u32::MAX) {
            Ok(v as u32)
        } else {
            Err(format!(
                "--reference {name} = {v}: must be a whole number >= 1"
            ))
        }
    };
    match values {
        [dt_s, segments, layers] => Ok(bench::Setting {
            dt_s: *dt_s,
            segments: count("segments", *segments)?,
            layers: count("layers", *layers)?,
        }),
        _ => Err(format!(
            "--reference takes three values, DT_S,SEGMENTS,LAYERS (got {})",
            values.len()
        )),
    }
}

/// The Markdown table's columns: the setting's three, then what was measured.
const TABLE_COLUMNS: [&str; 14] = [
    "dt (ms)",
    "segments",
    "layers",
    "pieces",
    "Newton/step",
    "wall (s)",
    "CPU (s)",
    "real-time factor",
    "leg-span amplitude err",
    "mean velocity err",
    "centroid err (mm)",
    "heading err (deg)",
    "tip err (mm)",
    "leg-span amplitude at the field frequency err",
];

/// The report as a Markdown table with the reference's values above it.
fn table(report: &Report) -> String {
    let r = &report.reference;
    let m = &r.measures;
    let v = m.mean_velocity_m_per_s;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Reference \"{}\": dt {} ms, {} segments, {} layers ({} pieces), {:.3} s: leg-span \
         amplitude {:.4} mm (at the field frequency {}), mean velocity ({:.4}, {:.4}, {:.4}) \
         mm/s, real-time factor {:.1}.\n",
        report.scene,
        r.setting.dt_s * 1e3,
        r.setting.segments,
        r.setting.layers,
        r.pieces,
        r.sim_time_s,
        m.leg_span_amplitude_m * 1e3,
        m.leg_span_fundamental_m
            .map_or("n/a".into(), |a| format!("{:.4} mm", a * 1e3)),
        v[0] * 1e3,
        v[1] * 1e3,
        v[2] * 1e3,
        r.real_time_factor()
    );
    let checks: Vec<String> = report
        .reference_checks
        .iter()
        .map(|(what, check)| match check {
            Ok((_, e)) => format!(
                "{what}: leg-span amplitude {}, mean velocity {}, final centroid {:.4} mm",
                percent(e.leg_span_amplitude),
                percent(e.mean_velocity),
                e.final_centroid_m * 1e3
            ),
            Err((_, why)) => format!("{what}: failed: {why}"),
        })
        .collect();
    if !checks.is_empty() {
        let _ = writeln!(
            out,
            "Reference check: the reference coarsened once moves by ({}). Its own error is \
             of that order, so grid errors below it are not resolved.\n",
            checks.join("; ")
        );
    }
    out.push('|');
    for name in TABLE_COLUMNS {
        let _ = write!(out, " {name} |");
    }
    out.push_str("\n|");
    out.push_str(&"---|".repeat(TABLE_COLUMNS.len()));
    out.push('\n');
    for row in &report.runs {
        match row {
            Ok((run, e)) => {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {:.2} | {:.2} | {} | {:.1} | {} | {} | {:.4} | {:.3} | {:.4} | {} |",
                    run.setting.dt_s * 1e3,
                    run.setting.segments,
                    run.setting.layers,
                    run.pieces,
                    run.newton_per_step,
                    run.wall_s,
                    cpu(run),
                    run.real_time_factor(),
                    percent(e.leg_span_amplitude),
                    percent(e.mean_velocity),
                    e.final_centroid_m * 1e3,
                    e.final_heading_rad.to_degrees(),
                    e.final_tip_m * 1e3,
                    percent(e.leg_span_fundamental)
                );
            }
            Err((s, why)) => {
                // The setting's three cells, the error, then empty cells to the end.
                let rest = " |".repeat(TABLE_COLUMNS.len() - 4);
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | failed: {} |{rest}",
                    s.dt_s * 1e3,
                    s.segments,
                    s.layers,
                    why.replace('|', "/")
                );
            }
        }
    }
    out
}

/// The line naming the fastest run whose headline error is within `percent` %.
fn fastest_within(report: &Report, percent_bound: f64) -> String {
    let (count, fastest) = report.within(percent_bound / 100.0);
    let what = format!(
        "Within {percent_bound} % (the larger of the leg-span amplitude and mean velocity \
         errors; the tip error over the body's length where neither is resolved)"
    );
    match fastest {
        Some((run, e)) => format!(
            "\n{what}: {count} of {} runs; the fastest is dt {} ms, {} segments, {} layers, \
             at real-time factor {:.1} (leg-span amplitude {}, mean velocity {}).\n",
            report.runs.len(),
            run.setting.dt_s * 1e3,
            run.setting.segments,
            run.setting.layers,
            run.real_time_factor(),
            percent(e.leg_span_amplitude),
            percent(e.mean_velocity)
        ),
        None => format!("\n{what}: none of the {} runs.\n", report.runs.len()),
    }
}

/// The report as CSV, one row per run (the reference first, with empty errors).
fn csv(report: &Report) -> String {
    let mut out = String::from(
        "role,dt_s,segments,layers,pieces,newton_per_step,wall_s,cpu_s,real_time_factor,\
         leg_span_amplitude_m,mean_speed_m_per_s,leg_span_amplitude_rel_err,\
         mean_velocity_rel_err,centroid_err_m,heading_err_rad,tip_err_m,\
         leg_span_fundamental_m,leg_span_fundamental_rel_err,failure\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:e}"));
    let mut row = |role: &str, run: &Run, e: Option<&bench::Errors>| {
        let _ = writeln!(
            out,
            "{role},{},{},{},{},{},{},{},{},{:e},{:e},{},{},{},{},{},{},{},",
            run.setting.dt_s,
            run.setting.segments,
            run.setting.layers,
            run.pieces,
            run.newton_per_step,
            run.wall_s,
            opt(run.cpu_s),
            run.real_time_factor(),
            run.measures.leg_span_amplitude_m,
            run.measures.mean_speed_m_per_s(),
            opt(e.and_then(|e| e.leg_span_amplitude)),
            opt(e.and_then(|e| e.mean_velocity)),
            opt(e.map(|e| e.final_centroid_m)),
            opt(e.map(|e| e.final_heading_rad)),
            opt(e.map(|e| e.final_tip_m)),
            opt(run.measures.leg_span_fundamental_m),
            opt(e.and_then(|e| e.leg_span_fundamental)),
        );
    };
    row("reference", &report.reference, None);
    let mut failures = Vec::new();
    for (what, check) in &report.reference_checks {
        let role = format!("reference_check_{}", what.replace(' ', "_"));
        match check {
            Ok((run, e)) => row(&role, run, Some(e)),
            Err((setting, why)) => failures.push((role, *setting, why.clone())),
        }
    }
    for r in &report.runs {
        match r {
            Ok((run, e)) => row("grid", run, Some(e)),
            Err((setting, why)) => failures.push(("grid".into(), *setting, why.clone())),
        }
    }
    for (role, s, why) in failures {
        let _ = writeln!(
            out,
            "{role},{},{},{},,,,,,,,,,,,,,,\"{}\"",
            s.dt_s,
            s.segments,
            s.layers,
            why.replace('"', "'")
        );
    }
    out
}
