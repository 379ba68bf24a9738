//! Rollouts: candidate plans run from one saved state, one after another on any
//! [`Lockstep`] (in process or over IPC), or in parallel over in-process clones.

use crate::scene::Command;
use crate::sim::lockstep::{Advance, LocalSim, Lockstep, LockstepError, Snapshot};
use crate::sim::observation::Observation;
use rayon::prelude::*;

/// One piece of an open-loop plan: commands applied, then an advance.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Applied in order at the start of the segment.
    pub commands: Vec<Command>,
    /// How far the segment runs.
    pub advance: Advance,
}

/// An open-loop plan.
pub type Plan = Vec<Segment>;

/// The observation after every segment of one plan.
pub type Outcome = Vec<Observation>;

/// Runs plans from a saved state.
pub trait Rollouts {
    /// The saved state plans start from.
    type Snapshot;
    /// Why one rollout failed.
    type Error: std::error::Error;

    /// Run every plan from `from`; results in the order of `plans`.
    fn rollouts(
        &mut self,
        from: &Self::Snapshot,
        plans: &[Plan],
    ) -> Vec<Result<Outcome, Self::Error>>;
}

/// Run `plan` on `sim` from its present state.
pub fn run_plan<L: Lockstep>(sim: &mut L, plan: &Plan) -> Result<Outcome, L::Error> {
    plan.iter()
        .map(|s| sim.step(&s.commands, s.advance))
        .collect()
}

/// Plans run one after another on one lockstep simulation, restoring before each.
#[derive(Debug)]
pub struct Serial<L>(pub L);

impl<L: Lockstep> Rollouts for Serial<L> {
    type Snapshot = L::Snapshot;
    type Error = L::Error;

    fn rollouts(&mut self, from: &L::Snapshot, plans: &[Plan]) -> Vec<Result<Outcome, L::Error>> {
        plans
            .iter()
            .map(|plan| {
                self.0.restore(from)?;
                run_plan(&mut self.0, plan)
            })
            .collect()
    }
}

/// Plans run in parallel on a rayon pool, each on its own clone of the saved state.
#[derive(Debug)]
pub struct Parallel {
    pool: rayon::ThreadPool,
}

impl Parallel {
    /// A pool of `threads` worker threads (0: one per core).
    pub fn new(threads: usize) -> Result<Self, rayon::ThreadPoolBuildError> {
        Ok(Parallel {
            pool: rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()?,
        })
    }
}

impl Rollouts for Parallel {
    type Snapshot = Snapshot;
    type Error = LockstepError;

    fn rollouts(&mut self, from: &Snapshot, plans: &[Plan]) -> Vec<Result<Outcome, LockstepError>> {
        self.pool.install(|| {
            plans
                .par_iter()
                .map(|plan| run_plan(&mut LocalSim::from_snapshot(from), plan))
                .collect()
        })
    }
}
