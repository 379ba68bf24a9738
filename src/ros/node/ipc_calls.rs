//! A robot as its iceoryx2 endpoint drives it: stepped (lockstep node) or refused (paced).

use super::Pacing;
use super::outputs::Outputs;
use super::recording::Recording;
use super::robot::Robot;
use crate::ipc::{ServeError, Served};
use crate::scene::Command;
use crate::sim::lockstep::{Advance, Lockstep, Snapshot};
use crate::sim::observation::Observation;
use std::error::Error;

/// A robot of a lockstep node as its IPC endpoint drives it: every call first applies the
/// commands that arrived on the robot's ROS topics, then the call's own; while a call
/// advances, the node publishes and records at sim-time rates after every mechanics step.
pub(super) struct Stepped<'a> {
    pub(super) robot: &'a mut Robot,
    pub(super) outputs: &'a mut Outputs,
    pub(super) rec: &'a mut Recording,
    /// The first publishing failure (the node stops after the call).
    pub(super) fatal: &'a mut Option<Box<dyn Error>>,
}

impl Stepped<'_> {
    /// After a jump of the clock from `from_s` (reset, restore): record the jump and
    /// publish the new state at once.
    pub(super) fn jumped(&mut self, from_s: f64) {
        let to_s = self.robot.sim.simulation().time_s();
        self.rec.with(to_s, |rec| rec.clock_jumped(from_s, to_s));
        self.outputs.restart();
        let (sim, io) = self.robot.view();
        if self.fatal.is_none()
            && let Err(e) = self
                .outputs
                .publish_due(sim.time_s(), &mut [(sim, io)], self.rec)
        {
            *self.fatal = Some(e);
        }
    }
}

impl Served for Stepped<'_> {
    fn step(&mut self, commands: &[Command], advance: Advance) -> Result<Observation, ServeError> {
        let Robot { sim, io } = &mut *self.robot;
        let taken = io.take_commands(sim.simulation_mut(), self.rec);
        let (outputs, rec, fatal) = (&mut *self.outputs, &mut *self.rec, &mut *self.fatal);
        if let Err(e) = taken {
            fatal.get_or_insert(e.into());
        }
        let result = sim.step_with(commands, advance, |s| {
            if fatal.is_none()
                && let Err(e) = outputs.publish_due(s.time_s(), &mut [(s, &mut *io)], rec)
            {
                *fatal = Some(e);
            }
        });
        io.count_ipc_step(commands.len(), &result);
        Ok(result?)
    }

    fn reset(&mut self) -> Result<Observation, ServeError> {
        let from_s = self.robot.sim.simulation().time_s();
        let obs = Lockstep::reset(&mut self.robot.sim)?;
        self.jumped(from_s);
        Ok(obs)
    }

    fn snapshot(&mut self) -> Result<Snapshot, ServeError> {
        Ok(Lockstep::snapshot(&mut self.robot.sim)?)
    }

    fn restore(&mut self, snapshot: &Snapshot) -> Result<Observation, ServeError> {
        let from_s = self.robot.sim.simulation().time_s();
        let obs = Lockstep::restore(&mut self.robot.sim, snapshot)?;
        self.jumped(from_s);
        Ok(obs)
    }

    fn observe(&self) -> Observation {
        self.robot.sim.simulation().observe()
    }
}

/// A robot of a paced node as its IPC endpoint sees it: `snapshot` is served, `step`,
/// `reset` and `restore` are refused (and counted as rejected commands).
pub(super) struct Paced<'a> {
    pub(super) robot: &'a mut Robot,
    pub(super) pacing: Pacing,
}

impl Paced<'_> {
    pub(super) fn refuse(&mut self, call: &str) -> ServeError {
        let message = format!(
            "{call} refused: this gelsim node is paced (--rate {}) and advances on the wall \
             clock; start it with --rate lockstep to step it over IPC (snapshot and the \
             state stream work here)",
            self.pacing.flag()
        );
        let io = &mut self.robot.io;
        eprintln!("warning: {}/ipc {call}: {message}", io.namespace);
        io.commands
            .count(&format!("ipc {call}"), &Err(message.clone()));
        ServeError::Refused(message)
    }
}

impl Served for Paced<'_> {
    fn step(&mut self, _: &[Command], _: Advance) -> Result<Observation, ServeError> {
        Err(self.refuse("step"))
    }

    fn reset(&mut self) -> Result<Observation, ServeError> {
        Err(self.refuse("reset"))
    }

    fn snapshot(&mut self) -> Result<Snapshot, ServeError> {
        Ok(Lockstep::snapshot(&mut self.robot.sim)?)
    }

    fn restore(&mut self, _: &Snapshot) -> Result<Observation, ServeError> {
        Err(self.refuse("restore"))
    }

    fn observe(&self) -> Observation {
        self.robot.sim.simulation().observe()
    }
}
