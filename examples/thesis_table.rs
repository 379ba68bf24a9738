//! Measured walker speeds and swimmer displacements beside the thesis's figures, as the
//! Markdown table in the README; then the lit walker's speed over the same field grid at
//! three magnetizations, which shows what the `sp1_walker` calibration trades (a walker
//! that lifts its feet walks at the thesis's speeds but flips over at low frequency).
//!
//! `cargo run --release --example thesis_table` (about two minutes on two cores). Every row
//! runs a shipped scene from `launch_configs/`, edited only where the row says.

use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::thread;

/// Start-up transient skipped before measuring a walker, s.
const SETTLE_S: f64 = 10.0;
/// Walker measuring window after the transient, s.
const WINDOW_S: f64 = 30.0;
/// Swimmer: drive period, skipped cycles and measured cycles.
const SWIM_PERIOD_S: f64 = 1.0;
const SWIM_SKIP: usize = 5;
const SWIM_CYCLES: usize = 5;
/// Swimmer body length, m.
const SWIMMER_LENGTH_M: f64 = 0.030;

fn scene(name: &str, edits: &[(&str, String)]) -> Scene {
    let path = format!("{}/launch_configs/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{name}: no {from:?}");
        text = text.replace(from, to);
    }
    Scene::from_yaml_str(&text).unwrap()
}

/// What a walker does over the window after the transient.
struct Gait {
    /// Mean centroid velocity, m/s.
    velocity: [f64; 3],
    /// The hub turned upside down (its normal below the horizontal) at some sample.
    flipped: bool,
    /// Largest pitch of the hub (tilt of its normal in the world z–x plane), degrees.
    max_pitch_deg: f64,
}

/// Sampling interval of the flip check, s (a flip takes about a field period).
const FLIP_CHECK_S: f64 = 0.05;

/// Run `scene` through the transient and the window.
fn walker_gait(scene: &Scene) -> Gait {
    let mut sim = Simulation::from_scene(scene).unwrap();
    sim.run_until(SETTLE_S, |_| {}).unwrap();
    let a = sim.observe().centroid_m;
    let mut flipped = false;
    let mut max_pitch_deg: f64 = 0.0;
    let samples = (WINDOW_S / FLIP_CHECK_S).round() as usize;
    for k in 1..=samples {
        sim.run_until(SETTLE_S + k as f64 * FLIP_CHECK_S, |_| {})
            .unwrap();
        let [x, y, z, w] = sim.observe().orientation_xyzw;
        let hub = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
        let normal = hub * Vector3::z();
        flipped |= normal.z < 0.0;
        max_pitch_deg = max_pitch_deg.max(normal.x.atan2(normal.z).to_degrees().abs());
    }
    let b = sim.observe().centroid_m;
    Gait {
        velocity: std::array::from_fn(|k| (b[k] - a[k]) / WINDOW_S),
        flipped,
        max_pitch_deg,
    }
}

/// Mean centroid velocity over the window after the transient, m/s.
fn walker_velocity(scene: &Scene) -> [f64; 3] {
    walker_gait(scene).velocity
}

/// Heading change of each 30° increment of the steering program, degrees.
fn steering_turns() -> Vec<f64> {
    let mut sim = Simulation::from_scene(&scene("walker_steering", &[])).unwrap();
    [15.0, 55.0, 95.0, 135.0]
        .iter()
        .map(|t| {
            sim.run_until(*t, |_| {}).unwrap();
            sim.observe().heading_rad.to_degrees()
        })
        .collect::<Vec<_>>()
        .windows(2)
        .map(|w| w[1] - w[0])
        .collect()
}

/// Net centroid displacement per drive cycle, in body lengths (x, z).
fn swimmer_per_cycle(name: &str) -> (f64, f64) {
    let mut sim = Simulation::from_scene(&scene(name, &[])).unwrap();
    sim.run_until(SWIM_SKIP as f64 * SWIM_PERIOD_S, |_| {})
        .unwrap();
    let a = sim.observe().centroid_m;
    sim.run_until((SWIM_SKIP + SWIM_CYCLES) as f64 * SWIM_PERIOD_S, |_| {})
        .unwrap();
    let b = sim.observe().centroid_m;
    let per = |k: usize| (b[k] - a[k]) / (SWIM_CYCLES as f64 * SWIMMER_LENGTH_M);
    (per(0), per(2))
}

/// The thesis's field grid (fig. 4.2F): amplitude, T, and frequency, Hz.
fn field_grid() -> Vec<(f64, f64)> {
    [0.0115, 0.0145, 0.016]
        .iter()
        .flat_map(|b| [0.3, 0.5, 0.7].map(|f| (*b, f)))
        .collect()
}

