//! Reading a gelsim recording back: every channel, message, attachment and metadata record
//! of an MCAP file, in file order (chunks decompressed). A file cut short by a crash (no
//! summary, no end magic) reads up to the last complete record and is marked truncated.

use mcap::read::{ChunkFlattener, Options};
use mcap::records::Record;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why a recording cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file cannot be opened.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        source: std::io::Error,
    },
    /// Not an MCAP file at all.
    #[error("{path} is not an MCAP file: {reason}")]
    NotMcap {
        /// The file.
        path: PathBuf,
        /// What the reader said.
        reason: String,
    },
}

/// One recorded message.
#[derive(Debug, Clone)]
pub struct RecordedMessage {
    /// Its topic.
    pub topic: String,
    /// Sequence number on its channel.
    pub sequence: u32,
    /// Log time, ns (= sim time in a gelsim recording).
    pub log_time_ns: u64,
    /// The payload (ROS 2 CDR).
    pub data: Vec<u8>,
}

/// A channel: topic and the name of its schema (the ROS type).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordedChannel {
    /// The topic.
    pub topic: String,
    /// The schema name, e.g. `geometry_msgs/msg/PoseStamped` (empty without a schema).
    pub type_name: String,
}

/// Everything in a recording.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    /// MCAP header profile (`ros2`).
    pub profile: String,
    /// Channels in the order they were declared.
    pub channels: Vec<RecordedChannel>,
    /// Messages in file order.
    pub messages: Vec<RecordedMessage>,
    /// Attachments: (name, bytes).
    pub attachments: Vec<(String, Vec<u8>)>,
    /// Metadata records: (name, entries), in file order.
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
    /// The file ended before its summary (a crash); what precedes the cut was read.
    pub truncated: Option<String>,
}

impl Recording {
    /// Read `path` whole.
    pub fn read(path: &Path) -> Result<Recording, ReadError> {
        let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_bytes(&bytes).map_err(|reason| ReadError::NotMcap {
            path: path.to_path_buf(),
            reason,
        })
    }

    /// Read an MCAP file from memory; `Err` with the reason if it is not MCAP.
    pub fn from_bytes(bytes: &[u8]) -> Result<Recording, String> {
        if bytes.len() < 8 || &bytes[..8] != mcap::MAGIC {
            return Err("it does not start with the MCAP magic bytes".into());
        }
        let reader = ChunkFlattener::new_with_options(bytes, Options::IgnoreEndMagic.into())
            .map_err(|e| e.to_string())?;
        let mut out = Recording::default();
        let mut schemas: BTreeMap<u16, String> = BTreeMap::new();
        let mut channels: BTreeMap<u16, usize> = BTreeMap::new();
        for record in reader {
            let record = match record {
                Ok(r) => r,
                Err(e) => {
                    if out.profile.is_empty() && out.messages.is_empty() {
                        return Err(e.to_string());
                    }
                    out.truncated = Some(e.to_string());
                    break;
                }
            };
            match record {
                Record::Header(h) => out.profile = h.profile,
                Record::Schema { header, .. } => {
                    schemas.insert(header.id, header.name);
                }
                Record::Channel(c) => {
                    if channels.contains_key(&c.id) {
                        continue;
                    }
                    channels.insert(c.id, out.channels.len());
                    out.channels.push(RecordedChannel {
                        topic: c.topic,
                        type_name: schemas.get(&c.schema_id).cloned().unwrap_or_default(),
                    });
                }
                Record::Message { header, data } => {
                    let Some(&i) = channels.get(&header.channel_id) else {
                        return Err(format!(
                            "a message on channel {} before the channel was declared",
                            header.channel_id
                        ));
                    };
                    out.messages.push(RecordedMessage {
                        topic: out.channels[i].topic.clone(),
                        sequence: header.sequence,
                        log_time_ns: header.log_time,
                        data: data.into_owned(),
                    });
                }
                Record::Attachment { header, data, .. } => {
                    out.attachments.push((header.name, data.into_owned()));
                }
                Record::Metadata(m) => out.metadata.push((m.name, m.metadata)),
                // The summary repeats schemas and channels: the data section is all.
                Record::DataEnd(_) => break,
                _ => {}
            }
        }
        Ok(out)
    }

    /// The metadata records called `name`, in file order.
    pub fn metadata_named<'a>(
        &'a self,
        name: &'a str,
    ) -> impl Iterator<Item = &'a BTreeMap<String, String>> + 'a {
        self.metadata
            .iter()
            .filter(move |(n, _)| n == name)
            .map(|(_, m)| m)
    }

    /// The attachment called `name`.
    pub fn attachment(&self, name: &str) -> Option<&[u8]> {
        self.attachments
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, d)| d.as_slice())
    }

    /// The scene attached for the robot in namespace `ns`, of `robots` recorded: its own
    /// `<ns>.scene.yaml`, or in a one-robot recording `scene.yaml`.
    pub fn robot_scene(&self, ns: &str, robots: usize) -> Option<&[u8]> {
        let own = robot_scene_name(ns);
        match robots {
            1 => self
                .attachment("scene.yaml")
                .or_else(|| self.attachment(&own)),
            _ => self.attachment(&own),
        }
    }

    /// The channel of `topic`.
    pub fn channel(&self, topic: &str) -> Option<&RecordedChannel> {
        self.channels.iter().find(|c| c.topic == topic)
    }
}

/// Name of the scene attachment of the robot in namespace `ns` in a several-robot
/// recording.
pub fn robot_scene_name(ns: &str) -> String {
    format!("{}.scene.yaml", ns.trim_matches('/'))
}
