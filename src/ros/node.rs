//! `gelsim node`: robots as a ROS 2 node over `ros2-client` (DDS, no ROS 2 install).
//!
//! Per robot namespace `<ns>`: publishes `<ns>/pose` (geometry_msgs/PoseStamped),
//! `<ns>/leg_span`, `<ns>/body_state` (gelsim_msgs) and `<ns>/markers`
//! (visualization_msgs/MarkerArray); subscribes `<ns>/light`, `<ns>/field`
//! (gelsim_msgs) and `<ns>/magnetic_field` (sensor_msgs/MagneticField). Shared: `/tf`
//! (world → `<ns>/base_link`), `/clock` (rosgraph_msgs/Clock, sim time) and
//! `/diagnostics`. Every stamp is sim time. State topics are reliable and
//! transient-local with depth 1, so a subscriber that joins late gets the current state.

use super::convert;
use super::diagnostics::CommandTally;
use super::markers::body_markers;
use super::messages::{
    BodyState, Clock, DiagnosticArray, DiagnosticStatus, FieldCommand, KeyValue, LegSpan,
    LightCommand, MagneticField, MarkerArray, PoseStamped, RosMessage, TFMessage,
};
use crate::record::{self, RecordError, Recorder, RobotRecording};
use crate::scene::Scene;
use crate::sim::Simulation;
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

