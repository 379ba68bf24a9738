//! Swimmer steering by light (thesis §5.5): the PA swimmer of `swimmer_phototaxis.yaml`
//! (driven by commands) is steered toward a target x by moving the secondary light spot
//! to the end that turns its swim direction toward the target (`plan::phototaxis`);
//! beside it, the same swimmer left alone, its spot fixed on the +x wing as the scene
//! puts it.
//!
//! `cargo run --release --example swimmer_phototaxis [-- OUT_DIR]` (default
//! `target/planning`): writes `phototaxis.csv` and `phototaxis.svg`, prints the x error.

mod common;

use gelsim::plan::phototaxis::{PhototaxisSettings, Sample, second_half_mean_error_m, steer};
use gelsim::sim::lockstep::{Advance, LocalSim, Lockstep};
use plotters::prelude::*;

/// Target x, m: on the side opposite the scene's lit wing, so the light must be moved.
const TARGET_X_M: f64 = -4e-3;

fn main() {
    let out = common::out_dir();
    let scene = common::shipped_scene("swimmer_phototaxis");
    let secondary = scene.lights.iter().find(|l| l.name == "secondary");
    let settings = secondary
        .and_then(PhototaxisSettings::following)
        .expect("swimmer_phototaxis.yaml has a spot light named secondary");
    let start = LocalSim::new(common::commanded("swimmer_phototaxis"));
    let wall = std::time::Instant::now();
    let run = |target_x_m: f64, label: &str| {
        steer(&mut start.clone(), target_x_m, &settings, |s| {
            eprintln!(
                "{label}: t {:5.1} s  x {:+7.3} z {:+7.3} mm  spot at x {:+7.3} mm",
                s.time_s,
                1e3 * s.centroid_m[0],
                1e3 * s.centroid_m[2],
                1e3 * s.spot_x_m
            )
        })
        .unwrap()
    };
    let steered = run(TARGET_X_M, "steered");
    // Beside it, the scene as shipped: the spot stays where the scene puts it.
    let scene_spot_x_m = secondary
        .and_then(|l| l.spot.as_ref())
        .map_or(0.0, |s| s.center_m[0]);
    let mut left_alone = start.clone();
    let periods = (settings.duration_s / settings.period_s).round() as usize;
    let fixed: Vec<Sample> = (0..periods)
        .map(|_| {
            let o = left_alone
                .step(&[], Advance::Duration(settings.period_s))
                .unwrap();
            Sample {
                time_s: o.time_s,
                centroid_m: o.centroid_m,
                spot_x_m: scene_spot_x_m,
            }
        })
        .collect();
    let wall_s = wall.elapsed().as_secs_f64();
    common::write_csv(
        &out.join("phototaxis.csv"),
        "time_s,steered_x_m,steered_z_m,spot_x_m,fixed_x_m,fixed_z_m",
        steered.iter().zip(&fixed).map(|(s, f)| {
            format!(
                "{},{},{},{},{},{}",
                s.time_s,
                s.centroid_m[0],
                s.centroid_m[2],
                s.spot_x_m,
                f.centroid_m[0],
                f.centroid_m[2]
            )
        }),
    );
    plot(&out.join("phototaxis.svg"), &steered, &fixed);
    let last = |r: &[Sample]| r.last().expect("samples").centroid_m;
    let (s, f) = (last(&steered), last(&fixed));
    let mean_error = second_half_mean_error_m(&steered, TARGET_X_M);
    println!(
        "after {:.0} s: steered x = {:+.2} mm (target {:+.2} mm), left alone (spot fixed on the +x wing): x = {:+.2} mm; the steered swimmer rose {:.1} mm",
        settings.duration_s,
        1e3 * s[0],
        1e3 * TARGET_X_M,
        1e3 * f[0],
        1e3 * s[2]
    );
    println!(
        "steered: mean |x - target| over the second half {:.2} mm ({wall_s:.1} s wall for both runs)",
        1e3 * mean_error
    );
}

/// x of both runs and the spot centre against time.
fn plot(path: &std::path::Path, steered: &[Sample], fixed: &[Sample]) {
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).unwrap();
    let x_mm = |s: &Sample| 1e3 * s.centroid_m[0];
    let (lo, hi) = steered
        .iter()
        .chain(fixed)
        .flat_map(|s| [x_mm(s), 1e3 * s.spot_x_m])
        .chain([1e3 * TARGET_X_M])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let t_end = steered.last().map_or(1.0, |s| s.time_s);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "swimmer steered by moving the light spot",
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..t_end, (lo - 1.0)..(hi + 1.0))
        .unwrap();
    chart
        .configure_mesh()
        .x_desc("time, s")
        .y_desc("x, mm")
        .draw()
        .unwrap();
    let series = [
        (
            "steered: centroid x",
            BLUE,
            steered
                .iter()
                .map(|s| (s.time_s, x_mm(s)))
                .collect::<Vec<_>>(),
        ),
        (
            "steered: spot centre x",
            CYAN,
            steered
                .iter()
                .map(|s| (s.time_s, 1e3 * s.spot_x_m))
                .collect(),
        ),
        (
            "left alone (spot fixed on +x wing): centroid x",
            RED,
            fixed.iter().map(|s| (s.time_s, x_mm(s))).collect(),
        ),
        (
            "target x",
            BLACK,
            vec![(0.0, 1e3 * TARGET_X_M), (t_end, 1e3 * TARGET_X_M)],
        ),
    ];
    for (label, colour, points) in series {
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))
            .unwrap()
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    common::finish_plot(chart, &root, path);
}
