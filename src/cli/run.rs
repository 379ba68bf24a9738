//! `gelsim run` and `gelsim check`.

use super::output::LateFile;
use super::progress::Progress;
use super::trace::Trace;
use crate::record::{self, Ending, Rates, RecordError, RecordSummary, RobotRecording};
use crate::scene::{Scene, SceneSource};
use crate::sim::observation::Observation;
use crate::sim::submodels::SubModels;
use crate::sim::{Simulation, SolverHealth};
use crate::view::{self, RobotSpec, Viewer};
use serde::Serialize;
use std::error::Error;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// What `gelsim run` reports.
#[derive(Debug, Serialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// The `--set` changes made to the scene file, as given.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scene_changes: Vec<String>,
    /// Sim time run, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
    /// Sim time per wall time.
    pub real_time_factor: f64,
    /// Stopped early by SIGINT, SIGTERM or SIGHUP (while recording; the file is finished).
    pub interrupted: bool,
    /// Final observation (pose, leg span, limb curvatures).
    pub final_state: Observation,
    /// Sub-model decisions.
    pub submodels: SubModels,
    /// Newton totals.
    pub solver: SolverHealth,
    /// Sim time at which the rest shape froze (swelling settled under constant light), s.
    pub rest_shape_frozen_at_s: Option<f64>,
    /// The MCAP recording, if one was made.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recording: Option<RecordSummary>,
}

fn load(source: &SceneSource) -> Result<(Scene, Simulation), Box<dyn Error>> {
    let scene = source.load()?;
    let sim = Simulation::from_scene(&scene)?;
    Ok((scene, sim))
}

/// Validate and report sub-models.
pub fn check(source: &SceneSource) -> Result<(), Box<dyn Error>> {
    let (scene, sim) = load(source)?;
    println!(
        "{}: valid scene \"{}\"{}",
        source.path.display(),
        scene.name,
        changed_by(source)
    );
    println!(
        "  {} pieces, {} joints, dt {} s ({}), duration {} s",
        sim.body().segments.len(),
        sim.body().joints.len(),
        sim.dt_s(),
        sim.scheme_description(),
        scene.duration_s
    );
    println!("sub-models:");
    print!("{}", sim.submodels());
    Ok(())
}

/// A write that stops a run.
enum WriteFailure {
    Trace(std::io::Error),
    Record(RecordError),
}

/// The namespace of a recorded `gelsim run`: `/<scene file stem>`, as `gelsim node` names
/// a robot by default.
fn run_namespace(path: &Path) -> String {
    format!(
        "/{}",
        path.file_stem()
            .map_or("robot".into(), |s| s.to_string_lossy())
    )
}

