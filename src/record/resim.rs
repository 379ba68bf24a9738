//! Re-simulation of a recording (`gelsim resim`): rebuild every recorded robot from its
//! attached scene exactly as the recording run built it, re-apply every recorded command
//! at the step it landed on, and compare every recorded observation with the
//! re-simulated one, byte for byte (CDR payloads).
//!
//! - Drive: the one whose sub-model decisions equal the recorded `submodels` metadata
//!   (`gelsim run` builds [`Drive::Scripted`], `gelsim node` [`Drive::Commanded`]).
//! - Ticks: as the node and `gelsim run` advance (`t += dt` of the smallest robot step;
//!   each robot steps while its next step ends by the tick). Observations are compared
//!   at the tick whose (robot) sim time, in ns, equals the message's log time.
//! - Commands: the node takes commands after publishing at sim time `t` and before the
//!   step to `t + dt`; it records each input and its outcome at `t`. Re-simulation takes
//!   the outcomes recorded at the robot's sim time in their order, converts each input
//!   (all before any is applied, as the node does) and applies them; the fresh outcome
//!   message (accepted, or the reason of a rejection) must equal the recorded one.
//! - Compared: `<ns>/pose`, `odom`, `leg_span`, `applied_field`, `body_state`, `markers`,
//!   `command_outcomes`, `/tf`, `/clock`. Not compared: `/diagnostics` (wall-clock
//!   values). Inputs (`<ns>/light`, `field`, `magnetic_field`) are re-applied.

use super::ending::{ENDING_RECORD, describe};
use super::read::{RecordedMessage, Recording, robot_scene_name};
use super::writer::{CLOCK_JUMP_RECORD, time_ns};
use super::{outcome_message, topic};
use crate::ros::cdr::{from_cdr, to_cdr};
use crate::ros::convert;
use crate::ros::markers::body_markers;
use crate::ros::messages::{
    BodyState, Clock, DiagnosticArray, FieldCommand, LegSpan, LightCommand, MagneticField,
    MarkerArray, Odometry, PoseStamped, RosMessage, TFMessage,
};
use crate::ros::node::WORLD_FRAME;
use crate::scene::{Command, Scene};
use crate::sim::Simulation;
use crate::sim::submodels::{Drive, SubModels};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;
use serde_norway::Value as Yaml;
use std::collections::{BTreeMap, VecDeque};

/// Why a recording cannot be re-simulated at all (a mismatch is a [`Mismatch`]).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct ResimError(pub String);

/// The first recorded message the re-simulation does not reproduce.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mismatch {
    /// The topic.
    pub channel: String,
    /// Log (= sim) time of the recorded message, ns.
    pub log_time_ns: u64,
    /// The first differing field (a path such as `pose.position.x`).
    pub field: String,
    /// The recorded value.
    pub recorded: String,
    /// The re-simulated value.
    pub resimulated: String,
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} at t = {:.9} s: {}: recorded {}, re-simulated {}",
            self.channel,
            self.log_time_ns as f64 * 1e-9,
            self.field,
            self.recorded,
            self.resimulated
        )
    }
}

/// One re-simulated robot.
#[derive(Debug, Clone, Serialize)]
pub struct ResimRobot {
    /// Namespace.
    pub namespace: String,
    /// Scene name.
    pub scene: String,
    /// `scripted` (as `gelsim run`) or `commanded` (as `gelsim node`).
    pub drive: String,
    /// Steps re-simulated.
    pub steps: u64,
    /// Commands re-applied and accepted / rejected.
    pub commands_accepted: u64,
    /// Commands rejected again.
    pub commands_rejected: u64,
}

/// What `gelsim resim` found.
#[derive(Debug, Clone, Serialize)]
pub struct ResimReport {
    /// The robots.
    pub robots: Vec<ResimRobot>,
    /// Messages that matched, per channel.
    pub matched: BTreeMap<String, u64>,
    /// Channels with messages that were not compared, and why.
    pub not_compared: BTreeMap<String, String>,
    /// Differences between the recording's build and this one (version, scene hash,
    /// sub-models, step), and a truncated file.
    pub notes: Vec<String>,
    /// The first mismatch, if any.
    pub mismatch: Option<Mismatch>,
}

