//! Closed-loop waypoint following for the walker: when the heading is off the bearing to
//! the next waypoint by more than a threshold it turns (steering bias, thesis fig. 4.3),
//! unless walking on along the heading would already pass within the reach radius;
//! otherwise it walks toward the waypoint; decisions fall on whole field periods.

use super::gait::{Gait, wrap_angle};
use super::path::{PathError, Point, distance};
use crate::sim::lockstep::{Advance, Lockstep};
use crate::sim::observation::Observation;

/// The course of the waypoint example and test, world x–y, m: from the start (origin,
/// heading +x) 1.5 mm ahead, then 45° left, then 90° left; 4.4 mm of polyline, about a
/// minute at the walker's 16 mT speed.
pub const WALKER_COURSE_M: [Point; 3] = [[1.5e-3, 0.0], [2.5e-3, 1.0e-3], [2.5e-3, 2.5e-3]];

/// How the controller decides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaypointSettings {
    /// Field that walks (and, with the bias, turns) the walker.
    pub gait: Gait,
    /// A waypoint counts as reached when the centroid is this close, m.
    pub reach_radius_m: f64,
    /// Heading error above which the walker turns instead of walking (unless walking on
    /// would pass within the reach radius), rad.
    pub turn_threshold_rad: f64,
    /// Largest heading change commanded by one turn, rad.
    pub max_turn_rad: f64,
    /// Field periods one turn command is held.
    pub turn_periods: u32,
    /// Field periods walked between decisions (fewer when the waypoint is reached first).
    pub walk_periods: u32,
    /// No decision after this sim time, even if waypoints are left, s.
    pub time_limit_s: f64,
}

/// What the controller commanded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Rotating field in the vertical plane toward the waypoint.
    Walk,
    /// The same plus the steering bias toward the new heading.
    Turn,
}

/// The state after one field period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Sim time, s.
    pub time_s: f64,
    /// Centroid in the world x–y plane, m.
    pub position_m: Point,
    /// Heading (yaw of the body x axis), rad.
    pub heading_rad: f64,
    /// Action in force over the period.
    pub action: Action,
    /// Index of the waypoint being approached.
    pub target: usize,
}

/// How a run went.
#[derive(Debug, Clone, PartialEq)]
pub struct FollowReport {
    /// Centroid at the start, m.
    pub start_m: Point,
    /// One sample per field period.
    pub samples: Vec<Sample>,
    /// Sim time at which each waypoint was reached, in order, s (fewer than the waypoints
    /// if the time limit came first).
    pub reached_s: Vec<f64>,
    /// Distance of the samples from the polyline start → waypoints.
    pub path_error: PathError,
}

fn position(o: &Observation) -> Point {
    [o.centroid_m[0], o.centroid_m[1]]
}

/// Walk `sim` through `waypoints` (world x–y, m) in order.
pub fn follow<L: Lockstep>(
    sim: &mut L,
    waypoints: &[Point],
    settings: &WaypointSettings,
    mut progress: impl FnMut(&Sample),
) -> Result<FollowReport, L::Error> {
    let s = settings;
    let period_s = s.gait.period_s();
    let mut obs = sim.step(&[], Advance::Steps(0))?;
    let start_m = position(&obs);
    let mut samples = Vec::new();
    let mut reached_s = Vec::new();
    while reached_s.len() < waypoints.len() && obs.time_s < s.time_limit_s {
        let target = reached_s.len();
        let here = position(&obs);
        let goal = waypoints[target];
        if distance(here, goal) <= s.reach_radius_m {
            reached_s.push(obs.time_s);
            continue;
        }
        let bearing = (goal[1] - here[1]).atan2(goal[0] - here[0]);
        let error = wrap_angle(bearing - obs.heading_rad);
        // Near the waypoint the bearing swings with every sideways step of the turns, so a
        // heading that would pass within the reach radius anyway is walked on.
        let passes =
            error.cos() > 0.0 && distance(here, goal) * error.sin().abs() < s.reach_radius_m;
        let off_bearing = error.abs() > s.turn_threshold_rad;
        let (action, command, periods) = if off_bearing && !passes {
            let heading = obs.heading_rad + error.clamp(-s.max_turn_rad, s.max_turn_rad);
            (Action::Turn, s.gait.turn(heading), s.turn_periods)
        } else {
            // Off the bearing but passing: walk on along the heading (a field far off the
            // body would tumble it); otherwise along the bearing.
            let along = if off_bearing {
                obs.heading_rad
            } else {
                bearing
            };
            (Action::Walk, s.gait.walk(along), s.walk_periods)
        };
        for k in 0..periods {
            let commands = if k == 0 {
                std::slice::from_ref(&command)
            } else {
                &[]
            };
            obs = sim.step(commands, Advance::Duration(period_s))?;
            let sample = Sample {
                time_s: obs.time_s,
                position_m: position(&obs),
                heading_rad: obs.heading_rad,
                action,
                target,
            };
            progress(&sample);
            samples.push(sample);
            if action == Action::Walk && distance(sample.position_m, goal) <= s.reach_radius_m {
                break;
            }
        }
    }
    let mut reference = vec![start_m];
    reference.extend_from_slice(waypoints);
    let trajectory: Vec<Point> = samples.iter().map(|s| s.position_m).collect();
    Ok(FollowReport {
        start_m,
        path_error: PathError::of(&trajectory, &reference),
        samples,
        reached_s,
    })
}

impl WaypointSettings {
    /// Settings for the lit `sp1_walker` cross on the floor (`walker_floor_lit.yaml`).
    /// 16 mT, 0.7 Hz: the field at which it walks clearly (0.65 mm/s, README's thesis table).
    /// Reach radius 0.5 mm, checked after every period of a walk: the walker advances
    /// ≈ 0.9 mm a period, less than the circle's diameter, so a walk aimed at the waypoint
    /// cannot step across it. A turn pivots the body about a foot and throws the centroid
    /// sideways, so turns are limited to 15°, held 2 periods.
    /// A 10° threshold keeps the walk field within 10° of the body: with the field 30°
    /// off the body the gait breaks into tumbling.
    pub fn walker() -> Self {
        WaypointSettings {
            gait: Gait {
                amplitude_t: 0.016,
                frequency_hz: 0.7,
            },
            reach_radius_m: 0.5e-3,
            turn_threshold_rad: 10f64.to_radians(),
            max_turn_rad: 15f64.to_radians(),
            turn_periods: 2,
            walk_periods: 2,
            time_limit_s: 600.0,
        }
    }
}
