//! One robot of the node: its simulation, its topics, the commands it takes.

use super::WORLD_FRAME;
use super::recording::Recording;
use crate::record::{self, InputIndices, Qos, outcome_message};
use crate::ros::convert;
use crate::ros::diagnostics::CommandTally;
use crate::ros::markers::body_markers;
use crate::ros::messages::{
    BodyState, DiagnosticArray, DiagnosticStatus, FieldCommand, LegSpan, LightCommand,
    MagneticField, MarkerArray, Odometry, PoseStamped, RosMessage,
};
use crate::scene::Command;
use crate::sim::Simulation;
use crate::sim::lockstep::{LocalSim, LockstepError};
use crate::sim::observation::Observation;
use ros2_client::{
    MessageTypeName, Name, Node, Publisher, QosProfile, ROSTime, Subscription,
    qos::{Durability, History, WhenFull},
};
use serde::{Serialize, de::DeserializeOwned};
use std::error::Error;

/// ROS name and type of a topic `name` (absolute, e.g. `/walker1/pose`) carrying `M`.
pub(super) fn topic_name<M: RosMessage>(
    name: &str,
) -> Result<(Name, MessageTypeName), Box<dyn Error>> {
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

pub(super) fn publisher<M: RosMessage + Serialize>(
    node: &mut Node,
    name: &str,
    qos: QosProfile,
) -> Result<Publisher<M>, Box<dyn Error>> {
    let (name, type_name) = topic_name::<M>(name)?;
    let topic = node.create_topic(&name, type_name, &qos)?;
    Ok(node.create_publisher(&topic, Some(qos))?)
}

/// Record `msg` on `topic` at sim time `time_s`, then publish it; a failed publish names
/// the topic.
pub(super) fn send<M: RosMessage + Serialize>(
    rec: &mut Recording,
    publisher: &Publisher<M>,
    topic: &str,
    time_s: f64,
    msg: M,
) -> Result<(), String> {
    rec.write(topic, time_s, &msg);
    publisher
        .publish(msg)
        .map_err(|e| format!("{topic}: {e:?}"))
}

/// `base` with the reliability, durability and depth of `qos`: the one definition of
/// each profile ([`Qos::LATCHED`], [`Qos::STREAM`]) serves the DDS endpoints and the
/// recording's `offered_qos_profiles` alike.
pub(super) fn profile(base: QosProfile, qos: Qos) -> QosProfile {
    let base = if qos.reliable {
        base.reliability_reliable(WhenFull::DEFAULT)
    } else {
        base.reliability_best_effort()
    };
    base.durability(if qos.transient_local {
        Durability::TransientLocal
    } else {
        Durability::Volatile
    })
    .history(History::KeepLast {
        depth: qos.depth as usize,
    })
}

/// A command input: a reliable, volatile stream ([`Qos::STREAM`]).
pub(super) fn subscription<M: RosMessage + DeserializeOwned + 'static>(
    node: &mut Node,
    name: &str,
) -> Result<Subscription<M>, Box<dyn Error>> {
    let qos = profile(QosProfile::subscription_default(), Qos::STREAM);
    let (name, type_name) = topic_name::<M>(name)?;
    let topic = node.create_topic(&name, type_name, &qos)?;
    Ok(node.create_subscription(&topic, Some(qos))?)
}

/// One robot of the node: its simulation and its topics.
pub(super) struct Robot {
    pub(super) sim: LocalSim,
    pub(super) io: RobotIo,
}

impl Robot {
    pub(super) fn view(&mut self) -> RobotView<'_> {
        (self.sim.simulation(), &mut self.io)
    }
}

/// One robot's topics and command statistics (everything but the simulation, so that it
/// can publish while the simulation steps).
pub(super) struct RobotIo {
    pub(super) namespace: String,
    pub(super) pose: Publisher<PoseStamped>,
    pub(super) odom: Publisher<Odometry>,
    pub(super) leg_span: Publisher<LegSpan>,
    pub(super) body_state: Publisher<BodyState>,
    pub(super) markers: Publisher<MarkerArray>,
    /// `<ns>/command_outcomes`: one message per command taken from the input topics.
    pub(super) command_outcomes: Publisher<DiagnosticArray>,
    pub(super) light: Subscription<LightCommand>,
    pub(super) field: Subscription<FieldCommand>,
    pub(super) magnetic_field: Subscription<MagneticField>,
    pub(super) commands: CommandTally,
    /// The `input_index` of the next command per input leaf.
    input_indices: InputIndices,
}

