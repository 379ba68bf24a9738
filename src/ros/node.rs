//! `gelsim node`: robots as a ROS 2 node over `ros2-client` (DDS, no ROS 2 install).
//!
//! Per robot namespace `<ns>`: publishes `<ns>/pose` (geometry_msgs/PoseStamped),
//! `<ns>/leg_span`, `<ns>/body_state` (gelsim_msgs) and `<ns>/markers`
//! (visualization_msgs/MarkerArray); subscribes `<ns>/light`, `<ns>/field`
//! (gelsim_msgs) and `<ns>/magnetic_field` (sensor_msgs/MagneticField). Shared: `/tf`
//! (world → `<ns>/base_link`), `/clock` (rosgraph_msgs/Clock, sim time) and
//! `/diagnostics`. Every stamp is sim time. State topics are reliable and
//! transient-local with depth 1, so a subscriber that joins late gets the current state.
//!
//! With [`NodeConfig::ipc`] each robot also serves the iceoryx2 services of `gelsim serve`
//! (`step`, `reset`, `snapshot`, `restore`, `state`) under `<prefix>/<ns>`, answered by
//! the same [`Endpoint`] code. Under [`Pacing::Lockstep`] the node advances only when a
//! client calls; paced nodes refuse `step`, `reset` and `restore`.

use super::convert;
use super::diagnostics::CommandTally;
use super::markers::body_markers;
use super::messages::{
    BodyState, Clock, DiagnosticArray, DiagnosticStatus, FieldCommand, KeyValue, LegSpan,
    LightCommand, MagneticField, MarkerArray, PoseStamped, RosMessage, TFMessage,
};
use crate::ipc::{Endpoint, ServeError, Served, ServiceNames};
use crate::record::{self, RecordError, Recorder, RobotRecording};
use crate::scene::{Command, Scene};
use crate::sim::Simulation;
use crate::sim::lockstep::{Advance, LocalSim, Lockstep, LockstepError, Snapshot};
use crate::sim::observation::Observation;
use crate::sim::schedule::Every;
use crate::sim::submodels::Drive;
use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher,
    QosProfile, Subscription,
    qos::{Durability, History, WhenFull},
};
use serde::{Serialize, de::DeserializeOwned};
use std::error::Error;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// World frame of every pose and transform.
pub const WORLD_FRAME: &str = "world";

/// How fast sim time runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pacing {
    /// Sim time = factor × wall time.
    RealTime(f64),
    /// As fast as the machine allows.
    Max,
    /// Only when an IPC client asks (`step`, `reset`, `restore`): needs
    /// [`NodeConfig::ipc`] and exactly one robot (/clock is one time for the whole node).
    Lockstep,
}

impl Pacing {
    /// As `--rate` takes it: the factor, `max` or `lockstep`.
    fn flag(&self) -> String {
        match self {
            Pacing::RealTime(f) => f.to_string(),
            Pacing::Max => "max".into(),
            Pacing::Lockstep => "lockstep".into(),
        }
    }
}

/// The iceoryx2 services of a node's robots.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IpcConfig {
    /// First part of the service names: robot `<ns>` serves under `<prefix>/<ns>`.
    pub prefix: String,
    /// Snapshots kept per robot (the oldest is dropped beyond this), ≥ 1.
    pub max_snapshots: usize,
}

/// Publish rates in sim time, Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PublishRates {
    /// `pose`, `leg_span`, `/tf`.
    pub state_hz: f64,
    /// `body_state` and `markers`.
    pub body_hz: f64,
    /// `/clock`.
    pub clock_hz: f64,
    /// `/diagnostics`.
    pub diagnostics_hz: f64,
}

impl Default for PublishRates {
    fn default() -> Self {
        PublishRates {
            state_hz: 50.0,
            body_hz: 10.0,
            clock_hz: 100.0,
            diagnostics_hz: 1.0,
        }
    }
}

