//! Lockstep driving of one robot: the shape planners and controllers program against.
//! [`LocalSim`] runs it in this process; the iceoryx2 client (`ipc`) runs it in a server,
//! with the same calls and the same observations.

use super::{CommandError, SimError, Simulation};
use crate::scene::Command;
use crate::sim::observation::Observation;

/// How far one `step` call advances the simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Advance {
    /// A number of mechanics steps (0 applies the commands and only observes).
    Steps(u32),
    /// Sim time, s: steps until the clock is within half a step of now + duration (as
    /// `Simulation::run_until`).
    Duration(f64),
}

/// Why a lockstep call failed.
#[derive(Debug, thiserror::Error)]
pub enum LockstepError {
    /// Command `index` of the call was rejected; the commands before it were applied and
    /// no step was taken.
    #[error("command {index} rejected: {source}")]
    Command {
        /// Position of the rejected command in the call.
        index: usize,
        /// Why.
        source: CommandError,
    },
    /// The simulation cannot go on (for example it diverged).
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// One robot stepped only when asked.
pub trait Lockstep {
    /// A saved complete simulation state.
    type Snapshot;
    /// Why a call failed.
    type Error: std::error::Error;

    /// Apply `commands` in order (each takes effect at the next step), then advance;
    /// returns the observation after the last step.
    fn step(&mut self, commands: &[Command], advance: Advance) -> Result<Observation, Self::Error>;
    /// Back to the state the simulation was built in.
    fn reset(&mut self) -> Result<Observation, Self::Error>;
    /// Save the complete state (restoring it reproduces every later step bit for bit).
    fn snapshot(&mut self) -> Result<Self::Snapshot, Self::Error>;
    /// Return to a saved state.
    fn restore(&mut self, snapshot: &Self::Snapshot) -> Result<Observation, Self::Error>;
}

/// A saved in-process simulation state.
#[derive(Debug, Clone)]
pub struct Snapshot(Box<Simulation>);

/// A simulation in this process, with its initial state kept for `reset`.
#[derive(Debug, Clone)]
pub struct LocalSim {
    initial: Box<Simulation>,
    sim: Simulation,
}

impl LocalSim {
    /// Drive `sim` in lockstep; `reset` returns to its present state.
    pub fn new(sim: Simulation) -> Self {
        LocalSim {
            initial: Box::new(sim.clone()),
            sim,
        }
    }

    /// Drive a copy of the state saved in `snapshot`; `reset` returns to it.
    pub fn from_snapshot(snapshot: &Snapshot) -> Self {
        LocalSim::new((*snapshot.0).clone())
    }

    /// The simulation being driven.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The simulation being driven, to change between calls (e.g. a ROS 2 node applying
    /// the commands of its topics).
    pub fn simulation_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }

    /// [`Lockstep::step`], calling `after_step` after every mechanics step (a host that
    /// publishes at sim-time rates while a call advances); the same steps as `step`.
    pub fn step_with(
        &mut self,
        commands: &[Command],
        advance: Advance,
        mut after_step: impl FnMut(&Simulation),
    ) -> Result<Observation, LockstepError> {
        for (index, command) in commands.iter().enumerate() {
            self.sim
                .apply(command.clone())
                .map_err(|source| LockstepError::Command { index, source })?;
        }
        match advance {
            Advance::Steps(n) => {
                for _ in 0..n {
                    self.sim.step()?;
                    after_step(&self.sim);
                }
            }
            Advance::Duration(d_s) => self.sim.run_until(self.sim.time_s() + d_s, after_step)?,
        }
        Ok(self.sim.observe())
    }
}

impl Lockstep for LocalSim {
    type Snapshot = Snapshot;
    type Error = LockstepError;

    fn step(&mut self, commands: &[Command], advance: Advance) -> Result<Observation, Self::Error> {
        self.step_with(commands, advance, |_| {})
    }

    fn reset(&mut self) -> Result<Observation, Self::Error> {
        self.sim = (*self.initial).clone();
        Ok(self.sim.observe())
    }

    fn snapshot(&mut self) -> Result<Snapshot, Self::Error> {
        Ok(Snapshot(Box::new(self.sim.clone())))
    }

    fn restore(&mut self, snapshot: &Snapshot) -> Result<Observation, Self::Error> {
        self.sim = (*snapshot.0).clone();
        Ok(self.sim.observe())
    }
}
