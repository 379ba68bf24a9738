//! Criterion benchmarks of the step cost (issue 7 item 2): one mechanics step against the
//! segment count (a clamped strip in a field, a free strip in water, the walker on a
//! floor, where contact detection dominates, a strip curled onto itself, where every
//! step solves piece–piece contacts), and one photochemistry column step
//! against the layer count. `cargo bench --bench step_cost`; throughput is per segment
//! (per layer), so linear cost shows as a constant time per element.
//!
//! Every segment count is timed over the same stretch of sim time: the steps of a fixed
//! window after the settling steps, replayed from a snapshot (the snapshot's clone is not
//! timed). Stepping on for as many steps as criterion asks would time each count at a
//! different stage of the run (criterion runs ~30 times more steps at 10 segments than
//! at 160): the cantilever's ringing decays from 2.5 to 1 Newton iteration per step, so
//! its coarse counts were timed settled and its fine ones ringing, which made a cost
//! linear per iteration look 29-fold over a 16-fold range.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gelsim::bench::{Setting, with_setting};
use gelsim::model::layers::LayerGrid;
use gelsim::model::material::Material;
use gelsim::model::photochem::{PhotoColumn, PhotoKinetics};
use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use std::hint::black_box;
use std::time::{Duration, Instant};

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

/// Mean time of one step of `yaml` at each segment count over the `window` steps that
/// follow `settle` steps (past start-up), replayed from a snapshot as often as criterion
/// asks for steps.
fn steps(c: &mut Criterion, name: &str, yaml: &str, counts: &[u32], settle: usize, window: usize) {
    let mut group = c.benchmark_group(name);
    for &n in counts {
        let mut start = Simulation::from_scene(&scene_at(yaml, n)).expect("builds");
        for _ in 0..settle {
            start.step().expect("steps");
        }
        group.throughput(Throughput::Elements(start.body().segments.len() as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            let mut sim = start.clone();
            let mut taken = 0;
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    if taken == window {
                        sim = start.clone();
                        taken = 0;
                    }
                    let t = Instant::now();
                    black_box(sim.step().expect("steps"));
                    total += t.elapsed();
                    taken += 1;
                }
                total
            })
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
        // 1 s of the ringing at 1 ms.
        1000,
    );
    steps(
        c,
        "step/swimmer_in_water",
        include_str!("../launch_configs/swimmer_lit.yaml"),
        &[15, 30, 60, 120],
        100,
        // Two and a half 1 Hz strokes at its 12.5 ms.
        200,
    );
    steps(
        c,
        "step/walker_on_floor",
        include_str!("../launch_configs/walker_floor_lit.yaml"),
        &[3, 6, 12, 24],
        200,
        // One 0.7 Hz gait cycle at 4 ms.
        357,
    );
    // The stability suite's 4800 mW/cm² curl: its pieces first touch each other at ≈ 3.9
    // s at 15 to 60 segments, and every step of the timed window (8–9 s) solves
    // piece–piece contacts (the conjugate-gradient path).
    let curl = include_str!("../launch_configs/strip_curl_bright.yaml");
    steps(
        c,
        "step/strip_curled_onto_itself",
        curl,
        &[15, 30, 60],
        800,
        // 1 s at 10 ms.
        100,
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