/// What `gelsim node` runs.
#[derive(Debug, Clone)]
pub struct NodeConfig {
    /// Each robot's scene and namespace (e.g. `/walker1`).
    pub robots: Vec<(Scene, String)>,
    /// Pacing against the wall clock.
    pub pacing: Pacing,
    /// DDS domain.
    pub domain_id: u16,
    /// Publish rates.
    pub rates: PublishRates,
    /// Stop after this much sim time, s (`None`: until SIGINT/SIGTERM/SIGHUP).
    pub duration_s: Option<f64>,
    /// Where everything published and every command received (with its outcome) is
    /// recorded (see `crate::record`).
    pub record: RecordTo,
    /// Serve each robot over iceoryx2 too (`None`: DDS only).
    pub ipc: Option<IpcConfig>,
}

/// Where `gelsim node` records.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RecordTo {
    /// Nowhere.
    Off,
    /// This MCAP file (created or truncated).
    File(PathBuf),
    /// `<folder>/<namespaces>-<UTC start time>.mcap` (see [`Recorder::create_in`]).
    Folder(PathBuf),
}

/// The node's recording. A failed write ends it (the file keeps what was flushed before;
/// nothing more is written to it) while the simulation goes on: a full disk must not take
/// the robots away from the ROS graph driving them. The failure is reported on stderr at
/// once, on /diagnostics from then on, and in the exit status.
enum Recording {
    Off,
    On(Box<Recorder>),
    Failed { error: RecordError, at_s: f64 },
}

impl Recording {
    /// Run `write` on the recorder, if recording; a failure at sim time `time_s` ends
    /// the recording.
    fn with(&mut self, time_s: f64, write: impl FnOnce(&mut Recorder) -> Result<(), RecordError>) {
        if let Recording::On(rec) = self
            && let Err(error) = write(rec)
        {
            eprintln!(
                "error: {error} at t = {time_s:.3} s sim; recording stopped, the simulation goes on"
            );
            *self = Recording::Failed {
                error,
                at_s: time_s,
            };
        }
    }

    /// Record `msg` on `topic` at sim time `time_s`.
    fn write<M: RosMessage>(&mut self, topic: &str, time_s: f64, msg: &M) {
        self.with(time_s, |rec| rec.write(topic, time_s, msg));
    }

    /// The recorder's status on /diagnostics (none when not recording): OK with the file
    /// and the message count, or ERROR with the failure.
    fn status(&self) -> Option<DiagnosticStatus> {
        let value = |key: &str, value: String| KeyValue {
            key: key.into(),
            value,
        };
        let (level, message, values) = match self {
            Recording::Off => return None,
            Recording::On(rec) => (
                DiagnosticStatus::OK,
                "recording".to_string(),
                vec![
                    value("file", rec.path().display().to_string()),
                    value("messages", rec.counts().values().sum::<u64>().to_string()),
                ],
            ),
            Recording::Failed { error, at_s } => (
                DiagnosticStatus::ERROR,
                format!("recording stopped: {error}"),
                vec![value("failed_at_sim_time_s", format!("{at_s:.6}"))],
            ),
        };
        Some(DiagnosticStatus {
            level,
            name: "gelsim: recording".into(),
            message,
            hardware_id: "gelsim".into(),
            values,
        })
    }
}

/// ROS name and type of a topic `name` (absolute, e.g. `/walker1/pose`) carrying `M`.
fn topic_name<M: RosMessage>(name: &str) -> Result<(Name, MessageTypeName), Box<dyn Error>> {
    let (namespace, base) = match name.rsplit_once('/') {
        Some(("", base)) => ("/", base),
        Some((ns, base)) => (ns, base),
        None => ("/", name),
    };
    Ok((
        Name::new(namespace, base)?,
        MessageTypeName::new(M::PACKAGE, M::NAME),
    ))
}

fn publisher<M: RosMessage + Serialize>(
    node: &mut Node,
    name: &str,
    qos: QosProfile,
) -> Result<Publisher<M>, Box<dyn Error>> {
    let (name, type_name) = topic_name::<M>(name)?;
    let topic = node.create_topic(&name, type_name, &qos)?;
    Ok(node.create_publisher(&topic, Some(qos))?)
}

fn subscription<M: RosMessage + DeserializeOwned + 'static>(
    node: &mut Node,
    name: &str,
) -> Result<Subscription<M>, Box<dyn Error>> {
    let qos = QosProfile::subscription_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 });
    let (name, type_name) = topic_name::<M>(name)?;
    let topic = node.create_topic(&name, type_name, &qos)?;
    Ok(node.create_subscription(&topic, Some(qos))?)
}

