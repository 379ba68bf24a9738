//! Criterion benchmarks of the step cost (issue 7 item 2): one mechanics step against the
//! segment count (a clamped strip in a field, a free strip in water, the walker on a
//! floor, where contact detection dominates), and one photochemistry column step
//! against the layer count. `cargo bench --bench step_cost`; throughput is per segment
//! (per layer), so linear cost shows as a constant time per element.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gelsim::bench::{Setting, with_setting};
use gelsim::model::layers::LayerGrid;
use gelsim::model::material::Material;
use gelsim::model::photochem::{PhotoColumn, PhotoKinetics};
use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use std::hint::black_box;
use std::time::Duration;

/// A shipped scene at `segments` (its own dt and layers).
fn scene_at(yaml: &str, segments: u32) -> Scene {
    let scene = Scene::from_yaml_str(yaml).expect("shipped scene");
    let setting = Setting {
        dt_s: scene.solver.dt_s,
        segments,
        layers: scene.solver.chemistry_layers,
    };
    with_setting(&scene, &setting)
}

/// One step of `yaml` at each segment count, after `settle` steps (past start-up).
fn steps(c: &mut Criterion, name: &str, yaml: &str, counts: &[u32], settle: usize) {
    let mut group = c.benchmark_group(name);
    for &n in counts {
        let mut sim = Simulation::from_scene(&scene_at(yaml, n)).expect("builds");
        for _ in 0..settle {
            sim.step().expect("steps");
        }
        group.throughput(Throughput::Elements(sim.body().segments.len() as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(sim.step().expect("steps")))
        });
    }
    group.finish();
}

fn mechanics(c: &mut Criterion) {
    steps(
        c,
        "step/cantilever_in_field",
        include_str!("../launch_configs/cantilever_elastica.yaml"),
        &[10, 20, 40, 80, 160],
        200,
    );
    steps(
        c,
        "step/swimmer_in_water",
        include_str!("../launch_configs/swimmer_lit.yaml"),
        &[15, 30, 60, 120],
        100,
    );
    steps(
        c,
        "step/walker_on_floor",
        include_str!("../launch_configs/walker_floor_lit.yaml"),
        &[3, 6, 12, 24],
        200,
    );
}

fn photochemistry(c: &mut Criterion) {
    let material = Material::sp1();
    let kinetics = PhotoKinetics::from_material(&material);
    // 96 mW/cm² on one face, the walker's light.
    let flux = material.photon_flux_einstein(960.0);
    let mut group = c.benchmark_group("photochemistry_column");
    for layers in [10usize, 20, 40, 80, 160] {
        let grid = LayerGrid::graded(5e-4, layers, 1e-6);
        let mut column = PhotoColumn::new(&grid);
        group.throughput(Throughput::Elements(layers as u64));
        group.bench_with_input(BenchmarkId::from_parameter(layers), &layers, |b, _| {
            b.iter(|| column.step(&grid, &kinetics, black_box(flux), 0.0, 0.5))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // Short windows: the suite stays within a few minutes on a shared 2-core machine.
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(20);
    targets = mechanics, photochemistry
}
criterion_main!(benches);