/// The lit walker's gait at every point of the field grid, with the magnetization of
/// its preset or `magnetization_a_per_m`, in parallel.
fn gaits_over_field_grid(magnetization_a_per_m: Option<f64>) -> Vec<Gait> {
    thread::scope(|s| {
        let jobs: Vec<_> = field_grid()
            .into_iter()
            .map(|(b, f)| {
                s.spawn(move || {
                    let mut edits = vec![
                        ("amplitude_t: 0.0145", format!("amplitude_t: {b}")),
                        ("frequency_hz: 0.7", format!("frequency_hz: {f}")),
                    ];
                    if let Some(m) = magnetization_a_per_m {
                        edits.push((
                            "preset: sp1_walker",
                            format!("preset: sp1_walker\n  magnetization_a_per_m: {m}"),
                        ));
                    }
                    walker_gait(&scene("walker_floor_lit", &edits))
                })
            })
            .collect();
        jobs.into_iter().map(|j| j.join().unwrap()).collect()
    })
}

/// Pre-exposure intensities of the lit walker, mW/cm² (the steps of fig. 4.4E–F).
const INTENSITIES_MW_PER_CM2: [f64; 4] = [48.0, 96.0, 144.0, 192.0];

/// Incline scenes and their pre-exposure intensity, mW/cm²: the flat floor's 96, and the
/// shipped 192, which bends the legs more (rest curvature ≈ 148 instead of ≈ 85 1/m).
const INCLINE_RUNS: [(&str, f64); 4] = [
    ("walker_incline_up", 96.0),
    ("walker_incline_down", 96.0),
    ("walker_incline_up", 192.0),
    ("walker_incline_down", 192.0),
];

/// Windows of the SP2 walker's full run (the scene as shipped: flat, lit from t = 0), s.
const SP2_WINDOWS_S: [(f64, f64); 5] = [
    (0.0, 300.0),
    (300.0, 900.0),
    (900.0, 1800.0),
    (1800.0, 2400.0),
    (2400.0, 3600.0),
];

/// The shipped SP2 scene: its mean velocity along x over each of [`SP2_WINDOWS_S`], m/s,
/// and when its hub first turned upside down, s (sampled every 5 s).
fn sp2_lit_from_flat() -> (Vec<f64>, Option<f64>) {
    let mut sim = Simulation::from_scene(&scene("walker_sp2_transient", &[])).unwrap();
    let mut flipped_at = None;
    // Sample times, not the sim's clock, drive the loop: the sim stops within half a step
    // of each.
    let mut sampled_to = 0.0;
    let mut run_to = |sim: &mut Simulation, until: f64| {
        while sampled_to < until {
            sampled_to = (sampled_to + 5.0_f64).min(until);
            sim.run_until(sampled_to, |_| {}).unwrap();
            let [x, y, z, w] = sim.observe().orientation_xyzw;
            let n = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)) * Vector3::z();
            if n.z < 0.0 && flipped_at.is_none() {
                flipped_at = Some(sim.time_s());
            }
        }
    };
    let speeds = SP2_WINDOWS_S
        .iter()
        .map(|(from, to)| {
            run_to(&mut sim, *from);
            let a = sim.observe().centroid_m[0];
            run_to(&mut sim, *to);
            (sim.observe().centroid_m[0] - a) / (to - from)
        })
        .collect();
    (speeds, flipped_at)
}

/// Walker magnetizations of the second table, A/m: the preset's and two above it.
const MAGNETIZATIONS_A_PER_M: [f64; 3] = [30.0, 40.0, 50.0];

/// Second table: mean speed along x and largest pitch, or "flips", over the field grid
/// for each magnetization (what the `sp1_walker` calibration trades).
fn print_magnetization_map() {
    let grid = field_grid();
    let header: Vec<String> = grid
        .iter()
        .map(|(b, f)| format!("{:.1} mT, {f} Hz", 1e3 * b))
        .collect();
    println!();
    println!("| M (A/m) | {} |", header.join(" | "));
    println!("|---|{}", "---|".repeat(grid.len()));
    for m in MAGNETIZATIONS_A_PER_M {
        let cells: Vec<String> = gaits_over_field_grid(Some(m))
            .iter()
            .map(|g| {
                if g.flipped {
                    "flips".to_string()
                } else {
                    format!("{:.2}, {:.0}°", 1e3 * g.velocity[0], g.max_pitch_deg)
                }
            })
            .collect();
        println!("| {m} | {} |", cells.join(" | "));
    }
}