/// One robot of the node: its simulation and its topics.
struct Robot {
    sim: LocalSim,
    io: RobotIo,
}

impl Robot {
    fn view(&mut self) -> RobotView<'_> {
        (self.sim.simulation(), &mut self.io)
    }
}

/// One robot's topics, command statistics and recording bookkeeping (everything but the
/// simulation, so that it can publish while the simulation steps).
struct RobotIo {
    namespace: String,
    pose: Publisher<PoseStamped>,
    leg_span: Publisher<LegSpan>,
    body_state: Publisher<BodyState>,
    markers: Publisher<MarkerArray>,
    light: Subscription<LightCommand>,
    field: Subscription<FieldCommand>,
    magnetic_field: Subscription<MagneticField>,
    commands: CommandTally,
    /// Command bookkeeping of the recording, when recording.
    recording: Option<RobotRecording>,
}

impl RobotIo {
    fn new(node: &mut Node, namespace: &str) -> Result<Self, Box<dyn Error>> {
        let state = QosProfile::publisher_default()
            .reliability_reliable(WhenFull::DEFAULT)
            .durability(Durability::TransientLocal)
            .history(History::KeepLast { depth: 1 });
        let topic = |leaf: &str| format!("{namespace}/{leaf}");
        Ok(RobotIo {
            namespace: namespace.to_string(),
            pose: publisher(node, &topic("pose"), state.clone())?,
            leg_span: publisher(node, &topic("leg_span"), state.clone())?,
            body_state: publisher(node, &topic("body_state"), state.clone())?,
            markers: publisher(node, &topic("markers"), state)?,
            light: subscription(node, &topic("light"))?,
            field: subscription(node, &topic("field"))?,
            magnetic_field: subscription(node, &topic("magnetic_field"))?,
            commands: CommandTally::default(),
            recording: None,
        })
    }

    /// `<ns>/base_link` (a TF frame id).
    fn base_frame(&self) -> String {
        convert::base_link_frame(&self.namespace)
    }

    /// Apply to `sim` every command that has arrived; count and report the rejected ones
    /// (and record each with its outcome).
    fn take_commands(&mut self, sim: &mut Simulation, rec: &mut Recording) {
        let t = sim.time_s();
        let mut outcomes = Vec::new();
        {
            let sim: &Simulation = sim;
            let recording = &mut self.recording;
            take(
                &self.light,
                "light",
                t,
                rec,
                recording,
                &mut outcomes,
                |m| {
                    convert::light_command(m, sim.light_direction(&m.source))
                        .map_err(|e| e.to_string())
                },
            );
            take(
                &self.field,
                "field",
                t,
                rec,
                recording,
                &mut outcomes,
                |m| convert::field_command(m).map_err(|e| e.to_string()),
            );
            take(
                &self.magnetic_field,
                "magnetic_field",
                t,
                rec,
                recording,
                &mut outcomes,
                |m| Ok(convert::magnetic_field_command(m)),
            );
        }
        for (topic, had_input, outcome) in outcomes {
            let result = outcome.and_then(|command| sim.apply(command).map_err(|e| e.to_string()));
            if let Some(r) = self.recording.as_mut() {
                rec.with(t, |rec| {
                    r.command_outcome(rec, t, topic, had_input, &result)
                });
            }
            self.commands.count(topic, &result);
            if let Err(reason) = &result {
                eprintln!(
                    "warning: {}/{topic}: command rejected: {reason}",
                    self.namespace
                );
            }
        }
    }

    /// Count the commands of an IPC `step` call by its result (those before a rejected
    /// one were applied), warning of a rejection.
    fn count_ipc_step(&mut self, commands: usize, result: &Result<Observation, LockstepError>) {
        let applied = match result {
            Err(LockstepError::Command { index, .. }) => *index,
            _ => commands,
        };
        for _ in 0..applied {
            self.commands.count("ipc step", &Ok(()));
        }
        if let Err(LockstepError::Command { index, source }) = result {
            let reason = format!("command {index} rejected: {source}");
            eprintln!("warning: {}/ipc step: {reason}", self.namespace);
            self.commands.count("ipc step", &Err(reason));
        }
    }

