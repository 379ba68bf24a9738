//! Rerun adapter (DESIGN §2: depends on what `sim` publishes, never the reverse): gelsim's
//! ROS 2 messages — read back from a recording, or as a run makes them — logged to a Rerun
//! stream on the `sim_time` timeline, with a default blueprint.
//!
//! Entities, for a robot in namespace `/<ns>`:
//!
//! | entity | archetype | from |
//! | --- | --- | --- |
//! | `world` | ViewCoordinates (right-handed, z up), static | |
//! | `world/<ns>/floor` | Mesh3D: the floor or incline, 10 body lengths around the start, static | scene |
//! | `world/<ns>/obstacles` | Boxes3D, static | scene |
//! | `world/<ns>/body` | Boxes3D, one per rigid piece, coloured by rest curvature (blue flat, red from 500 1/m) | `markers` |
//! | `world/<ns>/centroid` | Points3D | `pose` |
//! | `world/<ns>/trajectory` | LineStrips3D, the centroid's path so far | `pose` |
//! | `world/<ns>/field` | Arrows3D at the centroid, 0.2 m per T | `applied_field` |
//! | `world/<ns>/lights/<source>` | Arrows3D along the light onto the body | scene + accepted `light` commands |
//! | `plots/span/<ns>/leg_m`, `arm_m` | Scalars, m | `leg_span` |
//! | `plots/pose/<ns>/x_m`, `y_m`, `z_m` | Scalars, m | `pose` |
//! | `plots/heading/<ns>/heading_rad` | Scalars, rad | `body_state` |
//! | `plots/travelled/<ns>/travelled_m` | Scalars, m | `body_state` |
//! | `plots/sp/<ns>/mean_sp_fraction` | Scalars | `body_state` |
//! | `plots/curvature/<ns>/<limb>` | Scalars, mean bend curvature, 1/m | `body_state` |
//! | `plots/field/<ns>/x_mt`, `y_mt`, `z_mt` | Scalars, mT | `applied_field` |
//! | `plots/light/<ns>/<source>` | Scalars, W/m² (a step at each change) | scene + accepted `light` commands |

mod lights;
mod robot;

use crate::record::read::Recording;
use crate::record::{MessageSink, Qos, RecordError, topic};
use crate::ros::cdr::to_cdr;
use crate::ros::messages::RosMessage;
use crate::scene::Scene;
use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, RecordingStreamBuilder, Scalars, SeriesLines, ViewCoordinates};
use robot::{Leaf, RobotView};
use std::collections::{BTreeMap, BTreeSet};

/// The timeline everything is logged on (sim time, s).
pub const TIMELINE: &str = "sim_time";

/// Why a view could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The Rerun SDK failed (file, connection, viewer).
    #[error("rerun: {0}")]
    Rerun(#[from] rerun::RecordingStreamError),
    /// The stream could not be flushed to its sink.
    #[error("rerun: {0}")]
    Flush(#[from] rerun::sink::SinkFlushError),
    /// A payload did not decode as the type its topic carries.
    #[error("topic {topic}, message at {time_s} s: {problem}")]
    Decode {
        /// The topic.
        topic: String,
        /// Its sim time, s.
        time_s: f64,
        /// What failed.
        problem: String,
    },
}

/// A robot to show: its namespace (`/walker`) and scene (when known).
#[derive(Debug, Clone)]
pub struct RobotSpec {
    /// Namespace, e.g. `/walker`.
    pub namespace: String,
    /// Its scene (floor, obstacles, lights); `None` shows only what the messages carry.
    pub scene: Option<Scene>,
}

/// What was logged.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ViewSummary {
    /// Entity paths logged to.
    pub entities: Vec<String>,
    /// Messages logged, per topic.
    pub messages: BTreeMap<String, u64>,
    /// The last sim time logged, s.
    pub end_s: f64,
    /// What could not be shown, and why.
    pub notes: Vec<String>,
}

/// Logging calls that also note the entity paths.
pub struct Log<'a> {
    stream: &'a RecordingStream,
    entities: &'a mut BTreeSet<String>,
}

