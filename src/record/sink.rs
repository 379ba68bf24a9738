//! [`MessageSink`]: where a robot's messages go — an MCAP file ([`Recorder`]), a live view
//! (`view::Viewer`), both (a pair), or nowhere (`None`). The schedule that decides what is
//! due when ([`super::RobotRecording`]) writes to any of them, so a live view shows exactly
//! what a recording holds.

use super::writer::{Qos, RecordError, Recorder};
use crate::ros::messages::RosMessage;

/// A destination for typed ROS 2 messages stamped in sim time.
pub trait MessageSink {
    /// Declare `topic` carrying `M`, offered with `qos`.
    fn add_topic<M: RosMessage>(&mut self, topic: &str, qos: Qos) -> Result<(), RecordError>;
    /// Write `msg` on `topic` at sim time `time_s`, s.
    fn write<M: RosMessage>(
        &mut self,
        topic: &str,
        time_s: f64,
        msg: &M,
    ) -> Result<(), RecordError>;
}

impl MessageSink for Recorder {
    fn add_topic<M: RosMessage>(&mut self, topic: &str, qos: Qos) -> Result<(), RecordError> {
        Recorder::add_topic::<M>(self, topic, qos)
    }

    fn write<M: RosMessage>(
        &mut self,
        topic: &str,
        time_s: f64,
        msg: &M,
    ) -> Result<(), RecordError> {
        Recorder::write(self, topic, time_s, msg)
    }
}

impl<S: MessageSink> MessageSink for Option<S> {
    fn add_topic<M: RosMessage>(&mut self, topic: &str, qos: Qos) -> Result<(), RecordError> {
        self.as_mut()
            .map_or(Ok(()), |s| s.add_topic::<M>(topic, qos))
    }

    fn write<M: RosMessage>(
        &mut self,
        topic: &str,
        time_s: f64,
        msg: &M,
    ) -> Result<(), RecordError> {
        self.as_mut()
            .map_or(Ok(()), |s| s.write(topic, time_s, msg))
    }
}

/// Both, in order (the first failure stops the write).
impl<A: MessageSink, B: MessageSink> MessageSink for (A, B) {
    fn add_topic<M: RosMessage>(&mut self, topic: &str, qos: Qos) -> Result<(), RecordError> {
        self.0.add_topic::<M>(topic, qos)?;
        self.1.add_topic::<M>(topic, qos)
    }

    fn write<M: RosMessage>(
        &mut self,
        topic: &str,
        time_s: f64,
        msg: &M,
    ) -> Result<(), RecordError> {
        self.0.write(topic, time_s, msg)?;
        self.1.write(topic, time_s, msg)
    }
}