    /// The observation of `sim` to publish; an error if any of it is not finite (nothing
    /// is then published or recorded).
    fn sound_observation(&self, sim: &Simulation) -> Result<Observation, Box<dyn Error>> {
        let o = sim.observe();
        match o.first_non_finite() {
            None => Ok(o),
            Some(field) => Err(format!(
                "robot {}: not published at t = {} s: {field} is not finite",
                self.namespace, o.time_s
            )
            .into()),
        }
    }

    fn publish_state(&self, o: &Observation, rec: &mut Recording) -> Result<(), Box<dyn Error>> {
        let ns = &self.namespace;
        let pose = convert::pose_stamped(o, WORLD_FRAME);
        let span = convert::leg_span(o, &self.base_frame());
        rec.write(&record::topic(ns, "pose"), o.time_s, &pose);
        rec.write(&record::topic(ns, "leg_span"), o.time_s, &span);
        // Not published (the node's field input is `<ns>/magnetic_field`), but recorded
        // so that a node recording holds what a `gelsim run` recording does.
        rec.write(
            &record::topic(ns, "applied_field"),
            o.time_s,
            &convert::magnetic_field(o, WORLD_FRAME),
        );
        self.pose
            .publish(pose)
            .map_err(|e| format!("{}/pose: {e:?}", self.namespace))?;
        self.leg_span
            .publish(span)
            .map_err(|e| format!("{}/leg_span: {e:?}", self.namespace))?;
        Ok(())
    }

    fn publish_body(&self, sim: &Simulation, rec: &mut Recording) -> Result<(), Box<dyn Error>> {
        let o = self.sound_observation(sim)?;
        let ns = &self.namespace;
        let state = convert::body_state(&o, WORLD_FRAME);
        let header = convert::header(o.time_s, WORLD_FRAME);
        let markers = body_markers(sim, &self.namespace, &header);
        rec.write(&record::topic(ns, "body_state"), o.time_s, &state);
        rec.write(&record::topic(ns, "markers"), o.time_s, &markers);
        self.body_state
            .publish(state)
            .map_err(|e| format!("{}/body_state: {e:?}", self.namespace))?;
        self.markers
            .publish(markers)
            .map_err(|e| format!("{}/markers: {e:?}", self.namespace))?;
        Ok(())
    }

    /// Diagnostics of this robot (WARN while commands were rejected since the last report).
    fn status(&mut self, sim: &Simulation, wall_s: f64) -> DiagnosticStatus {
        self.commands.status(&self.namespace, sim, wall_s)
    }
}

/// Take every sample waiting on `sub`, recording it (when recording) and converting it
/// with `to_command`; a sample that does not even deserialise is a rejected command too
/// (with no input recorded).
#[allow(clippy::too_many_arguments)]
fn take<M: RosMessage + 'static, F>(
    sub: &Subscription<M>,
    leaf: &'static str,
    time_s: f64,
    rec: &mut Recording,
    recording: &mut Option<RobotRecording>,
    out: &mut Vec<(&'static str, bool, Result<crate::scene::Command, String>)>,
    to_command: F,
) where
    F: Fn(&M) -> Result<crate::scene::Command, String>,
{
    loop {
        match sub.take() {
            Ok(Some((msg, _info))) => {
                if let Some(r) = recording.as_mut() {
                    rec.with(time_s, |rec| r.command_input(rec, time_s, leaf, &msg));
                }
                out.push((leaf, true, to_command(&msg)));
            }
            Ok(None) => break,
            Err(e) => out.push((leaf, false, Err(format!("malformed sample: {e:?}")))),
        }
    }
}

/// `<ns1>+<ns2>…` of a node's robots, as a file name stem (`/a/b` → `a_b`).
fn recording_stem(robots: &[(Scene, String)]) -> String {
    let names: Vec<String> = robots
        .iter()
        .map(|(_, ns)| ns.trim_matches('/').replace('/', "_"))
        .collect();
    names.join("+")
}

/// The sim-time instants of everything the node publishes.
#[derive(Debug, Clone, Copy)]
struct Schedules {
    state: Every,
    body: Every,
    clock: Every,
    diagnostics: Every,
}