impl Log<'_> {
    fn at(&self, t_s: f64) {
        self.stream.set_duration_secs(TIMELINE, t_s);
    }

    fn log<A: rerun::AsComponents + ?Sized>(&mut self, path: &str, a: &A) -> Result<(), ViewError> {
        self.entities.insert(path.to_string());
        Ok(self.stream.log(path, a)?)
    }

    fn log_static<A: rerun::AsComponents + ?Sized>(
        &mut self,
        path: &str,
        a: &A,
    ) -> Result<(), ViewError> {
        self.entities.insert(path.to_string());
        Ok(self.stream.log_static(path, a)?)
    }

    /// A point of a time series (NaN, e.g. the arm span of a strip, is skipped).
    fn scalar(&mut self, path: &str, v: f64) -> Result<(), ViewError> {
        if v.is_finite() {
            self.log(path, &Scalars::single(v))
        } else {
            Ok(())
        }
    }

    /// A series' display name (static).
    fn series(&mut self, path: &str, name: &str) -> Result<(), ViewError> {
        self.log_static(path, &SeriesLines::new().with_names([name]))
    }
}

/// The default layout: the 3D world beside the time series, one plot per quantity.
pub fn default_blueprint() -> Blueprint {
    let plots = [
        ("plots/span", "leg and arm span, m"),
        ("plots/pose", "centroid, m"),
        ("plots/heading", "heading, rad"),
        ("plots/travelled", "distance travelled, m"),
        ("plots/field", "field, mT"),
        ("plots/light", "light, W/m²"),
        ("plots/curvature", "limb bend curvature, 1/m"),
        ("plots/sp", "mean SP fraction"),
    ]
    .map(|(origin, name)| ContainerLike::from(TimeSeriesView::new(name).with_origin(origin)));
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("body").with_origin("world").into(),
        Vertical::new(plots).into(),
    ]))
}

/// Turns gelsim's messages into Rerun entities, robot by robot.
pub struct Viewer {
    stream: RecordingStream,
    robots: Vec<RobotView>,
    /// Topic → (robot, what it carries).
    topics: BTreeMap<String, (usize, Leaf)>,
    entities: BTreeSet<String>,
    summary: ViewSummary,
}

impl Viewer {
    /// Start a view of `robots` on `stream` (static parts logged now).
    pub fn new(stream: RecordingStream, robots: Vec<RobotSpec>) -> Result<Self, ViewError> {
        let mut topics = BTreeMap::new();
        for (i, robot) in robots.iter().enumerate() {
            for (leaf, name) in Leaf::ALL {
                topics.insert(topic(&robot.namespace, name), (i, leaf));
            }
        }
        let mut viewer = Viewer {
            robots: robots
                .into_iter()
                .map(|r| RobotView::new(&r.namespace, r.scene))
                .collect(),
            topics,
            stream,
            entities: BTreeSet::new(),
            summary: ViewSummary::default(),
        };
        let mut l = Log {
            stream: &viewer.stream,
            entities: &mut viewer.entities,
        };
        l.log_static("world", &ViewCoordinates::RIGHT_HAND_Z_UP())?;
        for robot in &viewer.robots {
            robot.log_series_names(&mut l)?;
        }
        Ok(viewer)
    }

    /// One message (CDR payload) on `topic` at sim time `time_s`; topics a view does not
    /// show (`/tf`, `/clock`, `/diagnostics`, …) are counted and skipped.
    pub fn message(&mut self, topic: &str, time_s: f64, data: &[u8]) -> Result<(), ViewError> {
        *self.summary.messages.entry(topic.to_string()).or_insert(0) += 1;
        self.summary.end_s = self.summary.end_s.max(time_s);
        let Some(&(robot, leaf)) = self.topics.get(topic) else {
            return Ok(());
        };
        let mut l = Log {
            stream: &self.stream,
            entities: &mut self.entities,
        };
        self.robots[robot].message(&mut l, (topic, leaf), time_s, data)
    }

    /// Draw each trajectory to its end (it is redrawn only once per sim second on the
    /// way), flush everything to the sink and say what was logged.
    pub fn finish(mut self) -> Result<ViewSummary, ViewError> {
        let mut l = Log {
            stream: &self.stream,
            entities: &mut self.entities,
        };
        l.at(self.summary.end_s);
        for robot in &self.robots {
            robot.draw_trajectory(&mut l)?;
        }
        self.stream.flush_blocking()?;
        self.summary.entities = std::mem::take(&mut self.entities).into_iter().collect();
        Ok(self.summary)
    }
}

