//! The work–precision plot of a [`Report`]: real-time factor against the headline
//! error, one series per resolution, as SVG text.

use super::Report;
use plotters::prelude::*;

/// Real-time factor the issue asks of the default scenes (drawn as a guide line).
pub const TARGET_REAL_TIME_FACTOR: f64 = 100.0;
/// Error the issue allows the default scenes (drawn as a guide line).
pub const TARGET_ERROR: f64 = 0.02;

/// Render `report` as an SVG document.
pub fn svg(report: &Report) -> Result<String, Box<dyn std::error::Error>> {
    let points: Vec<(u32, f64, f64)> = report
        .runs
        .iter()
        .filter_map(|r| r.as_ref().ok())
        .map(|(run, e)| {
            let err = e.headline(report.length_m).max(1e-9);
            (run.setting.segments, err, run.real_time_factor())
        })
        .collect();
    let bounds = |values: &mut dyn Iterator<Item = f64>| {
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
    };
    let (e_lo, e_hi) = bounds(&mut points.iter().map(|p| p.1).chain([TARGET_ERROR]));
    let (r_lo, r_hi) = bounds(&mut points.iter().map(|p| p.2).chain([TARGET_REAL_TIME_FACTOR]));
    let mut segments: Vec<u32> = points.iter().map(|p| p.0).collect();
    segments.sort_unstable();
    segments.dedup();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (820, 520)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{}: speed against error", report.scene),
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (e_lo / 2.0..e_hi * 2.0).log_scale(),
                (r_lo / 2.0..r_hi * 2.0).log_scale(),
            )?;
        chart
            .configure_mesh()
            .x_desc("relative error against the reference (max of leg-span amplitude, mean velocity; tip/length if static)")
            .y_desc("real-time factor (sim s per CPU s)")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .draw()?;
        let guide = BLACK.mix(0.4);
        chart.draw_series(LineSeries::new(
            [
                (e_lo / 2.0, TARGET_REAL_TIME_FACTOR),
                (e_hi * 2.0, TARGET_REAL_TIME_FACTOR),
            ],
            guide.stroke_width(1),
        ))?;
        chart.draw_series(LineSeries::new(
            [(TARGET_ERROR, r_lo / 2.0), (TARGET_ERROR, r_hi * 2.0)],
            guide.stroke_width(1),
        ))?;
        for (k, n) in segments.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| p.0 == *n)
                        .map(|p| Circle::new((p.1, p.2), 5, color.filled())),
                )?
                .label(format!("{n} segments per limb/strip"))
                .legend(move |(x, y)| Circle::new((x, y), 5, color.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(text)
}