impl Schedules {
    /// Every topic due at the first check.
    fn new(rates: &PublishRates) -> Self {
        Schedules {
            state: Every::new(rates.state_hz),
            body: Every::new(rates.body_hz),
            clock: Every::new(rates.clock_hz),
            diagnostics: Every::new(rates.diagnostics_hz),
        }
    }
}

/// The node's shared topics (`/tf`, `/clock`, `/diagnostics`) and what is due when.
struct Outputs {
    tf: Publisher<TFMessage>,
    clock: Publisher<Clock>,
    diagnostics: Publisher<DiagnosticArray>,
    rates: PublishRates,
    due: Schedules,
    started: Instant,
}

/// A robot as the publishing sees it: its simulation, its topics.
type RobotView<'a> = (&'a Simulation, &'a mut RobotIo);

impl Outputs {
    fn new(node: &mut Node, rates: PublishRates) -> Result<Self, Box<dyn Error>> {
        let stream = QosProfile::publisher_default()
            .reliability_reliable(WhenFull::DEFAULT)
            .durability(Durability::Volatile)
            .history(History::KeepLast { depth: 10 });
        let latched = stream
            .clone()
            .durability(Durability::TransientLocal)
            .history(History::KeepLast { depth: 1 });
        Ok(Outputs {
            tf: publisher(node, "/tf", stream.clone())?,
            clock: publisher(node, "/clock", stream)?,
            diagnostics: publisher(node, "/diagnostics", latched)?,
            rates,
            due: Schedules::new(&rates),
            started: Instant::now(),
        })
    }

    /// Wall time since the node started, s.
    fn wall_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// After the clock went back (an IPC `reset` or `restore`): everything is due at once.
    fn restart(&mut self) {
        self.due = Schedules::new(&self.rates);
    }

    /// Publish (and record) what is due at node time `t_s`: /clock, the robots' state and
    /// /tf, body state and markers, /diagnostics. Returns the robots' observations when
    /// their state was published (for the IPC state streams of paced nodes).
    fn publish_due(
        &mut self,
        t_s: f64,
        robots: &mut [RobotView<'_>],
        rec: &mut Recording,
    ) -> Result<Option<Vec<Observation>>, Box<dyn Error>> {
        if self.due.clock.due(t_s) {
            rec.write("/clock", t_s, &convert::clock(t_s));
            self.clock
                .publish(convert::clock(t_s))
                .map_err(|e| format!("/clock: {e:?}"))?;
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
            rec.write("/tf", t_s, &message);
            self.tf
                .publish(message)
                .map_err(|e| format!("/tf: {e:?}"))?;
            published = Some(observations);
        }
        if self.due.body.due(t_s) {
            for (sim, io) in robots.iter() {
                io.publish_body(sim, rec)?;
            }
        }
        if self.due.diagnostics.due(t_s) {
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
            rec.write("/diagnostics", t_s, &message);
            self.diagnostics
                .publish(message)
                .map_err(|e| format!("/diagnostics: {e:?}"))?;
        }
        Ok(published)
    }
}

/// A robot of a lockstep node as its IPC endpoint drives it: every call first applies the
/// commands that arrived on the robot's ROS topics, then the call's own; while a call
/// advances, the node publishes and records at sim-time rates after every mechanics step.
struct Stepped<'a> {
    robot: &'a mut Robot,
    outputs: &'a mut Outputs,
    rec: &'a mut Recording,
    /// The first publishing failure (the node stops after the call).
    fatal: &'a mut Option<Box<dyn Error>>,
}

impl Stepped<'_> {
    /// After a jump of the clock (reset, restore): publish the new state at once.
    fn jumped(&mut self) {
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
        io.take_commands(sim.simulation_mut(), self.rec);
        let (outputs, rec, fatal) = (&mut *self.outputs, &mut *self.rec, &mut *self.fatal);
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
        let obs = Lockstep::reset(&mut self.robot.sim)?;
        self.jumped();
        Ok(obs)
    }

    fn snapshot(&mut self) -> Result<Snapshot, ServeError> {
        Ok(Lockstep::snapshot(&mut self.robot.sim)?)
    }

    fn restore(&mut self, snapshot: &Snapshot) -> Result<Observation, ServeError> {
        let obs = Lockstep::restore(&mut self.robot.sim, snapshot)?;
        self.jumped();
        Ok(obs)
    }

    fn observe(&self) -> Observation {
        self.robot.sim.simulation().observe()
    }
}

