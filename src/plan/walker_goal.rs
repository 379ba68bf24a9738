//! Reaching a goal in the plane with the walker, as a [`Problem`]: each plan segment has
//! a field frequency, amplitude and heading; the walker first turns toward the heading
//! (steering bias), then walks along it. The cost is the final distance to the goal.

use super::cem::Problem;
use super::gait::Gait;
use super::path::{Point, distance};
use super::rollout::{Outcome, Plan, Segment};
use crate::sim::lockstep::Advance;

/// Parameters per segment: frequency (Hz), amplitude (T), heading (rad).
pub const PARAMS_PER_SEGMENT: usize = 3;

/// The goal and the plan's shape and bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkerGoal {
    /// Goal centroid in the world x–y plane, m.
    pub goal_m: Point,
    /// Plan segments.
    pub segments: usize,
    /// Turn phase of each segment, s.
    pub turn_s: f64,
    /// Walk phase of each segment, s.
    pub walk_s: f64,
    /// Bounds of the field frequency, Hz.
    pub frequency_hz: (f64, f64),
    /// Bounds of the field amplitude, T.
    pub amplitude_t: (f64, f64),
    /// Bounds of the heading (yaw about world z), rad.
    pub heading_rad: (f64, f64),
}

impl WalkerGoal {
    /// The gait and heading of every segment of `params`.
    pub fn decode(&self, params: &[f64]) -> Vec<(Gait, f64)> {
        params
            .chunks_exact(PARAMS_PER_SEGMENT)
            .map(|p| {
                let gait = Gait {
                    frequency_hz: p[0],
                    amplitude_t: p[1],
                };
                (gait, p[2])
            })
            .collect()
    }
}

impl Problem for WalkerGoal {
    fn bounds(&self) -> Vec<(f64, f64)> {
        [self.frequency_hz, self.amplitude_t, self.heading_rad].repeat(self.segments)
    }

    fn plan(&self, params: &[f64]) -> Plan {
        self.decode(params)
            .into_iter()
            .flat_map(|(gait, heading)| {
                [
                    Segment {
                        commands: vec![gait.turn(heading)],
                        advance: Advance::Duration(self.turn_s),
                    },
                    Segment {
                        commands: vec![gait.walk(heading)],
                        advance: Advance::Duration(self.walk_s),
                    },
                ]
            })
            .collect()
    }

    fn cost(&self, outcome: &Outcome) -> f64 {
        outcome.last().map_or(f64::INFINITY, |o| {
            distance([o.centroid_m[0], o.centroid_m[1]], self.goal_m)
        })
    }
}