impl ResimReport {
    /// Messages that matched in all.
    pub fn matched_messages(&self) -> u64 {
        self.matched.values().sum()
    }

    /// Whether every compared message matched.
    pub fn reproduced(&self) -> bool {
        self.mismatch.is_none()
    }
}

/// A robot being re-simulated.
struct Robot {
    ns: String,
    sim: Simulation,
    base_frame: String,
    /// Its observation topics that have messages.
    observations: Vec<String>,
    outcomes: VecDeque<usize>,
    inputs: BTreeMap<String, Vec<usize>>,
    info: ResimRobot,
}

const OBSERVATION_LEAVES: [&str; 6] = [
    "pose",
    "odom",
    "leg_span",
    "applied_field",
    "body_state",
    "markers",
];
const INPUT_LEAVES: [&str; 3] = ["light", "field", "magnetic_field"];

fn expected_type(leaf: &str) -> String {
    match leaf {
        "pose" => PoseStamped::type_name(),
        "odom" => Odometry::type_name(),
        "leg_span" => LegSpan::type_name(),
        "applied_field" | "magnetic_field" => MagneticField::type_name(),
        "body_state" => BodyState::type_name(),
        "markers" => MarkerArray::type_name(),
        "light" => LightCommand::type_name(),
        "field" => FieldCommand::type_name(),
        _ => DiagnosticArray::type_name(),
    }
}

fn md5_of(scene: &Scene) -> String {
    format!("{:x}", md5::compute(scene.to_yaml().as_bytes()))
}

fn drive_name(d: Drive) -> &'static str {
    match d {
        Drive::Scripted => "scripted",
        Drive::Commanded => "commanded",
    }
}

/// A scalar of a message as text (floats in their shortest round-trip form).
fn scalar(v: &Value) -> String {
    match v {
        Value::String(s) => format!("{s:?}"),
        other => serde_json::to_string(other).unwrap_or_default(),
    }
}

/// The first difference between `recorded` and `fresh` (values of one message, whose
/// mappings keep the fields in declaration order).
fn first_difference(path: &str, recorded: &Yaml, fresh: &Yaml) -> Option<(String, String, String)> {
    let show = |v: &Yaml| serde_json::to_value(v).map_or("?".into(), |j| scalar(&j));
    match (recorded, fresh) {
        (Yaml::Mapping(a), Yaml::Mapping(b)) => {
            for (k, va) in a {
                let key = k.as_str().map_or_else(|| show(k), str::to_string);
                let p = if path.is_empty() {
                    key
                } else {
                    format!("{path}.{key}")
                };
                match b.get(k) {
                    Some(vb) => {
                        if let Some(d) = first_difference(&p, va, vb) {
                            return Some(d);
                        }
                    }
                    None => return Some((p, show(va), "(absent)".into())),
                }
            }
            None
        }
        (Yaml::Sequence(a), Yaml::Sequence(b)) => {
            for (i, (va, vb)) in a.iter().zip(b).enumerate() {
                if let Some(d) = first_difference(&format!("{path}[{i}]"), va, vb) {
                    return Some(d);
                }
            }
            (a.len() != b.len()).then(|| {
                (
                    format!("{path} (length)"),
                    a.len().to_string(),
                    b.len().to_string(),
                )
            })
        }
        _ => {
            (show(recorded) != show(fresh)).then(|| (path.to_string(), show(recorded), show(fresh)))
        }
    }
}

/// Compare a recorded payload with a fresh message, bit for bit.
fn compare<M: RosMessage + Serialize + DeserializeOwned>(
    msg: &RecordedMessage,
    fresh: &M,
) -> Result<(), Mismatch> {
    let bytes = to_cdr(fresh).map_err(|e| Mismatch {
        channel: msg.topic.clone(),
        log_time_ns: msg.log_time_ns,
        field: "(payload)".into(),
        recorded: format!("{} bytes", msg.data.len()),
        resimulated: format!("does not serialise: {e}"),
    })?;
    if bytes == msg.data {
        return Ok(());
    }
    let mismatch = |field: String, recorded: String, resimulated: String| Mismatch {
        channel: msg.topic.clone(),
        log_time_ns: msg.log_time_ns,
        field,
        recorded,
        resimulated,
    };
    let recorded: M = match from_cdr(&msg.data) {
        Ok(m) => m,
        Err(e) => {
            return Err(mismatch(
                "(payload)".into(),
                format!("undecodable as {}: {e}", M::type_name()),
                format!("{} bytes", bytes.len()),
            ));
        }
    };
    let (a, b) = (
        serde_norway::to_value(&recorded).unwrap_or(Yaml::Null),
        serde_norway::to_value(fresh).unwrap_or(Yaml::Null),
    );
    Err(match first_difference("", &a, &b) {
        Some((field, r, s)) => mismatch(field, r, s),
        None => {
            let at = bytes
                .iter()
                .zip(&msg.data)
                .position(|(x, y)| x != y)
                .unwrap_or(bytes.len().min(msg.data.len()));
            mismatch(
                format!("(payload byte {at})"),
                format!("{:?}", msg.data.get(at)),
                format!("{:?}", bytes.get(at)),
            )
        }
    })
}