/// Run headless and print the summary; `trace` = (CSV path, interval in s), `record` =
/// MCAP path, `record_hz` = state-topic rate of the recording and the live view (Hz of
/// sim time), `live` = where a live Rerun view goes.
pub fn run(
    source: &SceneSource,
    duration: Option<f64>,
    out: Option<&Path>,
    trace: Option<(&Path, f64)>,
    record: Option<&Path>,
    record_hz: f64,
    live: Option<view::Sink>,
) -> Result<(), Box<dyn Error>> {
    let (scene, mut sim) = load(source)?;
    let path = source.path.as_path();
    let duration_s = super::positive_seconds("--duration", duration.unwrap_or(scene.duration_s))?;
    // A sample at most every step: a faster rate would record every step and say
    // otherwise in the file's metadata.
    let max_hz = (1.0 / sim.dt_s()).min(10_000.0);
    if !(record_hz.is_finite() && record_hz > 0.0 && record_hz <= max_hz) {
        return Err(format!(
            "--record-hz = {record_hz}: must be in (0, {max_hz}] Hz, at most one sample per \
             step (dt {} s) and 10000 Hz",
            sim.dt_s()
        )
        .into());
    }
    let ns = run_namespace(path);
    let rates = Rates::from_state_hz(record_hz);
    // Every output file is opened before anything runs, so an unwritable path fails
    // now, and none is emptied before all are checked.
    let trace = trace
        .map(|(p, interval)| {
            let interval = super::positive_seconds("--trace-interval", interval)?;
            LateFile::open(p).map(|file| (file, interval))
        })
        .transpose()?;
    let summary_file = out.map(LateFile::open).transpose()?;
    let (recorder, robot) = match record {
        Some(file) => {
            let (rec, robot) = record::start_run(file, &scene, source, &sim, &ns, &rates)?;
            (Some(rec), Some(robot))
        }
        None => (None, None),
    };
    // A live Rerun view gets the recording's messages, on the same schedule.
    let viewer = live
        .map(|sink| {
            let spec = RobotSpec {
                namespace: ns.clone(),
                scene: Some(scene.clone()),
            };
            Viewer::new(sink.open()?, vec![spec])
        })
        .transpose()?;
    let mut sinks = (recorder, viewer);
    let mut recording = match robot {
        Some(robot) => Some(robot),
        None if sinks.1.is_some() => Some(RobotRecording::new(&mut sinks, &ns, &rates)?),
        None => None,
    };
    // Every output checked: the trace is emptied and gets its header.
    let mut trace = trace
        .map(|(file, interval)| Trace::create(file.into_emptied()?, interval, &sim.observe()))
        .transpose()?;
    // While recording, SIGINT, SIGTERM or SIGHUP end the run early: the file is finished
    // and the run ends as if its duration were up (exit 0, `interrupted` in the summary).
    let stop = Arc::new(AtomicBool::new(false));
    if recording.is_some() {
        let stop = stop.clone();
        ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst))?;
    }
    eprintln!(
        "scene \"{}\"{}: {duration_s} s of sim time, dt {} s ({}); sub-models:",
        scene.name,
        changed_by(source),
        sim.dt_s(),
        sim.scheme_description()
    );
    eprint!("{}", sim.submodels());
    let mut progress = Progress::new();
    let started = Instant::now();
    let mut observe = |sim: &Simulation| -> Result<(), WriteFailure> {
        if let Some(t) = &mut trace
            && t.due(sim.time_s())
        {
            t.write(&sim.observe()).map_err(WriteFailure::Trace)?;
        }
        match &mut recording {
            Some(robot) => robot
                .observe(&mut sinks, sim, started.elapsed().as_secs_f64())
                .map_err(WriteFailure::Record),
            None => Ok(()),
        }
    };
    let mut failure = observe(&sim).err();
    let mut diverged = None;
    let mut interrupted = false;
    while failure.is_none() && sim.time_s() + 0.5 * sim.dt_s() < duration_s {
        if let Err(e) = sim.step() {
            diverged = Some(e);
            break;
        }
        let t_s = sim.time_s();
        progress.update(t_s / duration_s, || {
            format!("sim {t_s:.1}/{duration_s:.1} s")
        });
        failure = observe(&sim).err();
        if stop.load(Ordering::SeqCst) {
            eprintln!("interrupted at t = {:.3} s sim", sim.time_s());
            interrupted = true;
            break;
        }
    }
    progress.finish();
    // A failed recording write stops the run at once: the file is left as it was (what
    // was flushed reads), never finished past the torn record. A failed trace write
    // stops it too, with the recording finished.
    let trace_error = match failure {
        Some(WriteFailure::Record(e)) => {
            return Err(format!("{e}; run stopped at t = {:.3} s sim", sim.time_s()).into());
        }
        Some(WriteFailure::Trace(e)) => Some(e),
        None => None,
    };
    // A diverged run, or one whose trace failed, is still recorded up to where it
    // stopped, and the file says so.
    let diverged_text = diverged.as_ref().map(ToString::to_string);
    let trace_text = trace_error.as_ref().map(|e| format!("trace: {e}"));
    let ending = match (&diverged_text, &trace_text) {
        (Some(e), _) => Ending::Diverged(e),
        (None, Some(e)) => Ending::Failed(e),
        (None, None) if interrupted => Ending::Interrupted,
        (None, None) => Ending::Completed,
    };
    let (recorder, viewer) = sinks;
    let recording = recorder
        .map(|rec| rec.finish(ending, sim.time_s()))
        .transpose()?;
    if let Some(viewer) = viewer {
        viewer.finish()?;
    }
    if let Some(e) = trace_text {
        return Err(format!("{e}; run stopped at t = {:.3} s sim", sim.time_s()).into());
    }
    if let Some(t) = trace {
        t.finish()?;
    }
    if let Some(e) = diverged {
        return Err(e.into());
    }
    let wall = started.elapsed().as_secs_f64();
    let summary = Summary {
        scene: scene.name.clone(),
        scene_changes: source.overrides.iter().map(|o| o.to_string()).collect(),
        sim_time_s: sim.time_s(),
        wall_time_s: wall,
        real_time_factor: sim.time_s() / wall.max(1e-9),
        interrupted,
        final_state: sim.observe(),
        submodels: sim.submodels().clone(),
        solver: sim.health(),
        rest_shape_frozen_at_s: sim.rest_shape_frozen_at_s(),
        recording,
    };
    print_summary(&summary);
    if let (Some(out), Some(file)) = (out, summary_file) {
        let json = serde_json::to_string_pretty(&summary)?;
        file.write((json + "\n").as_bytes())?;
        println!("summary written to {}", out.display());
    }
    Ok(())
}

