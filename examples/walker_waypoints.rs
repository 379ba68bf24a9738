//! Walker waypoint following: the lit cross walker (`walker_floor_lit.yaml`, driven by
//! commands) walks through three waypoints on the floor, steered by field commands.
//!
//! `cargo run --release --example walker_waypoints [-- OUT_DIR]` (default
//! `target/planning`): writes `waypoints.csv` (one row per field period) and
//! `waypoints.svg`, and prints the time to each waypoint and the path error.

mod common;

use gelsim::plan::waypoints::{Action, Sample, WALKER_COURSE_M, WaypointSettings, follow};
use gelsim::sim::lockstep::LocalSim;
use plotters::prelude::*;

fn main() {
    let out = common::out_dir();
    let settings = WaypointSettings::walker();
    let mut sim = LocalSim::new(common::commanded("walker_floor_lit"));
    let wall = std::time::Instant::now();
    let report = follow(&mut sim, &WALKER_COURSE_M, &settings, |s| {
        eprintln!(
            "t {:6.1} s  x {:6.3} y {:6.3} mm  heading {:6.1} deg  {:?} to waypoint {}",
            s.time_s,
            1e3 * s.position_m[0],
            1e3 * s.position_m[1],
            s.heading_rad.to_degrees(),
            s.action,
            s.target + 1
        );
    })
    .unwrap();
    let wall_s = wall.elapsed().as_secs_f64();
    common::write_csv(
        &out.join("waypoints.csv"),
        "time_s,x_m,y_m,heading_rad,action,target",
        report.samples.iter().map(|s| {
            format!(
                "{},{},{},{},{},{}",
                s.time_s,
                s.position_m[0],
                s.position_m[1],
                s.heading_rad,
                match s.action {
                    Action::Walk => "walk",
                    Action::Turn => "turn",
                },
                s.target
            )
        }),
    );
    plot(
        &out.join("waypoints.svg"),
        report.start_m,
        &report.samples,
        &settings,
    );
    for (i, t) in report.reached_s.iter().enumerate() {
        println!("waypoint {} reached at t = {t:.1} s", i + 1);
    }
    let last_s = report.samples.last().map_or(0.0, |s| s.time_s);
    println!(
        "reached {}/{} waypoints (within {:.2} mm) in {last_s:.1} s of sim time ({wall_s:.1} s wall, real-time factor {:.1})",
        report.reached_s.len(),
        WALKER_COURSE_M.len(),
        1e3 * settings.reach_radius_m,
        last_s / wall_s
    );
    println!(
        "path error from the polyline start -> waypoints: mean {:.3} mm, max {:.3} mm",
        1e3 * report.path_error.mean_m,
        1e3 * report.path_error.max_m
    );
}

/// Trajectory (mm), waypoints with their reach circles and the reference polyline.
fn plot(path: &std::path::Path, start_m: [f64; 2], samples: &[Sample], s: &WaypointSettings) {
    let root = SVGBackend::new(path, (700, 700)).into_drawing_area();
    root.fill(&WHITE).unwrap();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "walker waypoint following (centroid, mm)",
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(-0.5f64..3.5, -0.5f64..3.5)
        .unwrap();
    chart
        .configure_mesh()
        .x_desc("x, mm")
        .y_desc("y, mm")
        .draw()
        .unwrap();
    let mm = |p: [f64; 2]| (1e3 * p[0], 1e3 * p[1]);
    let mut reference = vec![mm(start_m)];
    reference.extend(WALKER_COURSE_M.iter().map(|p| mm(*p)));
    chart
        .draw_series(LineSeries::new(reference, BLACK.stroke_width(1)))
        .unwrap()
        .label("reference path")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    chart
        .draw_series(LineSeries::new(
            std::iter::once(mm(start_m)).chain(samples.iter().map(|s| mm(s.position_m))),
            BLUE.stroke_width(2),
        ))
        .unwrap()
        .label("walker centroid")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    let r_px = |chart: &ChartContext<_, _>| {
        let (a, _) = chart.backend_coord(&(0.0, 0.0));
        let (b, _) = chart.backend_coord(&(1e3 * s.reach_radius_m, 0.0));
        b - a
    };
    let radius = r_px(&chart);
    chart
        .draw_series(
            WALKER_COURSE_M
                .iter()
                .map(|p| Circle::new(mm(*p), radius, RED.stroke_width(1))),
        )
        .unwrap()
        .label("waypoint reach circle")
        .legend(|(x, y)| Circle::new((x + 10, y), 5, RED));
    common::finish_plot(chart, &root, path);
}
