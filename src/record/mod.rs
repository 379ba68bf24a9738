//! MCAP recording adapter (DESIGN §2: depends on `sim`, never the reverse): every
//! observation a run publishes and every command it receives, in the ROS 2 MCAP layout,
//! with the scene attached and what is needed to reproduce the run in metadata.
//!
//! Topics of a robot with namespace `<ns>` (the same names, types and QoS as
//! `gelsim node`, so a recording of `gelsim run` and one of the node read alike):
//!
//! | topic | type | when |
//! | --- | --- | --- |
//! | `<ns>/pose` | geometry_msgs/PoseStamped | state rate |
//! | `<ns>/odom` | nav_msgs/Odometry (pose in world, twist in `<ns>/base_link`) | state rate |
//! | `<ns>/leg_span` | gelsim_msgs/LegSpan | state rate |
//! | `/tf` | tf2_msgs/TFMessage (world → `<ns>/base_link`) | state rate |
//! | `/clock` | rosgraph_msgs/Clock | state rate |
//! | `<ns>/applied_field` | sensor_msgs/MagneticField (the field acting, T) | state rate |
//! | `<ns>/body_state` | gelsim_msgs/BodyState | body rate |
//! | `<ns>/markers` | visualization_msgs/MarkerArray | body rate |
//! | `/diagnostics` | diagnostic_msgs/DiagnosticArray | 1 Hz |
//! | `<ns>/light`, `<ns>/field`, `<ns>/magnetic_field` | the command as received | on receipt |
//! | `<ns>/command_outcomes` | diagnostic_msgs/DiagnosticArray (OK / ERROR + reason) | per command |
//!
//! Inputs keep the topic they arrived on; the field the sim applies is an output on
//! `<ns>/applied_field`, so the `<ns>/magnetic_field` command input and the observed
//! field stay apart. Rates are in sim time; log time = publish time = sim time, ns.
//!
//! Metadata record `gelsim`: version, scene name and file (and its `--set` changes), MD5
//! of the normalised scene YAML, active sub-models (and every decision with its reason),
//! solver settings, rates. Attachment `scene.yaml`: the scene file as given, or as
//! changed by `--set` ([`SceneSource::text`]).

pub mod ending;
pub mod read;
pub mod resim;
pub mod sink;
pub mod writer;

use crate::ros::convert;
use crate::ros::diagnostics::CommandTally;
use crate::ros::markers::body_markers;
use crate::ros::messages::{
    DiagnosticArray, DiagnosticStatus, KeyValue, TFMessage, TransformStamped,
};
use crate::ros::node::WORLD_FRAME;
use crate::scene::{Scene, SceneSource};
use crate::sim::Simulation;
use crate::sim::schedule::Every;
pub use ending::Ending;
pub use sink::MessageSink;
use std::collections::BTreeMap;
use std::path::Path;
pub use writer::{FLUSH_EVERY, Qos, RecordError, RecordSummary, Recorder};

/// Recording rates in sim time, Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// `pose`, `leg_span`, `/tf`, `/clock`, `applied_field`.
    pub state_hz: f64,
    /// `body_state`, `markers`.
    pub body_hz: f64,
    /// `/diagnostics`.
    pub diagnostics_hz: f64,
}

impl Default for Rates {
    fn default() -> Self {
        Rates {
            state_hz: 50.0,
            body_hz: 10.0,
            diagnostics_hz: 1.0,
        }
    }
}

impl Rates {
    /// `state_hz` for the state topics, a fifth of it (at most 10 Hz) for body state and
    /// markers, 1 Hz for diagnostics.
    pub fn from_state_hz(state_hz: f64) -> Self {
        Rates {
            state_hz,
            body_hz: (state_hz / 5.0).min(10.0),
            diagnostics_hz: 1.0,
        }
    }
}

/// `<ns>/<leaf>` for a namespace `/walker` (or `walker`, `/walker/`).
pub fn topic(ns: &str, leaf: &str) -> String {
    let ns = ns.trim_matches('/');
    if ns.is_empty() {
        format!("/{leaf}")
    } else {
        format!("/{ns}/{leaf}")
    }
}

