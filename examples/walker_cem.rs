//! Sampling-based planning: the cross-entropy method chooses field frequency, amplitude
//! and heading for two plan segments that bring the lit walker (`walker_floor_lit.yaml`,
//! driven by commands) to a goal on the floor. The planner runs twice from the same seed,
//! on one and on two threads: the plans must be identical; the runs give rollouts/s.
//!
//! `cargo run --release --example walker_cem [-- OUT_DIR]` (default `target/planning`):
//! writes `cem_iterations.csv`, `cem_plan.csv`, `cem_trace.csv`, `cem.svg` (trajectory of
//! the plan) and `cem_bench.svg` (rollouts/s against threads), and prints the figures.

mod common;

use gelsim::plan::cem::Problem;
use gelsim::plan::cem::{CemResult, CemSettings, optimise};
use gelsim::plan::path::distance;
use gelsim::plan::rollout::Parallel;
use gelsim::plan::walker_goal::WalkerGoal;
use gelsim::sim::lockstep::{Advance, LocalSim, Lockstep};
use plotters::prelude::*;
use std::time::Instant;

/// Trace sampling of the chosen plan, s.
const SAMPLE_S: f64 = 0.5;

fn main() {
    let out = common::out_dir();
    // 2 × (3 s turn + 17 s walk) over the thesis's range (fig. 4.2F: 0.3–0.7 Hz,
    // 11.5–16 mT, where the sp1_walker preset does not flip). The walker covers 34 s ×
    // 0.65 mm/s ≈ 22 mm at 16 mT and 0.7 Hz, but 0.02 mm/s or less at 11.5 mT or 0.3 Hz
    // (README, thesis table), so the goal 2.1 mm away at 19° left of the start heading
    // is within reach of only part of the box: the plan must find the walking corner and
    // then not overshoot.
    let problem = WalkerGoal {
        goal_m: [2.0e-3, 0.7e-3],
        segments: 2,
        turn_s: 3.0,
        walk_s: 17.0,
        frequency_hz: (0.3, 0.7),
        amplitude_t: (0.0115, 0.016),
        heading_rad: (-30f64.to_radians(), 30f64.to_radians()),
    };
    let settings = CemSettings {
        population: 12,
        elites: 3,
        iterations: 4,
        initial_std: 0.3,
        min_std: 0.02,
        seed: 2026,
    };
    let rollout_s = problem.segments as f64 * (problem.turn_s + problem.walk_s);
    let mut start = LocalSim::new(common::commanded("walker_floor_lit"));
    let from = start.snapshot().unwrap();
    let mut bench = Vec::new();
    let mut results: Vec<CemResult> = Vec::new();
    for threads in [1, 2] {
        let mut pool = Parallel::new(threads).unwrap();
        let wall = Instant::now();
        let result = optimise(&mut pool, &from, &problem, &settings, |it| {
            eprintln!(
                "{threads} thread(s): iteration {} of {}: best {:.3} mm, elite mean {:.3} mm, {} failed ({:.0} s)",
                it.index + 1,
                settings.iterations,
                1e3 * it.best_cost,
                1e3 * it.elite_cost,
                it.failed,
                wall.elapsed().as_secs_f64()
            );
            if let Some(why) = &it.first_failure {
                eprintln!("  the first failed: {why}");
            }
        });
        let wall_s = wall.elapsed().as_secs_f64();
        let sim_s = result.rollouts as f64 * rollout_s;
        println!(
            "{threads} thread(s): {} rollouts of {:.0} s in {wall_s:.1} s: {:.2} rollouts/s (real-time factor {:.0})",
            result.rollouts,
            rollout_s,
            result.rollouts as f64 / wall_s,
            sim_s / wall_s
        );
        bench.push((threads, result.rollouts as f64 / wall_s));
        results.push(result);
    }
    // Other processes share the cores: the figures above are for this load.
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "{cores} cores; load average after planning (1, 5, 15 min, …): {}",
        load.trim()
    );
    let same = results[0] == results[1];
    println!("same seed, 1 and 2 threads: identical plans: {same}");
    assert!(same, "the plan must not depend on the thread count");
    let best = &results[0];
    for (k, (gait, heading)) in problem.decode(&best.params).iter().enumerate() {
        println!(
            "segment {}: {:.3} Hz, {:.2} mT, heading {:+.1} deg",
            k + 1,
            gait.frequency_hz,
            1e3 * gait.amplitude_t,
            heading.to_degrees()
        );
    }
    println!(
        "planned final distance to the goal: {:.3} mm",
        1e3 * best.cost
    );
    common::write_csv(
        &out.join("cem_iterations.csv"),
        "iteration,best_cost_m,elite_mean_cost_m,failed",
        best.iterations.iter().map(|i| {
            format!(
                "{},{},{},{}",
                i.index + 1,
                i.best_cost,
                i.elite_cost,
                i.failed
            )
        }),
    );
    common::write_csv(
        &out.join("cem_plan.csv"),
        "segment,frequency_hz,amplitude_t,heading_rad",
        problem
            .decode(&best.params)
            .iter()
            .enumerate()
            .map(|(k, (g, h))| format!("{},{},{},{}", k + 1, g.frequency_hz, g.amplitude_t, h)),
    );
    // Replay the plan from the start, sampled every SAMPLE_S.
    let mut sim = LocalSim::from_snapshot(&from);
    let mut trace = vec![sim.step(&[], Advance::Steps(0)).unwrap()];
    for segment in problem.plan(&best.params) {
        let Advance::Duration(d) = segment.advance else {
            unreachable!("the walker plans advance by duration")
        };
        let pieces = (d / SAMPLE_S).round() as usize;
        for k in 0..pieces {
            let commands = if k == 0 { &segment.commands[..] } else { &[] };
            trace.push(
                sim.step(commands, Advance::Duration(d / pieces as f64))
                    .unwrap(),
            );
        }
    }
    let last = trace.last().unwrap();
    println!(
        "replayed: final distance {:.3} mm after {:.0} s",
        1e3 * distance([last.centroid_m[0], last.centroid_m[1]], problem.goal_m),
        last.time_s
    );
    common::write_csv(
        &out.join("cem_trace.csv"),
        "time_s,x_m,y_m,heading_rad",
        trace.iter().map(|o| {
            format!(
                "{},{},{},{}",
                o.time_s, o.centroid_m[0], o.centroid_m[1], o.heading_rad
            )
        }),
    );
    let xy: Vec<(f64, f64)> = trace
        .iter()
        .map(|o| (1e3 * o.centroid_m[0], 1e3 * o.centroid_m[1]))
        .collect();
    plot_path(&out.join("cem.svg"), &xy, problem.goal_m);
    plot_bench(&out.join("cem_bench.svg"), &bench, rollout_s);
}

