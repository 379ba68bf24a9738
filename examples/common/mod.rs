//! Shared by the planning examples: the output folder, commanded shipped scenes, CSV.

use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use gelsim::sim::submodels::Drive;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The folder named by the first argument (default `target/planning`), created.
pub fn out_dir() -> PathBuf {
    let dir = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("target/planning"), PathBuf::from);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// The shipped scene `launch_configs/<name>.yaml`.
pub fn shipped_scene(name: &str) -> Scene {
    let path = format!("{}/launch_configs/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Scene::from_yaml_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The shipped scene `launch_configs/<name>.yaml`, built to be driven by commands.
pub fn commanded(name: &str) -> Simulation {
    Simulation::from_scene_for(&shipped_scene(name), Drive::Commanded).unwrap()
}

/// Write `rows` under `header` (comma-separated) to `path`.
pub fn write_csv(path: &Path, header: &str, rows: impl IntoIterator<Item = String>) {
    let mut f =
        BufWriter::new(File::create(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())));
    writeln!(f, "{header}").unwrap();
    for row in rows {
        writeln!(f, "{row}").unwrap();
    }
    f.flush().unwrap();
    println!("wrote {}", path.display());
}

/// A plot's x–y chart, m or mm on both axes.
pub type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draw the chart's legend (upper left), write the SVG to `path` and say so.
pub fn finish_plot<'a, 'b: 'a>(
    mut chart: Chart<'a, 'b>,
    root: &DrawingArea<SVGBackend<'b>, Shift>,
    path: &Path,
) {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()
        .unwrap();
    drop(chart);
    root.present().unwrap();
    println!("wrote {}", path.display());
}