impl RobotIo {
    pub(super) fn new(node: &mut Node, namespace: &str) -> Result<Self, Box<dyn Error>> {
        let state = profile(QosProfile::publisher_default(), Qos::LATCHED);
        let events = profile(QosProfile::publisher_default(), Qos::STREAM);
        let topic = |leaf: &str| format!("{namespace}/{leaf}");
        Ok(RobotIo {
            namespace: namespace.to_string(),
            pose: publisher(node, &topic("pose"), state.clone())?,
            odom: publisher(node, &topic("odom"), state.clone())?,
            leg_span: publisher(node, &topic("leg_span"), state.clone())?,
            body_state: publisher(node, &topic("body_state"), state.clone())?,
            markers: publisher(node, &topic("markers"), state)?,
            command_outcomes: publisher(node, &topic("command_outcomes"), events)?,
            light: subscription(node, &topic("light"))?,
            field: subscription(node, &topic("field"))?,
            magnetic_field: subscription(node, &topic("magnetic_field"))?,
            commands: CommandTally::default(),
            input_indices: InputIndices::default(),
        })
    }

    /// `<ns>/base_link` (a TF frame id).
    pub(super) fn base_frame(&self) -> String {
        convert::base_link_frame(&self.namespace)
    }

    /// Apply to `sim` every command that has arrived, in the order they arrived (across
    /// the input topics: a field program sent after a raw field replaces it, whatever the
    /// topics); count and report the rejected ones, and publish (and record) each one's
    /// outcome on `<ns>/command_outcomes`. A failed publish names the topic.
    pub(super) fn take_commands(
        &mut self,
        sim: &mut Simulation,
        rec: &mut Recording,
    ) -> Result<(), String> {
        let t = sim.time_s();
        let ns = self.namespace.as_str();
        let mut taken = Vec::new();
        {
            let sim: &Simulation = sim;
            let mut inputs = Inputs {
                ns,
                time_s: t,
                rec,
                indices: &mut self.input_indices,
                taken: &mut taken,
            };
            inputs.take(&self.light, "light", |m| {
                convert::light_command(m, WORLD_FRAME, sim.light_direction(&m.source))
                    .map_err(|e| e.to_string())
            });
            inputs.take(&self.field, "field", |m| {
                convert::field_command(m, WORLD_FRAME).map_err(|e| e.to_string())
            });
            inputs.take(&self.magnetic_field, "magnetic_field", |m| {
                convert::magnetic_field_command(m, WORLD_FRAME).map_err(|e| e.to_string())
            });
        }
        // Stable, and each topic's reception times were made non-decreasing as taken, so
        // samples of one topic keep their order; a sample with no reception time (one that
        // did not deserialise, rejected anyway) goes first.
        taken.sort_by_key(|t| t.received);
        let mut failed_publish = None;
        for Taken {
            leaf,
            index,
            command,
            ..
        } in taken
        {
            let added = command.as_ref().ok().and_then(|c| new_light_source(sim, c));
            let result = command.and_then(|command| sim.apply(command).map_err(|e| e.to_string()));
            if let (Ok(()), Some((name, had))) = (&result, added) {
                // Documented, but a misspelt source name does it too: say so.
                eprintln!("note: {ns}/{leaf}: added light source {name:?} (the robot had: {had})");
            }
            self.commands.count(leaf, &result);
            if let Err(reason) = &result {
                eprintln!("warning: {ns}/{leaf}: command rejected: {reason}");
            }
            let input = record::topic(ns, leaf);
            let message = outcome_message(ns, t, &input, &index, &result);
            let outcomes = record::topic(ns, "command_outcomes");
            // A failed publish stops the node, but after every command taken is applied
            // and recorded with its outcome.
            if let Err(e) = send(rec, &self.command_outcomes, &outcomes, t, message) {
                failed_publish.get_or_insert(e);
            }
        }
        failed_publish.map_or(Ok(()), Err)
    }