/// Re-simulate `rec`. `scene_override` replaces the attached scene (one-robot recordings
/// only): the way to check a changed model against a recording.
pub fn resim(rec: &Recording, scene_override: Option<&Scene>) -> Result<ResimReport, ResimError> {
    resim_reporting(rec, scene_override, &mut |_, _| {})
}

/// [`resim`], telling `progress` the sim time reached and the recording's last, s, after
/// every step of the node's clock.
pub fn resim_reporting(
    rec: &Recording,
    scene_override: Option<&Scene>,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<ResimReport, ResimError> {
    let metas: Vec<&BTreeMap<String, String>> = rec.metadata_named("gelsim").collect();
    if metas.is_empty() {
        return Err(ResimError(format!(
            "not a gelsim recording: no `gelsim` metadata record (profile {:?}, {} channel(s), \
             {} metadata record(s))",
            rec.profile,
            rec.channels.len(),
            rec.metadata.len()
        )));
    }
    if scene_override.is_some() && metas.len() > 1 {
        return Err(ResimError(format!(
            "--scene replaces the scene of a one-robot recording; this one has {} robots",
            metas.len()
        )));
    }
    let mut notes = vec![match rec.metadata_named(ENDING_RECORD).next() {
        Some(end) => format!("the recorded run ended: {}", describe(end)),
        None => format!(
            "no `{ENDING_RECORD}` record: the recording was never finished, or was made \
             before gelsim wrote one"
        ),
    }];
    let jumps: Vec<&BTreeMap<String, String>> = rec.metadata_named(CLOCK_JUMP_RECORD).collect();
    if let Some(first) = jumps.first() {
        let at = first.get("log_time_s").map_or("?", String::as_str);
        notes.push(format!(
            "the clock jumped {} time(s) (lockstep reset or restore), first at log time {at} \
             s; the IPC calls that did it are not recorded, so the re-simulation cannot \
             follow past it",
            jumps.len()
        ));
    }
    if let Some(why) = &rec.truncated {
        notes.push(format!(
            "the file is truncated ({why}): re-simulating what was recorded"
        ));
    }
    // Message indices per topic, in file order.
    let mut by_topic: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    for (i, m) in rec.messages.iter().enumerate() {
        by_topic.entry(m.topic.as_str()).or_default().push(i);
    }
    let check_type = |topic: &str, expected: &str| -> Result<(), ResimError> {
        match rec.channel(topic) {
            Some(c) if c.type_name != expected => Err(ResimError(format!(
                "not a gelsim recording: topic {topic} has type {}, not {expected}",
                c.type_name
            ))),
            _ => Ok(()),
        }
    };
    let mut robots = Vec::new();
    for meta in &metas {
        let get = |k: &str| meta.get(k).cloned().unwrap_or_default();
        let ns = get("namespace");
        let scene = match scene_override {
            Some(s) => s.clone(),
            None => {
                let text = rec.robot_scene(&ns, metas.len()).ok_or_else(|| {
                    ResimError(format!(
                        "the recording has no scene attachment for robot {ns} (scene.yaml or {})",
                        robot_scene_name(&ns)
                    ))
                })?;
                let text = String::from_utf8_lossy(text);
                Scene::from_yaml_str(&text).map_err(|e| {
                    ResimError(format!(
                        "the scene attached for robot {ns} does not load in this build: {e}"
                    ))
                })?
            }
        };
        let version = get("gelsim_version");
        if version != env!("CARGO_PKG_VERSION") {
            notes.push(format!(
                "{ns}: recorded by gelsim {version}, re-simulated by gelsim {}",
                env!("CARGO_PKG_VERSION")
            ));
        }
        let md5 = md5_of(&scene);
        if md5 != get("scene_md5") {
            notes.push(format!(
                "{ns}: scene hash differs: recorded {}, {} {md5}",
                get("scene_md5"),
                if scene_override.is_some() {
                    "--scene"
                } else {
                    "the attached scene as this build loads it"
                }
            ));
        }
        // The drive whose decisions are the recorded ones; else as the recorder would.
        let recorded_submodels = get("submodels");
        let hint = if get("scene_file").is_empty() {
            [Drive::Commanded, Drive::Scripted]
        } else {
            [Drive::Scripted, Drive::Commanded]
        };
        let decisions = |d: Drive| {
            SubModels::choose_for(&scene, d)
                .map(|s| serde_json::to_string(&s).unwrap_or_default())
                .map_err(|e| ResimError(format!("{ns}: {e}")))
        };
        let drive = match hint
            .into_iter()
            .find(|&d| decisions(d).is_ok_and(|s| s == recorded_submodels))
        {
            Some(d) => d,
            None => {
                notes.push(format!(
                    "{ns}: sub-model decisions differ from the recorded ones (recorded {recorded_submodels}, now {}); driving it {}",
                    decisions(hint[0])?,
                    drive_name(hint[0])
                ));
                hint[0]
            }
        };
        let sim = Simulation::from_scene_for(&scene, drive)
            .map_err(|e| ResimError(format!("{ns}: {e}")))?;
        if sim.dt_s().to_string() != get("dt_s") {
            notes.push(format!(
                "{ns}: step differs: recorded dt_s {}, now {}",
                get("dt_s"),
                sim.dt_s()
            ));
        }
        for leaf in OBSERVATION_LEAVES
            .iter()
            .chain(&INPUT_LEAVES)
            .chain(&["command_outcomes"])
        {
            check_type(&topic(&ns, leaf), &expected_type(leaf))?;
        }
        let observations = OBSERVATION_LEAVES
            .iter()
            .map(|leaf| topic(&ns, leaf))
            .collect();
        let outcomes = by_topic
            .get(topic(&ns, "command_outcomes").as_str())
            .cloned()
            .unwrap_or_default()
            .into();
        let inputs = INPUT_LEAVES
            .iter()
            .map(|leaf| {
                (
                    leaf.to_string(),
                    by_topic
                        .get(topic(&ns, leaf).as_str())
                        .cloned()
                        .unwrap_or_default(),
                )
            })
            .collect();
        robots.push(Robot {
            base_frame: convert::base_link_frame(&ns),
            info: ResimRobot {
                namespace: ns.clone(),
                scene: scene.name.clone(),
                drive: drive_name(drive).into(),
                steps: 0,
                commands_accepted: 0,
                commands_rejected: 0,
            },
            ns,
            sim,
            observations,
            outcomes,
            inputs,
        });
    }
    check_type("/tf", &TFMessage::type_name())?;
    check_type("/clock", &Clock::type_name())?;
    let mut queues: BTreeMap<String, VecDeque<usize>> = BTreeMap::new();
    let mut not_compared = BTreeMap::new();
    let known_inputs: Vec<String> = robots
        .iter()
        .flat_map(|r| INPUT_LEAVES.iter().map(|l| topic(&r.ns, l)))
        .collect();
    for (t, idx) in &by_topic {
        let compared = *t == "/tf"
            || *t == "/clock"
            || robots.iter().any(|r| {
                r.observations.iter().any(|o| o == t) || topic(&r.ns, "command_outcomes") == *t
            });
        if compared {
            if !t.ends_with("/command_outcomes") {
                queues.insert(t.to_string(), idx.iter().copied().collect());
            }
        } else if known_inputs.iter().any(|i| i == t) {
            not_compared.insert(t.to_string(), "input: re-applied".to_string());
        } else if *t == "/diagnostics" {
            not_compared.insert(
                t.to_string(),
                "wall-clock values (real-time factor)".to_string(),
            );
        } else {
            not_compared.insert(t.to_string(), "not a gelsim output".to_string());
        }
    }
    for r in &mut robots {
        r.observations.retain(|t| queues.contains_key(t));
    }
    let last_ns = rec
        .messages
        .iter()
        .filter(|m| queues.contains_key(&m.topic) || m.topic.ends_with("/command_outcomes"))
        .map(|m| m.log_time_ns)
        .max()
        .unwrap_or(0);
    let dt = robots
        .iter()
        .map(|r| r.sim.dt_s())
        .fold(f64::INFINITY, f64::min);
    let mut matched: BTreeMap<String, u64> = BTreeMap::new();
    let report = |mismatch: Option<Mismatch>, robots: &[Robot], matched: BTreeMap<String, u64>| {
        ResimReport {
            robots: robots.iter().map(|r| r.info.clone()).collect(),
            matched,
            not_compared: not_compared.clone(),
            notes: notes.clone(),
            mismatch,
        }
    };
    let mut t = 0.0_f64;
    let result: Result<(), Mismatch> = (|| {
        loop {
            let tick_ns = time_ns(t);
            for r in &robots {
                let now = time_ns(r.sim.time_s());
                let mut obs = None;
                for name in &r.observations {
                    let q = queues.get_mut(name).expect("queued above");
                    while let Some(&i) = q.front() {
                        let m = &rec.messages[i];
                        if m.log_time_ns > now {
                            break;
                        }
                        if m.log_time_ns < now {
                            return Err(missed(m, r.sim.time_s()));
                        }
                        let o = obs.get_or_insert_with(|| r.sim.observe());
                        let leaf = name.rsplit('/').next().unwrap_or_default();
                        match leaf {
                            "pose" => compare(m, &convert::pose_stamped(o, WORLD_FRAME))?,
                            "odom" => compare(m, &convert::odometry(o, WORLD_FRAME, &r.ns))?,
                            "leg_span" => compare(m, &convert::leg_span(o, &r.base_frame))?,
                            "applied_field" => {
                                compare(m, &convert::magnetic_field(o, WORLD_FRAME))?
                            }
                            "body_state" => compare(m, &convert::body_state(o, WORLD_FRAME))?,
                            _ => compare(
                                m,
                                &body_markers(
                                    &r.sim,
                                    &r.ns,
                                    &convert::header(o.time_s, WORLD_FRAME),
                                ),
                            )?,
                        }
                        *matched.entry(name.clone()).or_default() += 1;
                        q.pop_front();
                    }
                }
            }
            for shared in ["/tf", "/clock"] {
                let Some(q) = queues.get_mut(shared) else {
                    continue;
                };
                while let Some(&i) = q.front() {
                    let m = &rec.messages[i];
                    if m.log_time_ns > tick_ns {
                        break;
                    }
                    if m.log_time_ns < tick_ns {
                        return Err(missed(m, t));
                    }
                    if shared == "/tf" {
                        let transforms = robots
                            .iter()
                            .map(|r| convert::base_transform(&r.sim.observe(), WORLD_FRAME, &r.ns))
                            .collect();
                        compare(m, &TFMessage { transforms })?;
                    } else {
                        compare(m, &convert::clock(t))?;
                    }
                    *matched.entry(shared.to_string()).or_default() += 1;
                    q.pop_front();
                }
            }
            let pending = queues.values().any(|q| !q.is_empty())
                || robots.iter().any(|r| !r.outcomes.is_empty());
            if !pending {
                return Ok(());
            }
            if tick_ns > last_ns {
                // Something is left that no tick reached (a log time off the step grid).
                let first = queues
                    .values()
                    .filter_map(|q| q.front())
                    .chain(robots.iter().filter_map(|r| r.outcomes.front()))
                    .min()
                    .copied()
                    .expect("pending");
                return Err(missed(&rec.messages[first], t));
            }
            for r in &mut robots {
                reapply(rec, r, &mut matched)?;
            }
            t += dt;
            for r in &mut robots {
                while r.sim.time_s() + 0.5 * r.sim.dt_s() <= t {
                    if let Err(e) = r.sim.step() {
                        return Err(Mismatch {
                            channel: r.ns.clone(),
                            log_time_ns: time_ns(r.sim.time_s()),
                            field: "(simulation)".into(),
                            recorded: "the recording goes on".into(),
                            resimulated: e.to_string(),
                        });
                    }
                    r.info.steps += 1;
                }
            }
            progress(t, 1e-9 * last_ns as f64);
        }
    })();
    Ok(report(result.err(), &robots, matched))
}

fn missed(m: &RecordedMessage, now_s: f64) -> Mismatch {
    Mismatch {
        channel: m.topic.clone(),
        log_time_ns: m.log_time_ns,
        field: "(log time)".into(),
        recorded: format!("a message at {} ns", m.log_time_ns),
        resimulated: format!(
            "no sample at that time (the re-simulation passed it; now t = {now_s:.9} s)"
        ),
    }
}

/// Re-apply the commands whose outcomes were recorded at the robot's sim time.
fn reapply(
    rec: &Recording,
    r: &mut Robot,
    matched: &mut BTreeMap<String, u64>,
) -> Result<(), Mismatch> {
    let now_s = r.sim.time_s();
    let now = time_ns(now_s);
    let mut batch = Vec::new();
    while let Some(&i) = r.outcomes.front() {
        let m = &rec.messages[i];
        if m.log_time_ns > now {
            break;
        }
        if m.log_time_ns < now {
            return Err(missed(m, now_s));
        }
        r.outcomes.pop_front();
        batch.push(m);
    }
    // Convert every command of the batch first (the node converts on taking them), then
    // apply them in the recorded order.
    let mut converted: Vec<(&RecordedMessage, String, String, Result<Command, String>)> =
        Vec::new();
    for m in batch {
        let bad = |what: String| Mismatch {
            channel: m.topic.clone(),
            log_time_ns: m.log_time_ns,
            field: "(payload)".into(),
            recorded: what,
            resimulated: "cannot re-apply it".into(),
        };
        let outcome: DiagnosticArray =
            from_cdr(&m.data).map_err(|e| bad(format!("undecodable outcome: {e}")))?;
        let status = outcome
            .status
            .first()
            .ok_or_else(|| bad("an outcome with no status".into()))?;
        let input = status.name.clone();
        let index = status
            .values
            .iter()
            .find(|kv| kv.key == "input_index")
            .map(|kv| kv.value.clone())
            .unwrap_or_else(|| "none".into());
        let leaf = input
            .strip_prefix(&topic(&r.ns, ""))
            .unwrap_or(&input)
            .to_string();
        let command = if index == "none" {
            // A sample that did not even deserialise: nothing to re-apply, the recorded
            // reason stands.
            Err(status.message.clone())
        } else {
            let i: usize = index
                .parse()
                .map_err(|_| bad(format!("input_index {index:?}")))?;
            let payload = r
                .inputs
                .get(&leaf)
                .and_then(|v| v.get(i))
                .map(|&j| &rec.messages[j].data)
                .ok_or_else(|| bad(format!("input {i} of {input}, which is not recorded")))?;
            let undecodable =
                |e: crate::ros::cdr::CdrError| bad(format!("input {i} of {input}: {e}"));
            match leaf.as_str() {
                "light" => {
                    let msg: LightCommand = from_cdr(payload).map_err(undecodable)?;
                    convert::light_command(&msg, WORLD_FRAME, r.sim.light_direction(&msg.source))
                        .map_err(|e| e.to_string())
                }
                "field" => {
                    let msg: FieldCommand = from_cdr(payload).map_err(undecodable)?;
                    convert::field_command(&msg, WORLD_FRAME).map_err(|e| e.to_string())
                }
                "magnetic_field" => {
                    let msg: MagneticField = from_cdr(payload).map_err(undecodable)?;
                    convert::magnetic_field_command(&msg, WORLD_FRAME).map_err(|e| e.to_string())
                }
                _ => return Err(bad(format!("an outcome for unknown input {input}"))),
            }
        };
        converted.push((m, input, index, command));
    }
    for (m, input, index, command) in converted {
        let result = command.and_then(|c| r.sim.apply(c).map_err(|e| e.to_string()));
        match result {
            Ok(()) => r.info.commands_accepted += 1,
            Err(_) => r.info.commands_rejected += 1,
        }
        compare(m, &outcome_message(&r.ns, now_s, &input, &index, &result))?;
        *matched.entry(m.topic.clone()).or_default() += 1;
    }
    Ok(())
}