/// A live view: the messages a run writes (the same schedule as its recording) go
/// straight to the Rerun stream.
impl MessageSink for Viewer {
    fn add_topic<M: RosMessage>(&mut self, _topic: &str, _qos: Qos) -> Result<(), RecordError> {
        Ok(())
    }

    fn write<M: RosMessage>(
        &mut self,
        topic: &str,
        time_s: f64,
        msg: &M,
    ) -> Result<(), RecordError> {
        let sink_error = |problem: String| RecordError::Sink {
            sink: "live Rerun view".into(),
            problem,
        };
        let data = to_cdr(msg).map_err(|e| sink_error(e.to_string()))?;
        self.message(topic, time_s, &data)
            .map_err(|e| sink_error(e.to_string()))
    }
}

/// Where a Rerun stream goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Sink {
    /// Save to an `.rrd` file.
    Rrd(std::path::PathBuf),
    /// Stream to a running viewer: `host:port`, or a full `rerun+http://…/proxy` URL.
    Connect(String),
    /// Start a viewer (the `rerun` executable on PATH) and stream to it.
    Spawn,
}

impl Sink {
    /// The sink of the command-line choice: a file, else an address, else a new viewer.
    pub fn from_choice(rrd: Option<std::path::PathBuf>, connect: Option<String>) -> Self {
        match (rrd, connect) {
            (Some(path), _) => Sink::Rrd(path),
            (None, Some(addr)) => Sink::Connect(addr),
            (None, None) => Sink::Spawn,
        }
    }

    /// A gRPC URL for `Connect`: a full URL as given, `host:port` as
    /// `rerun+http://host:port/proxy`.
    pub fn grpc_url(addr: &str) -> String {
        if addr.contains("://") {
            addr.to_string()
        } else {
            format!("rerun+http://{addr}/proxy")
        }
    }

    /// Open a stream of application `gelsim` with the default blueprint.
    pub fn open(&self) -> Result<RecordingStream, ViewError> {
        let builder = RecordingStreamBuilder::new("gelsim").with_blueprint(default_blueprint());
        Ok(match self {
            Sink::Rrd(path) => builder.save(path)?,
            Sink::Connect(addr) => builder.connect_grpc_opts(Sink::grpc_url(addr))?,
            Sink::Spawn => builder.spawn()?,
        })
    }
}

/// The robots of a recording (from its `gelsim` metadata records) with their attached
/// scenes; a scene that does not load in this build is left out (the view shows the
/// messages alone) and named in the returned notes.
pub fn recorded_robots(rec: &Recording) -> (Vec<RobotSpec>, Vec<String>) {
    let metas: Vec<_> = rec.metadata_named("gelsim").collect();
    let mut notes = Vec::new();
    let robots = metas
        .iter()
        .map(|meta| {
            let namespace = meta.get("namespace").cloned().unwrap_or_default();
            let scene = rec.robot_scene(&namespace, metas.len()).and_then(|text| {
                Scene::from_yaml_str(&String::from_utf8_lossy(text))
                    .map_err(|e| notes.push(format!("{namespace}: attached scene: {e}")))
                    .ok()
            });
            RobotSpec { namespace, scene }
        })
        .collect();
    (robots, notes)
}

/// Log every message of `rec` (in file order) to `stream`; `progress` hears how many are
/// done after each.
pub fn log_recording(
    rec: &Recording,
    stream: RecordingStream,
    progress: &mut dyn FnMut(usize),
) -> Result<ViewSummary, ViewError> {
    let (robots, notes) = recorded_robots(rec);
    let mut viewer = Viewer::new(stream, robots)?;
    viewer.summary.notes = notes;
    if let Some(why) = &rec.truncated {
        viewer.summary.notes.push(format!(
            "the file is truncated ({why}): showing what was recorded"
        ));
    }
    for (i, m) in rec.messages.iter().enumerate() {
        viewer.message(&m.topic, m.log_time_ns as f64 * 1e-9, &m.data)?;
        progress(i + 1);
    }
    viewer.finish()
}