/// Declare every topic of a robot in `ns` (so a reader sees them all, even those that
/// never got a message, such as commands in a scripted run).
pub fn declare_robot_topics(rec: &mut impl MessageSink, ns: &str) -> Result<(), RecordError> {
    use crate::ros::messages::{
        BodyState, Clock, FieldCommand, LegSpan, LightCommand, MagneticField, MarkerArray,
        Odometry, PoseStamped,
    };
    rec.add_topic::<PoseStamped>(&topic(ns, "pose"), Qos::LATCHED)?;
    rec.add_topic::<Odometry>(&topic(ns, "odom"), Qos::LATCHED)?;
    rec.add_topic::<LegSpan>(&topic(ns, "leg_span"), Qos::LATCHED)?;
    rec.add_topic::<BodyState>(&topic(ns, "body_state"), Qos::LATCHED)?;
    rec.add_topic::<MarkerArray>(&topic(ns, "markers"), Qos::LATCHED)?;
    rec.add_topic::<MagneticField>(&topic(ns, "applied_field"), Qos::LATCHED)?;
    rec.add_topic::<TFMessage>("/tf", Qos::STREAM)?;
    rec.add_topic::<Clock>("/clock", Qos::STREAM)?;
    rec.add_topic::<DiagnosticArray>("/diagnostics", Qos::LATCHED)?;
    rec.add_topic::<LightCommand>(&topic(ns, "light"), Qos::STREAM)?;
    rec.add_topic::<FieldCommand>(&topic(ns, "field"), Qos::STREAM)?;
    rec.add_topic::<MagneticField>(&topic(ns, "magnetic_field"), Qos::STREAM)?;
    rec.add_topic::<DiagnosticArray>(&topic(ns, "command_outcomes"), Qos::STREAM)?;
    Ok(())
}