/// A robot of a paced node as its IPC endpoint sees it: `snapshot` is served, `step`,
/// `reset` and `restore` are refused (and counted as rejected commands).
struct Paced<'a> {
    robot: &'a mut Robot,
    pacing: Pacing,
}

impl Paced<'_> {
    fn refuse(&mut self, call: &str) -> ServeError {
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

/// Longest wait of an idle lockstep node for a request, before it looks at its stop flag.
const LOCKSTEP_IDLE_WAIT: Duration = Duration::from_millis(50);

/// Check a configuration before anything runs.
fn check(config: &NodeConfig) -> Result<(), Box<dyn Error>> {
    if config.pacing == Pacing::Lockstep {
        if config.ipc.is_none() {
            return Err(
                "--rate lockstep needs --ipc: the node then advances only when an iceoryx2 \
                 client calls step"
                    .into(),
            );
        }
        if config.robots.len() != 1 {
            return Err(format!(
                "--rate lockstep runs one robot, {} scenes given: /clock is one sim time for \
                 the node, and robots stepped by separate clients would each have their own; \
                 run one `gelsim node --rate lockstep --ipc` per robot (each on its own \
                 --domain-id)",
                config.robots.len()
            )
            .into());
        }
    }
    Ok(())
}

/// Open the IPC endpoint of each robot (first thing: a second node or server on the same
/// names fails here, before anything runs).
fn open_endpoints(config: &NodeConfig, sims: &[LocalSim]) -> Result<Vec<Endpoint>, Box<dyn Error>> {
    let Some(ipc) = &config.ipc else {
        return Ok(Vec::new());
    };
    // iceoryx2 logs its own view of every failure; the error returned says what it means.
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Fatal);
    let mut endpoints = Vec::with_capacity(sims.len());
    for (sim, (_, ns)) in sims.iter().zip(&config.robots) {
        let names = ServiceNames::new(&ipc.prefix, ns)?;
        let endpoint = Endpoint::open(names, ipc.max_snapshots, &sim.simulation().observe())?;
        if endpoint.cleaned_dead_nodes() > 0 {
            eprintln!(
                "removed the stale resources of {} dead node(s)",
                endpoint.cleaned_dead_nodes()
            );
        }
        eprintln!(
            "robot {ns}: serving {}/{{step,reset,snapshot,restore,state}} over iceoryx2{}",
            endpoint.names().root(),
            if config.pacing == Pacing::Lockstep {
                ""
            } else {
                " (paced: step, reset and restore are refused)"
            }
        );
        endpoints.push(endpoint);
    }
    Ok(endpoints)
}