/// `" (changed by --set …)"` when `source` changes its file, else empty.
pub(super) fn changed_by(source: &SceneSource) -> String {
    if source.overrides.is_empty() {
        String::new()
    } else {
        format!(" (changed by {})", source.changes())
    }
}

fn print_summary(s: &Summary) {
    let f = &s.final_state;
    let mm = |v: [f64; 3]| {
        format!(
            "({:.3}, {:.3}, {:.3}) mm",
            1e3 * v[0],
            1e3 * v[1],
            1e3 * v[2]
        )
    };
    println!("scene           {}", s.scene);
    println!(
        "sim time        {:.3} s in {:.3} s wall (real-time factor {:.1})",
        s.sim_time_s, s.wall_time_s, s.real_time_factor
    );
    println!("centroid        {}", mm(f.centroid_m));
    println!("heading         {:.2} deg", f.heading_rad.to_degrees());
    println!(
        "travelled       {:.3} mm (path {:.3} mm)",
        1e3 * f.travelled_m,
        1e3 * f.path_length_m
    );
    println!("leg span        {:.3} mm", 1e3 * f.leg_span_m);
    if let Some(arm) = f.arm_span_m {
        println!("arm span        {:.3} mm", 1e3 * arm);
    }
    for limb in &f.limbs {
        println!(
            "limb {:<10} bend curvature {:.2} 1/m, tip {}",
            limb.name,
            limb.bend_curvature_per_m,
            mm(limb.tip_m)
        );
    }
    println!("mean SP         {:.4}", f.mean_sp_fraction);
    if let Some(t) = s.rest_shape_frozen_at_s {
        println!("rest shape      frozen at {t:.1} s (swelling settled under constant light)");
    }
    println!(
        "solver          {} steps, {:.2} Newton iterations/step (max {}), {} unconverged, {} regularised, {} retaken in parts",
        s.solver.steps,
        s.solver.newton_iterations as f64 / s.solver.steps.max(1) as f64,
        s.solver.max_newton_iterations,
        s.solver.unconverged_steps,
        s.solver.regularised_steps,
        s.solver.retaken_steps
    );
    if let Some(r) = &s.recording {
        println!(
            "recording       {} ({} messages, {:.1} kB, {} flushes)",
            r.path.display(),
            r.messages.values().sum::<u64>(),
            r.bytes as f64 / 1e3,
            r.flushes
        );
    }
}
