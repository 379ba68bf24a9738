//! The node's shared topics (`/tf`, `/clock`, `/diagnostics`) and their schedules: the
//! robots' topics and `/clock` at sim-time rates, `/diagnostics` at a wall-clock rate (as
//! ROS 2 monitors expect it, whatever the pace, and also while a lockstep node waits).

use super::recording::Recording;
use super::robot::{RobotView, profile, publisher, send};
use super::{PublishRates, WORLD_FRAME};
use crate::record::Qos;
use crate::ros::convert;
use crate::ros::messages::{Clock, DiagnosticArray, DiagnosticStatus, TFMessage};
use crate::sim::observation::Observation;
use crate::sim::schedule::Every;
use ros2_client::{Node, Publisher, QosProfile};
use std::error::Error;
use std::time::{Duration, Instant};

/// The sim-time instants of the topics that follow sim time.
#[derive(Debug, Clone, Copy)]
pub(super) struct Schedules {
    pub(super) state: Every,
    pub(super) body: Every,
    pub(super) clock: Every,
}

impl Schedules {
    /// Every topic due at the first check.
    pub(super) fn new(rates: &PublishRates) -> Self {
        Schedules {
            state: Every::new(rates.state_hz),
            body: Every::new(rates.body_hz),
            clock: Every::new(rates.clock_hz),
        }
    }
}

/// A wall-clock schedule: due at the first check, then once per `period` (a late check
/// does not make the next one early).
#[derive(Debug, Clone, Copy)]
struct WallEvery {
    period: Duration,
    next: Option<Instant>,
}

impl WallEvery {
    fn new(hz: f64) -> Self {
        WallEvery {
            period: Duration::from_secs_f64(1.0 / hz),
            next: None,
        }
    }

    fn due(&mut self, now: Instant) -> bool {
        if self.next.is_some_and(|next| now < next) {
            return false;
        }
        self.next = Some(now + self.period);
        true
    }
}

/// The node's shared topics (`/tf`, `/clock`, `/diagnostics`) and what is due when.
pub(super) struct Outputs {
    pub(super) tf: Publisher<TFMessage>,
    pub(super) clock: Publisher<Clock>,
    pub(super) diagnostics: Publisher<DiagnosticArray>,
    pub(super) rates: PublishRates,
    pub(super) due: Schedules,
    diagnostics_due: WallEvery,
    pub(super) started: Instant,
}

impl Outputs {
    pub(super) fn new(node: &mut Node, rates: PublishRates) -> Result<Self, Box<dyn Error>> {
        let stream = profile(QosProfile::publisher_default(), Qos::STREAM);
        let latched = profile(QosProfile::publisher_default(), Qos::LATCHED);
        Ok(Outputs {
            tf: publisher(node, "/tf", stream.clone())?,
            clock: publisher(node, "/clock", stream)?,
            diagnostics: publisher(node, "/diagnostics", latched)?,
            rates,
            due: Schedules::new(&rates),
            diagnostics_due: WallEvery::new(rates.diagnostics_hz),
            started: Instant::now(),
        })
    }

    /// Wall time since the node started, s.
    pub(super) fn wall_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// After the clock went back (an IPC `reset` or `restore`): everything is due at once.
    pub(super) fn restart(&mut self) {
        self.due = Schedules::new(&self.rates);
    }

    /// Publish (and record) what is due at node time `t_s`: /clock, the robots' state and
    /// /tf, body state and markers, and /diagnostics when due on the wall clock. Returns the robots' observations when their state was published (for the
    /// IPC state streams of paced nodes).
    pub(super) fn publish_due(
        &mut self,
        t_s: f64,
        robots: &mut [RobotView<'_>],
        rec: &mut Recording,
    ) -> Result<Option<Vec<Observation>>, Box<dyn Error>> {
        if self.due.clock.due(t_s) {
            send(rec, &self.clock, "/clock", t_s, convert::clock(t_s))?;
        }
        let mut published = None;
        if self.due.state.due(t_s) {
            let mut observations = Vec::with_capacity(robots.len());
            for (sim, io) in robots.iter() {
                let o = io.sound_observation(sim)?;
                io.publish_state(&o, rec)?;
                observations.push(o);
            }
            let transforms = robots
                .iter()
                .zip(&observations)
                .map(|((_, io), o)| convert::base_transform(o, WORLD_FRAME, &io.namespace))
                .collect();
            let message = TFMessage { transforms };
            send(rec, &self.tf, "/tf", t_s, message)?;
            published = Some(observations);
        }
        if self.due.body.due(t_s) {
            for (sim, io) in robots.iter() {
                io.publish_body(sim, rec)?;
            }
        }
        self.publish_diagnostics_if_due(t_s, robots, rec)?;
        Ok(published)
    }

    /// Publish (and record) /diagnostics, stamped `t_s`, when it is due on the wall clock.
    /// It reads no observation, so a robot whose state is not finite (a lockstep node's
    /// failed step, waiting for a reset) does not stop it.
    pub(super) fn publish_diagnostics_if_due(
        &mut self,
        t_s: f64,
        robots: &mut [RobotView<'_>],
        rec: &mut Recording,
    ) -> Result<(), Box<dyn Error>> {
        if !self.diagnostics_due.due(Instant::now()) {
            return Ok(());
        }
        let wall = self.wall_s();
        let mut status: Vec<DiagnosticStatus> = robots
            .iter_mut()
            .map(|(sim, io)| io.status(sim, wall))
            .collect();
        status.extend(rec.status());
        let message = DiagnosticArray {
            header: convert::header(t_s, ""),
            status,
        };
        send(rec, &self.diagnostics, "/diagnostics", t_s, message)?;
        Ok(())
    }
}
