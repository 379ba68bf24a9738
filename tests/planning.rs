//! Planning over lockstep simulations (issue 6): snapshots restore bit for bit, parallel
//! rollouts equal serial ones, the cross-entropy planner is a function of its seed, and
//! the waypoint controller walks the lit walker through the example's course. Sized for debug
//! builds: seconds of sim time per rollout.

use gelsim::plan::cem::{CemSettings, optimise};
use gelsim::plan::gait::Gait;
use gelsim::plan::path::distance;
use gelsim::plan::phototaxis::{PhototaxisSettings, second_half_mean_error_m, steer};
use gelsim::plan::rollout::{Parallel, Plan, Rollouts, Segment, Serial};
use gelsim::plan::walker_goal::WalkerGoal;
use gelsim::plan::waypoints::{Sample, WALKER_COURSE_M, WaypointSettings, follow};
use gelsim::scene::{Command, Light, Scene};
use gelsim::sim::Simulation;
use gelsim::sim::lockstep::{Advance, LocalSim, Lockstep};
use gelsim::sim::submodels::Drive;

const WALKER: &str = include_str!("../launch_configs/walker_floor_lit.yaml");

/// The lit walker on the floor, driven by commands.
fn walker() -> LocalSim {
    let scene = Scene::from_yaml_str(WALKER).unwrap();
    LocalSim::new(Simulation::from_scene_for(&scene, Drive::Commanded).unwrap())
}

const GAIT: Gait = Gait {
    amplitude_t: 0.016,
    frequency_hz: 0.7,
};

/// Walk, turn, and switch the light off: field, contact and chemistry all change.
fn plan() -> Plan {
    vec![
        Segment {
            commands: vec![GAIT.turn(0.3)],
            advance: Advance::Duration(0.5),
        },
        Segment {
            commands: vec![
                GAIT.walk(0.3),
                Command::Light(Light::new("bottom", [0.0, 0.0, 1.0], 0.0, None)),
            ],
            advance: Advance::Steps(150),
        },
    ]
}

#[test]
fn a_restored_snapshot_replays_bit_for_bit() {
    let mut sim = walker();
    let initial = sim.step(&[], Advance::Steps(0)).unwrap();
    sim.step(&[GAIT.walk(0.0)], Advance::Duration(1.0)).unwrap();
    let snapshot = sim.snapshot().unwrap();
    let at_snapshot = sim.step(&[], Advance::Steps(0)).unwrap();
    let first: Vec<_> = plan()
        .iter()
        .map(|s| sim.step(&s.commands, s.advance).unwrap())
        .collect();
    assert_ne!(
        first.last(),
        Some(&at_snapshot),
        "the plan moves the walker"
    );
    assert_eq!(sim.restore(&snapshot).unwrap(), at_snapshot);
    let second: Vec<_> = plan()
        .iter()
        .map(|s| sim.step(&s.commands, s.advance).unwrap())
        .collect();
    // Every field of every observation (poses of all pieces, field, SP), exactly.
    assert_eq!(first, second);
    assert_eq!(sim.reset().unwrap(), initial);
}

#[test]
fn parallel_rollouts_equal_serial_ones_bit_for_bit() {
    let mut sim = walker();
    sim.step(&[GAIT.walk(0.0)], Advance::Duration(0.5)).unwrap();
    let from = sim.snapshot().unwrap();
    let plans: Vec<Plan> = [-0.2, 0.0, 0.2]
        .iter()
        .map(|h| {
            vec![Segment {
                commands: vec![GAIT.turn(*h)],
                advance: Advance::Duration(1.0),
            }]
        })
        .collect();
    let serial = Serial(sim).rollouts(&from, &plans);
    let parallel = Parallel::new(2).unwrap().rollouts(&from, &plans);
    let serial: Vec<_> = serial.into_iter().map(Result::unwrap).collect();
    let parallel: Vec<_> = parallel.into_iter().map(Result::unwrap).collect();
    assert_eq!(serial, parallel);
    assert_ne!(
        serial[0], serial[2],
        "different headings, different outcomes"
    );
}

#[test]
fn cem_plan_is_a_function_of_the_seed() {
    let problem = WalkerGoal {
        goal_m: [0.3e-3, 0.1e-3],
        segments: 1,
        turn_s: 0.5,
        walk_s: 1.0,
        frequency_hz: (0.3, 0.7),
        amplitude_t: (0.0115, 0.016),
        heading_rad: (-0.5, 0.5),
    };
    let settings = |seed| CemSettings {
        population: 4,
        elites: 2,
        iterations: 2,
        initial_std: 0.3,
        min_std: 0.02,
        seed,
    };
    let mut sim = walker();
    let from = sim.snapshot().unwrap();
    let mut pool = Parallel::new(2).unwrap();
    let a = optimise(&mut pool, &from, &problem, &settings(7), |_| {});
    let b = optimise(&mut Serial(sim), &from, &problem, &settings(7), |_| {});
    let c = optimise(&mut pool, &from, &problem, &settings(8), |_| {});
    assert_eq!(a.rollouts, 8);
    assert!(a.cost.is_finite());
    // Same seed: the same plan, cost and search history, on two threads or on one.
    assert_eq!(a, b);
    assert_ne!(a.params, c.params, "another seed samples other candidates");
}