/// The `gelsim` metadata record of one robot: what is needed to reproduce it.
pub fn run_metadata(
    scene: &Scene,
    scene_file: Option<&Path>,
    sim: &Simulation,
    ns: &str,
    rates: &Rates,
) -> BTreeMap<String, String> {
    let normalised = scene.to_yaml();
    let submodels = sim.submodels();
    let active: Vec<&str> = submodels
        .all()
        .iter()
        .filter(|d| d.active)
        .map(|d| d.name)
        .collect();
    BTreeMap::from([
        (
            "gelsim_version".into(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        ("scene_name".into(), scene.name.clone()),
        (
            "scene_file".into(),
            scene_file.map_or(String::new(), |p| p.display().to_string()),
        ),
        (
            "scene_md5".into(),
            format!("{:x}", md5::compute(normalised.as_bytes())),
        ),
        ("namespace".into(), ns.to_string()),
        ("submodels_active".into(), active.join(",")),
        (
            "submodels".into(),
            serde_json::to_string(submodels).unwrap_or_default(),
        ),
        (
            "solver".into(),
            serde_json::to_string(&scene.solver).unwrap_or_default(),
        ),
        ("dt_s".into(), sim.dt_s().to_string()),
        ("state_hz".into(), rates.state_hz.to_string()),
        ("body_hz".into(), rates.body_hz.to_string()),
        ("diagnostics_hz".into(), rates.diagnostics_hz.to_string()),
        ("world_frame".into(), WORLD_FRAME.to_string()),
    ])
}

/// The record of one robot's scripted run (`gelsim run`): which topics are due when, and
/// what goes on them. (`gelsim node` records what it publishes and the commands it takes.)
#[derive(Debug, Clone)]
pub struct RobotRecording {
    ns: String,
    base_frame: String,
    topics: RobotTopics,
    state: Every,
    body: Every,
    diagnostics: Every,
}

#[derive(Debug, Clone)]
struct RobotTopics {
    pose: String,
    odom: String,
    leg_span: String,
    body_state: String,
    markers: String,
    applied_field: String,
}

impl RobotRecording {
    /// Declare the robot's topics in `rec` and start the schedules at t = 0.
    pub fn new(rec: &mut impl MessageSink, ns: &str, rates: &Rates) -> Result<Self, RecordError> {
        declare_robot_topics(rec, ns)?;
        Ok(RobotRecording {
            ns: ns.to_string(),
            base_frame: convert::base_link_frame(ns),
            topics: RobotTopics {
                pose: topic(ns, "pose"),
                odom: topic(ns, "odom"),
                leg_span: topic(ns, "leg_span"),
                body_state: topic(ns, "body_state"),
                markers: topic(ns, "markers"),
                applied_field: topic(ns, "applied_field"),
            },
            state: Every::new(rates.state_hz),
            body: Every::new(rates.body_hz),
            diagnostics: Every::new(rates.diagnostics_hz),
        })
    }

    /// Write whatever is due at the sim's current time (call after every step, and once
    /// before the first). `wall_s` is the wall time since the run started (diagnostics).
    pub fn observe(
        &mut self,
        rec: &mut impl MessageSink,
        sim: &Simulation,
        wall_s: f64,
    ) -> Result<(), RecordError> {
        let t = sim.time_s();
        let state = self.state.due(t);
        let body = self.body.due(t);
        let diagnostics = self.diagnostics.due(t);
        if !(state || body || diagnostics) {
            return Ok(());
        }
        let o = sim.observe();
        if let Some(field) = o.first_non_finite() {
            return Err(RecordError::NonFinite { time_s: t, field });
        }
        if state {
            rec.write(
                &self.topics.pose,
                t,
                &convert::pose_stamped(&o, WORLD_FRAME),
            )?;
            rec.write(
                &self.topics.odom,
                t,
                &convert::odometry(&o, WORLD_FRAME, &self.ns),
            )?;
            rec.write(
                &self.topics.leg_span,
                t,
                &convert::leg_span(&o, &self.base_frame),
            )?;
            rec.write(
                "/tf",
                t,
                &TFMessage {
                    transforms: vec![self.transform(sim)],
                },
            )?;
            rec.write("/clock", t, &convert::clock(t))?;
            rec.write(
                &self.topics.applied_field,
                t,
                &convert::magnetic_field(&o, WORLD_FRAME),
            )?;
        }
        if body {
            rec.write(
                &self.topics.body_state,
                t,
                &convert::body_state(&o, WORLD_FRAME),
            )?;
            let header = convert::header(t, WORLD_FRAME);
            rec.write(
                &self.topics.markers,
                t,
                &body_markers(sim, &self.ns, &header),
            )?;
        }
        if diagnostics {
            rec.write(
                "/diagnostics",
                t,
                &DiagnosticArray {
                    header: convert::header(t, ""),
                    // A scripted run takes no commands: its totals are 0.
                    status: vec![CommandTally::default().status(&self.ns, sim, wall_s)],
                },
            )?;
        }
        Ok(())
    }

    /// The robot's namespace.
    pub fn namespace(&self) -> &str {
        &self.ns
    }

    /// world → `<ns>/base_link` now.
    pub fn transform(&self, sim: &Simulation) -> TransformStamped {
        convert::base_transform(&sim.observe(), WORLD_FRAME, &self.ns)
    }
}

/// The `input_index` of each command taken, per input leaf: its index among the messages
/// recorded on its input topic, or `none` for a sample that did not even deserialise
/// (nothing was recorded on the input topic for it).
#[derive(Debug, Clone, Default)]
pub struct InputIndices(BTreeMap<String, u64>);

impl InputIndices {
    /// The index of the next command taken from `<ns>/<leaf>`.
    pub fn next(&mut self, leaf: &str, had_input: bool) -> String {
        if !had_input {
            return "none".to_string();
        }
        let n = self.0.entry(leaf.to_string()).or_insert(0);
        *n += 1;
        (*n - 1).to_string()
    }
}

/// The message on `<ns>/command_outcomes` for the command that arrived on `input` (the
/// input topic) as its `index`-th message (or `none`), at sim time `time_s`: level OK or
/// ERROR, message `accepted` or the reason.
pub fn outcome_message(
    ns: &str,
    time_s: f64,
    input: &str,
    index: &str,
    outcome: &Result<(), String>,
) -> DiagnosticArray {
    let (level, message) = match outcome {
        Ok(()) => (DiagnosticStatus::OK, "accepted".to_string()),
        Err(reason) => (DiagnosticStatus::ERROR, reason.clone()),
    };
    DiagnosticArray {
        header: convert::header(time_s, ""),
        status: vec![DiagnosticStatus {
            level,
            name: input.to_string(),
            message,
            hardware_id: ns.to_string(),
            values: vec![KeyValue {
                key: "input_index".into(),
                value: index.to_string(),
            }],
        }],
    }
}

/// Open `path` for a run of `scene` (as loaded from `source`) in namespace `ns`: the
/// file is created, the scene is attached as `scene.yaml` and the `gelsim` metadata
/// written, the robot's topics declared, and all of it flushed (so an unwritable path or
/// a full disk fails here, before anything runs).
pub fn start_run(
    path: &Path,
    scene: &Scene,
    source: &SceneSource,
    sim: &Simulation,
    ns: &str,
    rates: &Rates,
) -> Result<(Recorder, RobotRecording), RecordError> {
    let mut rec = Recorder::create(path)?;
    rec.attach(
        "scene.yaml",
        "application/yaml",
        sim.time_s(),
        &source.text(scene),
    )?;
    let mut metadata = run_metadata(scene, Some(&source.path), sim, ns, rates);
    if !source.overrides.is_empty() {
        metadata.insert("scene_changes".into(), source.changes());
    }
    rec.metadata("gelsim", metadata)?;
    let robot = RobotRecording::new(&mut rec, ns, rates)?;
    rec.flush()?;
    Ok((rec, robot))
}