/// The replayed centroid path and the goal, mm.
fn plot_path(path: &std::path::Path, xy: &[(f64, f64)], goal_m: [f64; 2]) {
    let root = SVGBackend::new(path, (700, 500)).into_drawing_area();
    root.fill(&WHITE).unwrap();
    let mut chart = ChartBuilder::on(&root)
        .caption("CEM plan: walker centroid (mm)", ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(-0.5f64..3.0, -1.0f64..1.5)
        .unwrap();
    chart
        .configure_mesh()
        .x_desc("x, mm")
        .y_desc("y, mm")
        .draw()
        .unwrap();
    chart
        .draw_series(LineSeries::new(xy.iter().copied(), BLUE.stroke_width(2)))
        .unwrap()
        .label("walker centroid")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    chart
        .draw_series([Cross::new(
            (1e3 * goal_m[0], 1e3 * goal_m[1]),
            8,
            RED.stroke_width(2),
        )])
        .unwrap()
        .label("goal")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, RED));
    common::finish_plot(chart, &root, path);
}

/// Rollouts per second against worker threads.
fn plot_bench(path: &std::path::Path, bench: &[(usize, f64)], rollout_s: f64) {
    let root = SVGBackend::new(path, (600, 400)).into_drawing_area();
    root.fill(&WHITE).unwrap();
    let top = bench.iter().map(|b| b.1).fold(0.0, f64::max) * 1.2;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("planner rollouts per second ({rollout_s:.0} s walker rollouts)"),
            ("sans-serif", 18),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(0.5f64..(bench.len() as f64 + 0.5), 0.0..top)
        .unwrap();
    chart
        .configure_mesh()
        .x_desc("rayon threads")
        .y_desc("rollouts / s")
        .x_labels(bench.len())
        .x_label_formatter(&|t| format!("{t:.0}"))
        .draw()
        .unwrap();
    chart
        .draw_series(bench.iter().map(|(t, r)| {
            Rectangle::new(
                [(*t as f64 - 0.3, 0.0), (*t as f64 + 0.3, *r)],
                BLUE.filled(),
            )
        }))
        .unwrap();
    root.present().unwrap();
    println!("wrote {}", path.display());
}
