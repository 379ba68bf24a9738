//! `gelsim run` and `gelsim check`.

use super::progress::Progress;
use super::trace::Trace;
use crate::scene::Scene;
use crate::sim::observation::Observation;
use crate::sim::submodels::SubModels;
use crate::sim::{Simulation, SolverHealth};
use serde::Serialize;
use std::error::Error;
use std::path::Path;
use std::time::Instant;

/// What `gelsim run` reports.
#[derive(Debug, Serialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// Sim time run, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
    /// Sim time per wall time.
    pub real_time_factor: f64,
    /// Final observation (pose, leg span, limb curvatures).
    pub final_state: Observation,
    /// Sub-model decisions.
    pub submodels: SubModels,
    /// Newton totals.
    pub solver: SolverHealth,
    /// Sim time at which the rest shape froze (swelling settled under constant light), s.
    pub rest_shape_frozen_at_s: Option<f64>,
}

fn load(path: &Path) -> Result<(Scene, Simulation), Box<dyn Error>> {
    let scene = Scene::load(path)?;
    let sim = Simulation::from_scene(&scene)?;
    Ok((scene, sim))
}

/// Validate and report sub-models.
pub fn check(path: &Path) -> Result<(), Box<dyn Error>> {
    let (scene, sim) = load(path)?;
    println!("{}: valid scene \"{}\"", path.display(), scene.name);
    println!(
        "  {} pieces, {} joints, dt {} s, duration {} s",
        sim.body().segments.len(),
        sim.body().joints.len(),
        sim.dt_s(),
        scene.duration_s
    );
    println!("sub-models:");
    print!("{}", sim.submodels());
    Ok(())
}

/// Run headless and print the summary; `trace` = (CSV path, interval in s).
pub fn run(
    path: &Path,
    duration: Option<f64>,
    out: Option<&Path>,
    trace: Option<(&Path, f64)>,
) -> Result<(), Box<dyn Error>> {
    let (scene, mut sim) = load(path)?;
    let duration_s = duration.unwrap_or(scene.duration_s);
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(
            format!("--duration = {duration_s}: must be a positive number of seconds").into(),
        );
    }
    eprintln!(
        "scene \"{}\": {duration_s} s of sim time; sub-models:",
        scene.name
    );
    eprint!("{}", sim.submodels());
    let mut trace = trace
        .map(|(p, interval)| Trace::create(p, interval))
        .transpose()?;
    let mut progress = Progress::new(duration_s);
    let started = Instant::now();
    let mut trace_error = None;
    let mut record = |sim: &Simulation| {
        if let Some(t) = &mut trace
            && t.due(sim.time_s())
            && let Err(e) = t.write(&sim.observe())
        {
            trace_error.get_or_insert(e);
        }
    };
    record(&sim);
    let result = sim.run_until(duration_s, |sim| {
        progress.update(sim.time_s());
        record(sim);
    });
    progress.finish();
    if let Some(e) = trace_error {
        return Err(format!("trace: {e}").into());
    }
    if let Some(t) = trace {
        t.finish()?;
    }
    result?;
    let wall = started.elapsed().as_secs_f64();
    let summary = Summary {
        scene: scene.name.clone(),
        sim_time_s: sim.time_s(),
        wall_time_s: wall,
        real_time_factor: sim.time_s() / wall.max(1e-9),
        final_state: sim.observe(),
        submodels: sim.submodels().clone(),
        solver: sim.health(),
        rest_shape_frozen_at_s: sim.rest_shape_frozen_at_s(),
    };
    print_summary(&summary);
    if let Some(out) = out {
        let json = serde_json::to_string_pretty(&summary)?;
        std::fs::write(out, json + "\n")
            .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
        println!("summary written to {}", out.display());
    }
    Ok(())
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
        "solver          {} steps, {:.2} Newton iterations/step (max {}), {} unconverged, {} regularised",
        s.solver.steps,
        s.solver.newton_iterations as f64 / s.solver.steps.max(1) as f64,
        s.solver.max_newton_iterations,
        s.solver.unconverged_steps,
        s.solver.regularised_steps
    );
}