fn main() {
    let grid = field_grid();
    let speeds: Vec<[f64; 3]> = gaits_over_field_grid(None)
        .iter()
        .map(|g| g.velocity)
        .collect();
    let by_light: Vec<[f64; 3]> = thread::scope(|s| {
        let jobs: Vec<_> = INTENSITIES_MW_PER_CM2
            .iter()
            .map(|i| {
                s.spawn(move || {
                    let edit = (
                        "intensity_mw_per_cm2: 96",
                        format!("intensity_mw_per_cm2: {i}"),
                    );
                    walker_velocity(&scene("walker_floor_lit", &[edit]))
                })
            })
            .collect();
        jobs.into_iter().map(|j| j.join().unwrap()).collect()
    });
    let (dark, inclines, sp2, turns, swim) = thread::scope(|s| {
        let dark = s.spawn(|| walker_velocity(&scene("walker_floor_dark", &[])));
        let sp2 = s.spawn(sp2_lit_from_flat);
        let inclines: Vec<_> = INCLINE_RUNS
            .iter()
            .map(|(name, i)| {
                s.spawn(move || {
                    let edit = (
                        "intensity_mw_per_cm2: 192",
                        format!("intensity_mw_per_cm2: {i}"),
                    );
                    walker_velocity(&scene(name, &[edit]))
                })
            })
            .collect();
        let turns = s.spawn(steering_turns);
        let swim = s.spawn(|| {
            [
                "swimmer_flat",
                "swimmer_lit",
                "swimmer_stiff_wing",
                "swimmer_phototaxis",
            ]
            .map(swimmer_per_cycle)
        });
        (
            dark.join().unwrap(),
            inclines
                .into_iter()
                .map(|j| j.join().unwrap())
                .collect::<Vec<_>>(),
            sp2.join().unwrap(),
            turns.join().unwrap(),
            swim.join().unwrap(),
        )
    });
    let mm_s = |v: f64| format!("{:.3}", 1e3 * v);
    let slope = 9.0_f64.to_radians();
    let along_slope = |v: &[f64; 3]| v[0] * slope.cos() + v[2] * slope.sin();
    println!("| Case (scene) | gelsim | Thesis |");
    println!("|---|---|---|");
    for ((b, f), v) in grid.iter().zip(&speeds) {
        println!(
            "| lit walker, {:.1} mT, {f} Hz (`walker_floor_lit`) | {} mm/s | 0.7–2 mm/s over this grid, rising with f and B (fig. 4.2F) |",
            1e3 * b,
            mm_s(v[0])
        );
    }
    for (i, v) in INTENSITIES_MW_PER_CM2.iter().zip(&by_light) {
        println!(
            "| lit walker pre-exposed at {i} mW/cm², 14.5 mT, 0.7 Hz (`walker_floor_lit`) | {} mm/s | bends and walks faster with more light: 0.7 mm/s after 10 min at 96 mW/cm², 1.2 mm/s after 48→192 mW/cm² in steps (fig. 4.4D–F) |",
            mm_s(v[0])
        );
    }
    println!(
        "| flat walker, dark, 14.5 mT, 0.7 Hz (`walker_floor_dark`) | {} mm/s | no response when flat (§4.3.3) |",
        mm_s(dark[0])
    );
    for ((name, i), v) in INCLINE_RUNS.iter().zip(&inclines) {
        let (way, thesis) = match *name {
            "walker_incline_up" => ("up", "climbs, at a different speed than descending"),
            _ => ("down", "descends"),
        };
        println!(
            "| lit walker {way} a 9° incline, pre-exposed at {i} mW/cm² (`{name}`) | {} mm/s along the slope | {thesis} (fig. 4.6B) |",
            mm_s(along_slope(v))
        );
    }
    let (sp2_speeds, sp2_flipped_at) = sp2;
    let flip = sp2_flipped_at.map_or("stays upright".to_string(), |t| {
        format!("turns upside down at {t:.0} s")
    });
    for ((from, to), v) in SP2_WINDOWS_S.iter().zip(&sp2_speeds) {
        println!(
            "| SP2 walker as shipped (flat, lit from t = 0; {flip}), {from}–{to} s (`walker_sp2_transient`) | {} mm/s | bends, walks, then loses its walking ability (fig. 4.4B–D) |",
            mm_s(*v)
        );
    }
    println!(
        "| steering, three commanded 30° increments (`walker_steering`) | {} deg | 30°, 30°, 30° (fig. 4.3A) |",
        turns
            .iter()
            .map(|t| format!("{t:.1}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let [flat, lit, stiff, taxis] = swim;
    println!(
        "| flat swimmer, dark (`swimmer_flat`) | x {:+.1e}, z {:+.1e} body lengths per cycle | no net displacement (fig. 5.3b) |",
        flat.0, flat.1
    );
    println!(
        "| light-bent swimmer (`swimmer_lit`) | x {:+.1e}, z {:+.1e} body lengths per cycle | net motion along +z (fig. 5.4b) |",
        lit.0, lit.1
    );
    println!(
        "| flat swimmer, +x wing 4× stiffer (`swimmer_stiff_wing`) | x {:+.1e}, z {:+.1e} body lengths per cycle | toward the stiffer wing (fig. 5.7c–d, stiffness alone) |",
        stiff.0, stiff.1
    );
    println!(
        "| swimmer with a light spot on the +x wing (`swimmer_phototaxis`) | x {:+.1e}, z {:+.1e} body lengths per cycle | toward the lit, stiffer wing (fig. 5.7b) |",
        taxis.0, taxis.1
    );
    print_magnetization_map();
}