/// Run the node until the duration is reached or SIGINT, SIGTERM or SIGHUP arrives (a
/// signal is the normal end: the recording is finished and the node returns `Ok`).
pub fn run(config: &NodeConfig) -> Result<(), Box<dyn Error>> {
    check(config)?;
    let sims = config
        .robots
        .iter()
        .map(|(scene, _)| Simulation::from_scene_for(scene, Drive::Commanded).map(LocalSim::new))
        .collect::<Result<Vec<_>, _>>()?;
    let mut endpoints = open_endpoints(config, &sims)?;
    // The recording file is created next: an unwritable path fails before anything runs.
    let mut rec = match &config.record {
        RecordTo::Off => None,
        RecordTo::File(path) => Some(Recorder::create(path)?),
        RecordTo::Folder(dir) => Some(Recorder::create_in(
            dir,
            &recording_stem(&config.robots),
            chrono::Utc::now(),
        )?),
    };
    if let Some(rec) = &rec {
        eprintln!("recording to {}", rec.path().display());
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst))?;
    }
    let context = Context::with_options(ContextOptions::new().domain_id(config.domain_id))?;
    let mut node = context.new_node(NodeName::new("/", "gelsim")?, NodeOptions::new())?;
    let spinner = node.spinner()?;
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    let mut robots = Vec::with_capacity(sims.len());
    for (sim, (_, ns)) in sims.into_iter().zip(&config.robots) {
        robots.push(Robot {
            sim,
            io: RobotIo::new(&mut node, ns)?,
        });
    }
    if let Some(rec) = &mut rec {
        let rates = record::Rates {
            state_hz: config.rates.state_hz,
            body_hz: config.rates.body_hz,
            diagnostics_hz: config.rates.diagnostics_hz,
        };
        for (r, (scene, ns)) in robots.iter_mut().zip(&config.robots) {
            // The scene as loaded (normalised YAML, which loads to the same scene).
            let name = if config.robots.len() == 1 {
                "scene.yaml".to_string()
            } else {
                record::read::robot_scene_name(ns)
            };
            rec.attach(&name, "application/yaml", 0.0, scene.to_yaml().as_bytes())?;
            rec.metadata(
                "gelsim",
                record::run_metadata(scene, None, r.sim.simulation(), ns, &rates),
            )?;
            r.io.recording = Some(RobotRecording::new(rec, ns, &rates)?);
        }
        // Everything so far on disk: a full disk fails here, before the simulation.
        rec.flush()?;
    }
    let mut rec = rec.map_or(Recording::Off, |r| Recording::On(Box::new(r)));
    let mut outputs = Outputs::new(&mut node, config.rates)?;
    for (scene, ns) in &config.robots {
        eprintln!("robot {ns}: scene \"{}\"; sub-models:", scene.name);
    }
    for r in &robots {
        eprint!("{}", r.sim.simulation().submodels());
    }
    let outcome = if config.pacing == Pacing::Lockstep {
        run_lockstep(
            config,
            &mut robots[0],
            &mut endpoints[0],
            &mut outputs,
            &mut rec,
            &stop,
        )
    } else {
        run_paced(
            config,
            &mut robots,
            &mut endpoints,
            &mut outputs,
            &mut rec,
            &stop,
        )
    };
    let t = match outcome {
        Ok(t) => t,
        Err(e) => {
            // The recording is finished, holding everything up to the last sound state.
            if let Recording::On(rec) = std::mem::replace(&mut rec, Recording::Off) {
                rec.finish()?;
            }
            return Err(e);
        }
    };
    let wall = outputs.wall_s();
    eprintln!(
        "stopped at t = {t:.3} s sim after {wall:.3} s wall (real-time factor {:.2})",
        t / wall.max(1e-9)
    );
    for r in &robots {
        eprintln!(
            "robot {}: {} command(s) accepted, {} rejected",
            r.io.namespace, r.io.commands.accepted, r.io.commands.rejected
        );
    }
    match rec {
        Recording::Off => Ok(()),
        Recording::On(rec) => {
            let summary = rec.finish()?;
            eprintln!(
                "recorded {} messages to {} ({:.1} kB)",
                summary.messages.values().sum::<u64>(),
                summary.path.display(),
                summary.bytes as f64 / 1e3
            );
            Ok(())
        }
        Recording::Failed { error, at_s } => Err(format!(
            "{error} at t = {at_s:.3} s sim; the simulation ran on without recording"
        )
        .into()),
    }
}

/// A status line every 5 s of wall time.
struct Progress(Instant);

impl Progress {
    fn line(&mut self, t_s: f64, wall_s: f64) {
        if self.0.elapsed() >= Duration::from_secs(5) {
            self.0 = Instant::now();
            eprintln!(
                "t = {t_s:.1} s sim, real-time factor {:.2}",
                t_s / wall_s.max(1e-9)
            );
        }
    }
}