    /// Count the commands of an IPC `step` call by its result (those before a rejected
    /// one were applied), warning of a rejection.
    pub(super) fn count_ipc_step(
        &mut self,
        commands: usize,
        result: &Result<Observation, LockstepError>,
    ) {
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
    pub(super) fn sound_observation(
        &self,
        sim: &Simulation,
    ) -> Result<Observation, Box<dyn Error>> {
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

    pub(super) fn publish_state(
        &self,
        o: &Observation,
        rec: &mut Recording,
    ) -> Result<(), Box<dyn Error>> {
        let ns = &self.namespace;
        let pose = convert::pose_stamped(o, WORLD_FRAME);
        let span = convert::leg_span(o, &self.base_frame());
        send(rec, &self.pose, &record::topic(ns, "pose"), o.time_s, pose)?;
        let odom = convert::odometry(o, WORLD_FRAME, ns);
        send(rec, &self.odom, &record::topic(ns, "odom"), o.time_s, odom)?;
        send(
            rec,
            &self.leg_span,
            &record::topic(ns, "leg_span"),
            o.time_s,
            span,
        )?;
        // Not published (the node's field input is `<ns>/magnetic_field`), but recorded
        // so that a node recording holds what a `gelsim run` recording does.
        rec.write(
            &record::topic(ns, "applied_field"),
            o.time_s,
            &convert::magnetic_field(o, WORLD_FRAME),
        );
        Ok(())
    }

    pub(super) fn publish_body(
        &self,
        sim: &Simulation,
        rec: &mut Recording,
    ) -> Result<(), Box<dyn Error>> {
        let o = self.sound_observation(sim)?;
        let ns = &self.namespace;
        let state = convert::body_state(&o, WORLD_FRAME);
        let header = convert::header(o.time_s, WORLD_FRAME);
        let markers = body_markers(sim, &self.namespace, &header);
        send(
            rec,
            &self.body_state,
            &record::topic(ns, "body_state"),
            o.time_s,
            state,
        )?;
        send(
            rec,
            &self.markers,
            &record::topic(ns, "markers"),
            o.time_s,
            markers,
        )?;
        Ok(())
    }

    /// Diagnostics of this robot (WARN while commands were rejected since the last report).
    pub(super) fn status(&mut self, sim: &Simulation, wall_s: f64) -> DiagnosticStatus {
        self.commands.status(&self.namespace, sim, wall_s)
    }
}

/// For a light command naming a source `sim` does not have (which adds it, when
/// accepted): the name and the sources it has (`none` when it has none).
fn new_light_source(sim: &Simulation, command: &Command) -> Option<(String, String)> {
    match command {
        Command::Light(light) if sim.light_direction(&light.name).is_none() => {
            let had: Vec<&str> = sim.light_names().collect();
            let had = if had.is_empty() {
                "none".to_string()
            } else {
                had.join(", ")
            };
            Some((light.name.clone(), had))
        }
        _ => None,
    }
}

/// A command taken from an input topic.
struct Taken {
    /// The input topic's leaf (`light`, `field`, `magnetic_field`).
    leaf: &'static str,
    /// Its `input_index` (see [`InputIndices`]), given as it is taken and recorded.
    index: String,
    /// When the node received it (none for a sample that did not deserialise), raised
    /// to the latest of the earlier samples of its topic: a reliable reader hands samples
    /// over in the publisher's order, and a retransmitted one arrives after its successor.
    received: Option<ROSTime>,
    /// The command, or why there is none.
    command: Result<Command, String>,
}

/// The commands taken from a robot's input topics at sim time `time_s`.
struct Inputs<'a> {
    ns: &'a str,
    time_s: f64,
    rec: &'a mut Recording,
    indices: &'a mut InputIndices,
    taken: &'a mut Vec<Taken>,
}

impl Inputs<'_> {
    /// Take every sample waiting on `sub`, recording it on `<ns>/<leaf>` and converting
    /// it with `to_command`; a sample that does not even deserialise is a rejected
    /// command too (with no input recorded).
    fn take<M: RosMessage + 'static>(
        &mut self,
        sub: &Subscription<M>,
        leaf: &'static str,
        to_command: impl Fn(&M) -> Result<Command, String>,
    ) {
        let mut latest: Option<ROSTime> = None;
        loop {
            let (received, command) = match sub.take() {
                Ok(Some((msg, info))) => {
                    self.rec
                        .write(&record::topic(self.ns, leaf), self.time_s, &msg);
                    latest = latest.max(info.received_timestamp());
                    (latest, Ok(to_command(&msg)))
                }
                Ok(None) => break,
                Err(e) => (None, Err(format!("malformed sample: {e:?}"))),
            };
            self.taken.push(Taken {
                leaf,
                index: self.indices.next(leaf, command.is_ok()),
                received,
                command: command.and_then(|c| c),
            });
        }
    }
}

/// A robot as the publishing sees it: its simulation, its topics.
pub(super) type RobotView<'a> = (&'a Simulation, &'a mut RobotIo);