/// One robot of the node: its simulation, topics and command statistics.
struct Robot {
    namespace: String,
    sim: Simulation,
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

impl Robot {
    fn new(node: &mut Node, scene: &Scene, namespace: &str) -> Result<Self, Box<dyn Error>> {
        let state = QosProfile::publisher_default()
            .reliability_reliable(WhenFull::DEFAULT)
            .durability(Durability::TransientLocal)
            .history(History::KeepLast { depth: 1 });
        let topic = |leaf: &str| format!("{namespace}/{leaf}");
        Ok(Robot {
            namespace: namespace.to_string(),
            sim: Simulation::from_scene_for(scene, Drive::Commanded)?,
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

    /// Apply every command that has arrived; count and report the rejected ones (and
    /// record each with its outcome).
    fn take_commands(&mut self, rec: &mut Recording) {
        let t = self.sim.time_s();
        let mut outcomes = Vec::new();
        let sim = &self.sim;
        let recording = &mut self.recording;
        take(
            &self.light,
            "light",
            t,
            rec,
            recording,
            &mut outcomes,
            |m| {
                convert::light_command(m, sim.light_direction(&m.source)).map_err(|e| e.to_string())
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
        for (topic, had_input, outcome) in outcomes {
            let result =
                outcome.and_then(|command| self.sim.apply(command).map_err(|e| e.to_string()));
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

    /// The observation to publish; an error if any of it is not finite (nothing is then
    /// published or recorded).
    fn sound_observation(&self) -> Result<Observation, Box<dyn Error>> {
        let o = self.sim.observe();
        match o.first_non_finite() {
            None => Ok(o),
            Some(field) => Err(format!(
                "robot {}: not published at t = {} s: {field} is not finite",
                self.namespace, o.time_s
            )
            .into()),
        }
    }

    fn publish_state(&self, rec: &mut Recording) -> Result<(), Box<dyn Error>> {
        let o = self.sound_observation()?;
        let ns = &self.namespace;
        let pose = convert::pose_stamped(&o, WORLD_FRAME);
        let span = convert::leg_span(&o, &self.base_frame());
        rec.write(&record::topic(ns, "pose"), o.time_s, &pose);
        rec.write(&record::topic(ns, "leg_span"), o.time_s, &span);
        // Not published (the node's field input is `<ns>/magnetic_field`), but recorded
        // so that a node recording holds what a `gelsim run` recording does.
        rec.write(
            &record::topic(ns, "applied_field"),
            o.time_s,
            &convert::magnetic_field(&o, WORLD_FRAME),
        );
        self.pose
            .publish(pose)
            .map_err(|e| format!("{}/pose: {e:?}", self.namespace))?;
        self.leg_span
            .publish(span)
            .map_err(|e| format!("{}/leg_span: {e:?}", self.namespace))?;
        Ok(())
    }

    fn publish_body(&self, rec: &mut Recording) -> Result<(), Box<dyn Error>> {
        let o = self.sound_observation()?;
        let ns = &self.namespace;
        let state = convert::body_state(&o, WORLD_FRAME);
        let header = convert::header(o.time_s, WORLD_FRAME);
        let markers = body_markers(&self.sim, &self.namespace, &header);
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
    fn status(&mut self, wall_s: f64) -> DiagnosticStatus {
        self.commands.status(&self.namespace, &self.sim, wall_s)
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

/// Run the node until the duration is reached or SIGINT, SIGTERM or SIGHUP arrives (a
/// signal is the normal end: the recording is finished and the node returns `Ok`).
pub fn run(config: &NodeConfig) -> Result<(), Box<dyn Error>> {
    // The recording file is created first: an unwritable path fails before anything runs.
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
    let mut robots = config
        .robots
        .iter()
        .map(|(scene, ns)| Robot::new(&mut node, scene, ns))
        .collect::<Result<Vec<_>, _>>()?;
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
                record::run_metadata(scene, None, &r.sim, ns, &rates),
            )?;
            r.recording = Some(RobotRecording::new(rec, ns, &rates)?);
        }
        // Everything so far on disk: a full disk fails here, before the simulation.
        rec.flush()?;
    }
    let mut rec = rec.map_or(Recording::Off, |r| Recording::On(Box::new(r)));
    let stream = QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 });
    let latched = stream
        .clone()
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 });
    let tf: Publisher<TFMessage> = publisher(&mut node, "/tf", stream.clone())?;
    let clock: Publisher<Clock> = publisher(&mut node, "/clock", stream)?;
    let diagnostics: Publisher<DiagnosticArray> = publisher(&mut node, "/diagnostics", latched)?;
    for (scene, ns) in &config.robots {
        eprintln!("robot {ns}: scene \"{}\"; sub-models:", scene.name);
    }
    for r in &robots {
        eprint!("{}", r.sim.submodels());
    }
    // The node ticks at the smallest robot step; a robot with a longer step advances
    // whenever its next step ends by the tick, so its stamps may lead /clock by up to half
    // its step unless the steps are integer multiples of each other.
    let dt = robots
        .iter()
        .map(|r| r.sim.dt_s())
        .fold(f64::INFINITY, f64::min);
    let (mut state, mut body, mut clock_due, mut diag) = (
        Every::new(config.rates.state_hz),
        Every::new(config.rates.body_hz),
        Every::new(config.rates.clock_hz),
        Every::new(config.rates.diagnostics_hz),
    );
    let started = Instant::now();
    let mut t = 0.0;
    let mut last_line = Instant::now();
    loop {
        if clock_due.due(t) {
            rec.write("/clock", t, &convert::clock(t));
            clock
                .publish(convert::clock(t))
                .map_err(|e| format!("/clock: {e:?}"))?;
        }
        if state.due(t) {
            for r in &robots {
                r.publish_state(&mut rec)?;
            }
            let transforms = robots
                .iter()
                .map(|r| convert::base_transform(&r.sim.observe(), WORLD_FRAME, &r.namespace))
                .collect();
            let message = TFMessage { transforms };
            rec.write("/tf", t, &message);
            tf.publish(message).map_err(|e| format!("/tf: {e:?}"))?;
        }
        if body.due(t) {
            for r in &robots {
                r.publish_body(&mut rec)?;
            }
        }
        let wall = started.elapsed().as_secs_f64();
        if diag.due(t) {
            let mut status: Vec<DiagnosticStatus> =
                robots.iter_mut().map(|r| r.status(wall)).collect();
            status.extend(rec.status());
            let message = DiagnosticArray {
                header: convert::header(t, ""),
                status,
            };
            rec.write("/diagnostics", t, &message);
            diagnostics
                .publish(message)
                .map_err(|e| format!("/diagnostics: {e:?}"))?;
        }
        if last_line.elapsed() >= Duration::from_secs(5) {
            last_line = Instant::now();
            eprintln!(
                "t = {t:.1} s sim, real-time factor {:.2}",
                t / wall.max(1e-9)
            );
        }
        if stop.load(Ordering::SeqCst) || config.duration_s.is_some_and(|d| t + 0.5 * dt >= d) {
            break;
        }
        for r in &mut robots {
            r.take_commands(&mut rec);
        }
        t += dt;
        for r in &mut robots {
            while r.sim.time_s() + 0.5 * r.sim.dt_s() <= t {
                if let Err(e) = r.sim.step() {
                    // A diverged robot stops the node; the recording is finished, holding
                    // everything up to the last sound state.
                    if let Recording::On(rec) = std::mem::replace(&mut rec, Recording::Off) {
                        rec.finish()?;
                    }
                    return Err(format!("robot {}: {e}", r.namespace).into());
                }
            }
        }
        if let Pacing::RealTime(factor) = config.pacing {
            let target = Duration::from_secs_f64(t / factor);
            if let Some(wait) = target.checked_sub(started.elapsed()) {
                std::thread::sleep(wait);
            }
        }
    }
    let wall = started.elapsed().as_secs_f64();
    eprintln!(
        "stopped at t = {t:.3} s sim after {wall:.3} s wall (real-time factor {:.2})",
        t / wall.max(1e-9)
    );
    for r in &robots {
        eprintln!(
            "robot {}: {} command(s) accepted, {} rejected",
            r.namespace, r.commands.accepted, r.commands.rejected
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
