//! Planning over lockstep simulations: field commands that walk and steer the walker, a
//! waypoint controller, swimmer steering by light, rollouts of candidate plans (serial
//! on any [`Lockstep`] or parallel over in-process clones) and a seeded cross-entropy
//! planner. No I/O.
//!
//! [`Lockstep`]: crate::sim::lockstep::Lockstep

pub mod cem;
pub mod gait;
pub mod path;
pub mod phototaxis;
pub mod rollout;
pub mod walker_goal;
pub mod waypoints;
