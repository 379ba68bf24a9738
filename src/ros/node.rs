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
    BodyState, Clock, DiagnosticArray, DiagnosticStatus, FieldCommand, LegSpan, LightCommand,
    MagneticField, MarkerArray, PoseStamped, RosMessage, TFMessage,
};
use crate::record::{self, Recorder, RobotRecording};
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
    /// Stop after this much sim time, s (`None`: until SIGINT/SIGTERM).
    pub duration_s: Option<f64>,
    /// Record everything published and every command received (with its outcome) to
    /// this MCAP file (see `crate::record`).
    pub record: Option<std::path::PathBuf>,
}

/// Write `msg` to the recording, if there is one.
fn record<M: RosMessage>(
    rec: &mut Option<Recorder>,
    topic: &str,
    time_s: f64,
    msg: &M,
) -> Result<(), Box<dyn Error>> {
    if let Some(rec) = rec {
        rec.write(topic, time_s, msg)?;
    }
    Ok(())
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
    fn take_commands(&mut self, rec: &mut Option<Recorder>) -> Result<(), Box<dyn Error>> {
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
        )?;
        take(
            &self.field,
            "field",
            t,
            rec,
            recording,
            &mut outcomes,
            |m| convert::field_command(m).map_err(|e| e.to_string()),
        )?;
        take(
            &self.magnetic_field,
            "magnetic_field",
            t,
            rec,
            recording,
            &mut outcomes,
            |m| Ok(convert::magnetic_field_command(m)),
        )?;
        for (topic, had_input, outcome) in outcomes {
            let result =
                outcome.and_then(|command| self.sim.apply(command).map_err(|e| e.to_string()));
            if let (Some(rec), Some(r)) = (rec.as_mut(), self.recording.as_mut()) {
                r.command_outcome(rec, t, topic, had_input, &result)?;
            }
            self.commands.count(topic, &result);
            if let Err(reason) = &result {
                eprintln!(
                    "warning: {}/{topic}: command rejected: {reason}",
                    self.namespace
                );
            }
        }
        Ok(())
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

    fn publish_state(&self, rec: &mut Option<Recorder>) -> Result<(), Box<dyn Error>> {
        let o = self.sound_observation()?;
        let ns = &self.namespace;
        let pose = convert::pose_stamped(&o, WORLD_FRAME);
        let span = convert::leg_span(&o, &self.base_frame());
        record(rec, &record::topic(ns, "pose"), o.time_s, &pose)?;
        record(rec, &record::topic(ns, "leg_span"), o.time_s, &span)?;
        // Not published (the node's field input is `<ns>/magnetic_field`), but recorded
        // so that a node recording holds what a `gelsim run` recording does.
        record(
            rec,
            &record::topic(ns, "applied_field"),
            o.time_s,
            &convert::magnetic_field(&o, WORLD_FRAME),
        )?;
        self.pose
            .publish(pose)
            .map_err(|e| format!("{}/pose: {e:?}", self.namespace))?;
        self.leg_span
            .publish(span)
            .map_err(|e| format!("{}/leg_span: {e:?}", self.namespace))?;
        Ok(())
    }

    fn publish_body(&self, rec: &mut Option<Recorder>) -> Result<(), Box<dyn Error>> {
        let o = self.sound_observation()?;
        let ns = &self.namespace;
        let state = convert::body_state(&o, WORLD_FRAME);
        let header = convert::header(o.time_s, WORLD_FRAME);
        let markers = body_markers(&self.sim, &self.namespace, &header);
        record(rec, &record::topic(ns, "body_state"), o.time_s, &state)?;
        record(rec, &record::topic(ns, "markers"), o.time_s, &markers)?;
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
    rec: &mut Option<Recorder>,
    recording: &mut Option<RobotRecording>,
    out: &mut Vec<(&'static str, bool, Result<crate::scene::Command, String>)>,
    to_command: F,
) -> Result<(), Box<dyn Error>>
where
    F: Fn(&M) -> Result<crate::scene::Command, String>,
{
    loop {
        match sub.take() {
            Ok(Some((msg, _info))) => {
                if let (Some(rec), Some(r)) = (rec.as_mut(), recording.as_mut()) {
                    r.command_input(rec, time_s, leaf, &msg)?;
                }
                out.push((leaf, true, to_command(&msg)));
            }
            Ok(None) => break,
            Err(e) => out.push((leaf, false, Err(format!("malformed sample: {e:?}")))),
        }
    }
    Ok(())
}

/// Run the node until the duration is reached or SIGINT/SIGTERM arrives.
pub fn run(config: &NodeConfig) -> Result<(), Box<dyn Error>> {
    // The recording file is created first: an unwritable path fails before anything runs.
    let mut rec = config.record.as_deref().map(Recorder::create).transpose()?;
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
                format!("{}.scene.yaml", ns.trim_matches('/'))
            };
            rec.attach(&name, "application/yaml", 0.0, scene.to_yaml().as_bytes())?;
            rec.metadata(
                "gelsim",
                record::run_metadata(scene, None, &r.sim, ns, &rates),
            )?;
            r.recording = Some(RobotRecording::new(rec, ns, &rates)?);
        }
    }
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
            record(&mut rec, "/clock", t, &convert::clock(t))?;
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
            record(&mut rec, "/tf", t, &message)?;
            tf.publish(message).map_err(|e| format!("/tf: {e:?}"))?;
        }
        if body.due(t) {
            for r in &robots {
                r.publish_body(&mut rec)?;
            }
        }
        let wall = started.elapsed().as_secs_f64();
        if diag.due(t) {
            let message = DiagnosticArray {
                header: convert::header(t, ""),
                status: robots.iter_mut().map(|r| r.status(wall)).collect(),
            };
            record(&mut rec, "/diagnostics", t, &message)?;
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
            r.take_commands(&mut rec)?;
        }
        t += dt;
        for r in &mut robots {
            while r.sim.time_s() + 0.5 * r.sim.dt_s() <= t {
                if let Err(e) = r.sim.step() {
                    // A diverged robot stops the node; the recording is finished, holding
                    // everything up to the last sound state.
                    if let Some(rec) = rec.take() {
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
    if let Some(rec) = rec {
        let summary = rec.finish()?;
        eprintln!(
            "recorded {} messages to {} ({:.1} kB)",
            summary.messages.values().sum::<u64>(),
            summary.path.display(),
            summary.bytes as f64 / 1e3
        );
    }
    Ok(())
}