#[test]
fn waypoint_controller_walks_the_example_course() {
    let course = WALKER_COURSE_M;
    let length_m: f64 = std::iter::once([0.0, 0.0])
        .chain(course)
        .collect::<Vec<_>>()
        .windows(2)
        .map(|w| distance(w[0], w[1]))
        .sum();
    let mut settings = WaypointSettings::walker();
    // A budget of twice the time of walking the polyline at 75 µm/s (117 s), a speed far
    // below the walker's 0.65 mm/s at 16 mT: only a walker that wanders or tumbles runs
    // out of time. The course takes ≈ 23 s, most of it turning.
    settings.time_limit_s = 2.0 * length_m / 75e-6;
    let mut sim = walker();
    let report = follow(&mut sim, &course, &settings, |_| {}).unwrap();
    println!(
        "reached at {:?} s, path error mean {:.3} mm, max {:.3} mm",
        report.reached_s,
        1e3 * report.path_error.mean_m,
        1e3 * report.path_error.max_m
    );
    assert_eq!(
        report.reached_s.len(),
        course.len(),
        "{:?}",
        report.reached_s
    );
    // Reached means the centroid was within the reach radius (0.5 mm, see
    // `WaypointSettings::walker`) at a decision.
    for (t, w) in report.reached_s.iter().zip(&course) {
        let at = |s: &&Sample| s.time_s <= *t;
        let p = report
            .samples
            .iter()
            .rfind(at)
            .map_or([0.0; 2], |s| s.position_m);
        assert!(distance(p, *w) <= settings.reach_radius_m, "{p:?} vs {w:?}");
    }
}

/// A walk ends at the period in which the walker comes within the reach radius: from rest
/// it advances 0.58 mm over its first field period and 0.93 mm over its second (16 mT,
/// 0.7 Hz), so a waypoint 0.6 mm ahead is reached after one period, where walking on for
/// the full two periods of a walk would step across the 0.5 mm circle to 0.9 mm beyond.
#[test]
fn a_walk_ends_at_the_period_it_reaches_its_waypoint() {
    let mut settings = WaypointSettings::walker();
    settings.time_limit_s = 2.0 * settings.gait.period_s();
    let mut sim = walker();
    let report = follow(&mut sim, &[[0.6e-3, 0.0]], &settings, |_| {}).unwrap();
    assert_eq!(report.reached_s.len(), 1, "{:?}", report.samples);
    assert_eq!(
        report.samples.len(),
        1,
        "one period walked: {:?}",
        report.samples
    );
}

/// The phototaxis controller (thesis §5.5) on the shipped `swimmer_phototaxis` scene,
/// toward x = −4 mm, the side opposite the scene's lit wing: over the second half of its
/// 60 s the swimmer stays on average within the 5 mm band in which the wanted tilt is
/// proportional to the distance (beyond it the controller asks for its largest tilt),
/// while the swimmer left alone drifts out of that band toward its spot.
#[test]
fn phototaxis_controller_keeps_the_swimmer_near_its_target() {
    const TARGET_X_M: f64 = -4e-3;
    let scene =
        Scene::from_yaml_str(include_str!("../launch_configs/swimmer_phototaxis.yaml")).unwrap();
    let secondary = scene.lights.iter().find(|l| l.name == "secondary").unwrap();
    let settings = PhototaxisSettings::following(secondary).unwrap();
    let start = LocalSim::new(Simulation::from_scene_for(&scene, Drive::Commanded).unwrap());
    let samples = steer(&mut start.clone(), TARGET_X_M, &settings, |_| {}).unwrap();
    let mean_error_m = second_half_mean_error_m(&samples, TARGET_X_M);
    let band_m = settings.max_tilt_rad / settings.tilt_per_m;
    let mut alone = start.clone();
    let left = alone
        .step(&[], Advance::Duration(settings.duration_s))
        .unwrap()
        .centroid_m[0];
    println!(
        "phototaxis: mean |x − target| {:.2} mm over the second half (band {:.1} mm); left alone x = {:+.2} mm",
        1e3 * mean_error_m,
        1e3 * band_m,
        1e3 * left
    );
    assert!(mean_error_m < band_m, "{mean_error_m} m");
    assert!((left - TARGET_X_M).abs() > band_m, "left alone: {left} m");
}