/// The paced loop: advance on the wall clock (or as fast as possible), answering IPC
/// requests (snapshot only) every tick; returns the sim time reached, s.
fn run_paced(
    config: &NodeConfig,
    robots: &mut [Robot],
    endpoints: &mut [Endpoint],
    outputs: &mut Outputs,
    rec: &mut Recording,
    stop: &AtomicBool,
) -> Result<f64, Box<dyn Error>> {
    // The node ticks at the smallest robot step; a robot with a longer step advances
    // whenever its next step ends by the tick, so its stamps may lead /clock by up to half
    // its step unless the steps are integer multiples of each other.
    let dt = robots
        .iter()
        .map(|r| r.sim.simulation().dt_s())
        .fold(f64::INFINITY, f64::min);
    let mut t = 0.0;
    let mut progress = Progress(Instant::now());
    loop {
        let mut views: Vec<RobotView<'_>> = robots.iter_mut().map(Robot::view).collect();
        if let Some(observations) = outputs.publish_due(t, &mut views, rec)? {
            for (endpoint, o) in endpoints.iter_mut().zip(&observations) {
                endpoint.publish_state(o);
            }
        }
        progress.line(t, outputs.wall_s());
        if stop.load(Ordering::SeqCst) || config.duration_s.is_some_and(|d| t + 0.5 * dt >= d) {
            return Ok(t);
        }
        for r in robots.iter_mut() {
            r.io.take_commands(r.sim.simulation_mut(), rec);
        }
        for (robot, endpoint) in robots.iter_mut().zip(endpoints.iter_mut()) {
            let pacing = config.pacing;
            endpoint.poll(&mut Paced { robot, pacing });
        }
        t += dt;
        for r in robots.iter_mut() {
            let sim = r.sim.simulation_mut();
            while sim.time_s() + 0.5 * sim.dt_s() <= t {
                // A diverged robot stops the node.
                sim.step()
                    .map_err(|e| format!("robot {}: {e}", r.io.namespace))?;
            }
        }
        if let Pacing::RealTime(factor) = config.pacing {
            let target = Duration::from_secs_f64(t / factor);
            if let Some(wait) = target.checked_sub(outputs.started.elapsed()) {
                std::thread::sleep(wait);
            }
        }
    }
}

/// The lockstep loop: the robot advances only in the calls of IPC clients (publishing as
/// it goes); returns the sim time reached, s. A diverged robot fails its call and the node
/// goes on serving (a client can reset or restore).
fn run_lockstep(
    config: &NodeConfig,
    robot: &mut Robot,
    endpoint: &mut Endpoint,
    outputs: &mut Outputs,
    rec: &mut Recording,
    stop: &AtomicBool,
) -> Result<f64, Box<dyn Error>> {
    {
        // The initial state, as a paced node publishes it.
        let (sim, io) = robot.view();
        outputs.publish_due(sim.time_s(), &mut [(sim, io)], rec)?;
    }
    let mut progress = Progress(Instant::now());
    loop {
        let (t, dt) = {
            let sim = robot.sim.simulation();
            (sim.time_s(), sim.dt_s())
        };
        progress.line(t, outputs.wall_s());
        if stop.load(Ordering::SeqCst) || config.duration_s.is_some_and(|d| t + 0.5 * dt >= d) {
            return Ok(t);
        }
        endpoint.wait(LOCKSTEP_IDLE_WAIT)?;
        let mut fatal = None;
        endpoint.poll(&mut Stepped {
            robot: &mut *robot,
            outputs: &mut *outputs,
            rec: &mut *rec,
            fatal: &mut fatal,
        });
        if let Some(e) = fatal {
            return Err(e);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A failed write ends the recording; /diagnostics then carries an ERROR naming the
    /// file, the cause and the sim time, where it had an OK with the file before.
    #[test]
    fn a_failed_write_turns_the_recording_status_to_error() {
        let path =
            std::env::temp_dir().join(format!("gelsim-node-status-{}.mcap", std::process::id()));
        let mut rec = Recording::On(Box::new(Recorder::create(&path).unwrap()));
        let ok = rec.status().unwrap();
        assert_eq!(ok.level, DiagnosticStatus::OK);
        assert_eq!(ok.values[0].value, path.display().to_string());
        let enospc = || RecordError::Write {
            path: path.clone(),
            source: std::io::Error::from_raw_os_error(28).into(),
        };
        rec.with(12.5, |_| Err(enospc()));
        let error = rec.status().unwrap();
        assert_eq!(error.level, DiagnosticStatus::ERROR);
        assert_eq!(
            error.message,
            format!(
                "recording stopped: recording to {} failed: No space left on device (os error 28)",
                path.display()
            )
        );
        assert_eq!(error.values[0].value, "12.500000");
        // Nothing is written any more (the closure would panic).
        rec.with(13.0, |_| panic!("wrote after the failure"));
        assert!(Recording::Off.status().is_none());
        std::fs::remove_file(&path).unwrap();
    }
}
