//! [`Recorder`]: an MCAP file in the ROS 2 layout (what rosbag2's MCAP storage writes), so
//! `ros2 bag`, Foxglove, Rerun, `mcap-ros2-support` and `rosbags` read it.
//!
//! - Header profile `ros2`; one schema per message type (encoding `ros2msg`, the text of
//!   [`crate::ros::schema::ros2msg`]); one channel per topic (message encoding `cdr`,
//!   metadata `offered_qos_profiles` as rosbag2 writes it); payloads are ROS 2 CDR with the
//!   `00 01 00 00` header ([`crate::ros::cdr`]).
//! - Log time = publish time = the message's sim time, ns.
//! - Crash safety: chunks (zstd) are closed and the file flushed at least every
//!   [`FLUSH_EVERY`] of wall time ([`Recorder::flush_if_due`], called on every write), so a
//!   killed process loses at most about that much; what was flushed stays readable (the
//!   summary is missing: readers stream the data section, `mcap recover` rewrites it
//!   whole). [`Recorder::finish`] writes the summary; dropping a recorder without it
//!   still tries to finish, but swallows errors.
//! - A failed write (full disk, file-size limit) is final: `StopAtFailure` refuses every
//!   later write, seek and flush, so nothing (not even the summary a drop would write)
//!   lands after the torn record and what was flushed before stays readable.

use super::ending::{ENDING_RECORD, Ending};
use crate::ros::cdr;
use crate::ros::messages::{RosMessage, Time};
use crate::ros::schema;
use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, WriteOptions, Writer};
use serde::Serialize;
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Longest wall time between two flushes while messages are written.
pub const FLUSH_EVERY: Duration = Duration::from_secs(1);

/// Why recording failed; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file cannot be created (missing folder, no permission, read-only disk).
    #[error("cannot record to {path}: {source}")]
    Create {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        source: std::io::Error,
    },
    /// The file exists already: a recording is never overwritten.
    #[error(
        "cannot record to {path}: the file exists (recordings are never overwritten); \
         remove it or choose another name"
    )]
    Exists {
        /// The file.
        path: PathBuf,
    },
    /// Writing failed (a full disk, an I/O error); what was flushed before stays readable.
    #[error("recording to {path} failed: {}", cause(source))]
    Write {
        /// The file.
        path: PathBuf,
        /// What the writer said.
        source: mcap::McapError,
    },
    /// A message did not serialise.
    #[error("recording to {path}: topic {topic}: {source}")]
    Serialise {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The CDR error.
        source: cdr::CdrError,
    },
    /// Another sink than a file failed (e.g. the live viewer went away).
    #[error("{sink}: {problem}")]
    Sink {
        /// Which sink, e.g. `live Rerun view`.
        sink: String,
        /// What failed.
        problem: String,
    },
    /// An observation with a NaN or infinity was about to be written (never happens for
    /// a run whose divergence guard passed; refused so no such value reaches a file).
    #[error("observation not written at t = {time_s} s: {field} is not finite")]
    NonFinite {
        /// Sim time of the observation, s.
        time_s: f64,
        /// The field of the observation.
        field: String,
    },
    /// One topic used with two types.
    #[error("recording to {path}: topic {topic} has type {existing}, not {requested}")]
    TopicType {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// Its type.
        existing: String,
        /// The other type.
        requested: String,
    },
}

/// The OS's words for an I/O failure (mcap's own `Io` message omits them).
fn cause(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(io) => io.to_string(),
        other => other.to_string(),
    }
}

/// A file that stops at its first failed write: every later write, flush or seek fails
/// with the first error's kind and text, without touching the file (an interrupted call,
/// which is retried, does not count). Sits under the
/// [`BufWriter`], so neither the buffer's nor mcap's clean-up on drop can append to a file
/// whose last record is torn.
#[derive(Debug)]
struct StopAtFailure<W> {
    file: W,
    failed: Option<(io::ErrorKind, String)>,
}

impl<W> StopAtFailure<W> {
    fn new(file: W) -> Self {
        StopAtFailure { file, failed: None }
    }

    fn guard<T>(&mut self, op: impl FnOnce(&mut W) -> io::Result<T>) -> io::Result<T> {
        if let Some((kind, text)) = &self.failed {
            return Err(io::Error::new(
                *kind,
                format!("an earlier write failed: {text}"),
            ));
        }
        op(&mut self.file).inspect_err(|e| {
            if e.kind() != io::ErrorKind::Interrupted {
                self.failed = Some((e.kind(), e.to_string()));
            }
        })
    }
}

impl<W: Write> Write for StopAtFailure<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.guard(|f| f.write(buf))
    }

    fn flush(&mut self) -> io::Result<()> {
        self.guard(|f| f.flush())
    }
}

impl<W: Seek> Seek for StopAtFailure<W> {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.guard(|f| f.seek(pos))
    }
}

/// The QoS a topic was offered with, as rosbag2 records it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Qos {
    /// Reliable (else best effort).
    pub reliable: bool,
    /// Transient local (a late subscriber gets the last `depth` samples), else volatile.
    pub transient_local: bool,
    /// History depth (keep last).
    pub depth: u32,
}

impl Qos {
    /// Latched state (`pose`, `odom`, `leg_span`, `body_state`, `markers`, `/diagnostics`):
    /// reliable, transient local, depth 1, as the node offers them.
    pub const LATCHED: Qos = Qos {
        reliable: true,
        transient_local: true,
        depth: 1,
    };
    /// A stream (`/tf`, `/clock`, commands and their outcomes): reliable, volatile, depth 10.
    pub const STREAM: Qos = Qos {
        reliable: true,
        transient_local: false,
        depth: 10,
    };

    /// The `offered_qos_profiles` YAML of rosbag2 (Humble's form: enum values of rmw,
    /// "infinite" durations as sec 2147483647, nsec 4294967295).
    pub fn offered_qos_profiles(&self) -> String {
        const INFINITE: &str = "    sec: 2147483647\n    nsec: 4294967295\n";
        format!(
            "- history: 1\n  depth: {}\n  reliability: {}\n  durability: {}\n  deadline:\n{INFINITE}  \
             lifespan:\n{INFINITE}  liveliness: 1\n  liveliness_lease_duration:\n{INFINITE}  \
             avoid_ros_namespace_conventions: false",
            self.depth,
            if self.reliable { 1 } else { 2 },
            if self.transient_local { 1 } else { 2 },
        )
    }
}

/// A topic's channel and what went on it.
#[derive(Debug, Clone)]
struct Topic {
    channel: u16,
    type_name: String,
    qos: Qos,
    count: u64,
}

/// What a finished recording holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordSummary {
    /// The file.
    pub path: PathBuf,
    /// Messages per topic.
    pub messages: BTreeMap<String, u64>,
    /// Size of the finished file, bytes.
    pub bytes: u64,
    /// First and last log time, ns of sim time.
    pub time_range_ns: Option<(u64, u64)>,
    /// Flushes (chunk closes) while recording.
    pub flushes: u64,
}

/// An MCAP file being written in the ROS 2 layout.
pub struct Recorder {
    path: PathBuf,
    writer: Writer<BufWriter<StopAtFailure<File>>>,
    topics: HashMap<String, Topic>,
    schemas: HashMap<String, u16>,
    buf: Vec<u8>,
    last_flush: Instant,
    flushes: u64,
    time_range_ns: Option<(u64, u64)>,
    /// Added to sim time to give log times, s: the sum of the clock's jumps back
    /// ([`Recorder::clock_jumped`]), so that log time never goes back.
    log_offset_s: f64,
}

/// Name of the metadata record of each jump of the sim clock.
pub const CLOCK_JUMP_RECORD: &str = "gelsim_clock_jump";

/// Sim time in seconds → ns, rounded as the message stamps are (negative → 0).
pub fn time_ns(t_s: f64) -> u64 {
    let t = Time::from_seconds(t_s);
    (u64::try_from(t.sec).unwrap_or(0)) * 1_000_000_000 + u64::from(t.nanosec)
}

impl Recorder {
    /// Create `path`; fails, naming the path, when it cannot be written or already exists
    /// as a file (which is left untouched). A path that exists but is not a regular file
    /// (a device such as `/dev/full`, a FIFO) is opened for writing.
    pub fn create(path: &Path) -> Result<Self, RecordError> {
        if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
            return Self::open(path, File::options().write(true));
        }
        Self::create_new(path).map_err(|e| match e {
            RecordError::Create { path, source }
                if source.kind() == io::ErrorKind::AlreadyExists =>
            {
                RecordError::Exists { path }
            }
            e => e,
        })
    }

    /// Create `path`, which must not exist yet (an existing file fails with
    /// [`io::ErrorKind::AlreadyExists`] and is left alone).
    fn create_new(path: &Path) -> Result<Self, RecordError> {
        Self::open(path, File::options().write(true).create_new(true))
    }

    fn open(path: &Path, options: &std::fs::OpenOptions) -> Result<Self, RecordError> {
        let file = options.open(path).map_err(|source| RecordError::Create {
            path: path.to_path_buf(),
            source,
        })?;
        let writer = WriteOptions::new()
            .profile("ros2")
            .library(format!("gelsim {}", env!("CARGO_PKG_VERSION")))
            .compression(Some(mcap::Compression::Zstd))
            .create(BufWriter::new(StopAtFailure::new(file)))
            .map_err(|source| RecordError::Write {
                path: path.to_path_buf(),
                source,
            })?;
        Ok(Recorder {
            path: path.to_path_buf(),
            writer,
            topics: HashMap::new(),
            schemas: HashMap::new(),
            buf: Vec::with_capacity(1024),
            last_flush: Instant::now(),
            flushes: 0,
            time_range_ns: None,
            log_offset_s: 0.0,
        })
    }

    /// Create `<dir>/<stem>-<start as YYYYMMDDTHHMMSSZ, UTC>.mcap`, the folder too if
    /// missing; `-2`, `-3`, … is appended while a file of that name exists (two runs
    /// started in the same second never share a file).
    pub fn create_in(
        dir: &Path,
        stem: &str,
        start: chrono::DateTime<chrono::Utc>,
    ) -> Result<Self, RecordError> {
        std::fs::create_dir_all(dir).map_err(|source| RecordError::Create {
            path: dir.to_path_buf(),
            source,
        })?;
        let name = format!("{stem}-{}", start.format("%Y%m%dT%H%M%SZ"));
        let mut attempt = 1;
        loop {
            let file = match attempt {
                1 => format!("{name}.mcap"),
                n => format!("{name}-{n}.mcap"),
            };
            match Self::create_new(&dir.join(file)) {
                Err(RecordError::Create { source, .. })
                    if source.kind() == io::ErrorKind::AlreadyExists =>
                {
                    attempt += 1
                }
                other => return other,
            }
        }
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn write_error(&self, source: mcap::McapError) -> RecordError {
        RecordError::Write {
            path: self.path.clone(),
            source,
        }
    }

    /// Declare `topic` carrying `M`, offered with `qos` (idempotent for the same type).
    pub fn add_topic<M: RosMessage>(&mut self, topic: &str, qos: Qos) -> Result<(), RecordError> {
        let type_name = M::type_name();
        if let Some(existing) = self.topics.get(topic) {
            if existing.type_name == type_name {
                return Ok(());
            }
            return Err(RecordError::TopicType {
                path: self.path.clone(),
                topic: topic.to_string(),
                existing: existing.type_name.clone(),
                requested: type_name,
            });
        }
        let schema_id = match self.schemas.get(&type_name) {
            Some(&id) => id,
            None => {
                let id = self
                    .writer
                    .add_schema(&type_name, "ros2msg", schema::ros2msg::<M>().as_bytes())
                    .map_err(|e| self.write_error(e))?;
                self.schemas.insert(type_name.clone(), id);
                id
            }
        };
        let metadata = BTreeMap::from([(
            "offered_qos_profiles".to_string(),
            qos.offered_qos_profiles(),
        )]);
        let channel = self
            .writer
            .add_channel(schema_id, topic, "cdr", &metadata)
            .map_err(|e| self.write_error(e))?;
        self.topics.insert(
            topic.to_string(),
            Topic {
                channel,
                type_name,
                qos,
                count: 0,
            },
        );
        Ok(())
    }

    /// Write `msg` on `topic` at sim time `time_s` (the topic is declared with
    /// [`Qos::STREAM`] if it was not yet). Flushes when [`FLUSH_EVERY`] has passed.
    pub fn write<M: RosMessage>(
        &mut self,
        topic: &str,
        time_s: f64,
        msg: &M,
    ) -> Result<(), RecordError> {
        if !self.topics.contains_key(topic) {
            self.add_topic::<M>(topic, Qos::STREAM)?;
        }
        cdr::to_cdr_into(msg, &mut self.buf).map_err(|source| RecordError::Serialise {
            path: self.path.clone(),
            topic: topic.to_string(),
            source,
        })?;
        let t = self.topics.get_mut(topic).expect("declared above");
        if t.type_name != M::type_name() {
            return Err(RecordError::TopicType {
                path: self.path.clone(),
                topic: topic.to_string(),
                existing: t.type_name.clone(),
                requested: M::type_name(),
            });
        }
        let ns = time_ns(time_s + self.log_offset_s);
        let header = MessageHeader {
            channel_id: t.channel,
            sequence: t.count as u32,
            log_time: ns,
            publish_time: ns,
        };
        t.count += 1;
        self.time_range_ns = Some(match self.time_range_ns {
            None => (ns, ns),
            Some((a, b)) => (a.min(ns), b.max(ns)),
        });
        self.writer
            .write_to_known_channel(&header, &self.buf)
            .map_err(|e| self.write_error(e))?;
        self.flush_if_due()
    }

    /// The sim clock jumped from `from_s` to `to_s` (a lockstep reset or restore): the
    /// jump is written as a `gelsim_clock_jump` metadata record (`from_s`, `to_s`, and
    /// `log_time_s` where it happened), and after a jump back log times run on from
    /// where they were, so that readers that sort by log time keep the runs apart. The
    /// messages' own stamps stay sim time.
    pub fn clock_jumped(&mut self, from_s: f64, to_s: f64) -> Result<(), RecordError> {
        let entries = BTreeMap::from([
            ("from_s".to_string(), from_s.to_string()),
            ("to_s".to_string(), to_s.to_string()),
            (
                "log_time_s".to_string(),
                (from_s + self.log_offset_s).to_string(),
            ),
        ]);
        self.metadata(CLOCK_JUMP_RECORD, entries)?;
        self.log_offset_s += (from_s - to_s).max(0.0);
        Ok(())
    }

    /// Attach a file (e.g. the scene as `scene.yaml`) at sim time `time_s`.
    pub fn attach(
        &mut self,
        name: &str,
        media_type: &str,
        time_s: f64,
        data: &[u8],
    ) -> Result<(), RecordError> {
        let t = time_ns(time_s);
        self.writer
            .attach(&Attachment {
                log_time: t,
                create_time: t,
                name: name.to_string(),
                media_type: media_type.to_string(),
                data: data.into(),
            })
            .map_err(|e| self.write_error(e))
    }

    /// Write a metadata record `name` with `entries`.
    pub fn metadata(
        &mut self,
        name: &str,
        entries: BTreeMap<String, String>,
    ) -> Result<(), RecordError> {
        self.writer
            .write_metadata(&Metadata {
                name: name.to_string(),
                metadata: entries,
            })
            .map_err(|e| self.write_error(e))
    }

    /// Close the current chunk and flush the file when [`FLUSH_EVERY`] has passed since
    /// the last flush.
    pub fn flush_if_due(&mut self) -> Result<(), RecordError> {
        if self.last_flush.elapsed() >= FLUSH_EVERY {
            self.flush()?;
        }
        Ok(())
    }

    /// Close the current chunk and flush the file now: everything written so far
    /// survives a crash.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.writer.flush().map_err(|e| self.write_error(e))?;
        self.last_flush = Instant::now();
        self.flushes += 1;
        Ok(())
    }

    /// Messages per topic so far.
    pub fn counts(&self) -> BTreeMap<String, u64> {
        self.topics
            .iter()
            .map(|(name, t)| (name.clone(), t.count))
            .collect()
    }

    /// The rosbag2 metadata record (`rosbag2` / `serialized_metadata`, the bag's
    /// `metadata.yaml` as rosbag2 embeds it in an MCAP file).
    fn rosbag2_metadata(&self) -> BTreeMap<String, String> {
        let (start, end) = self.time_range_ns.unwrap_or((0, 0));
        let mut topics: Vec<(&String, &Topic)> = self.topics.iter().collect();
        topics.sort_by_key(|(_, t)| t.channel);
        let mut yaml = format!(
            "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n  \
             duration:\n    nanoseconds: {}\n  starting_time:\n    nanoseconds_since_epoch: {start}\n  \
             message_count: {}\n  topics_with_message_count:\n",
            end - start,
            self.topics.values().map(|t| t.count).sum::<u64>()
        );
        for (name, t) in topics {
            let qos =
                serde_json::to_string(&t.qos.offered_qos_profiles()).expect("a string serialises");
            yaml.push_str(&format!(
                "    - topic_metadata:\n        name: {name}\n        type: {}\n        \
                 serialization_format: cdr\n        offered_qos_profiles: {qos}\n      \
                 message_count: {}\n",
                t.type_name, t.count
            ));
        }
        yaml.push_str(
            "  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths: []\n  \
             files: []\n  custom_data: ~\n",
        );
        BTreeMap::from([
            ("serialized_metadata".to_string(), yaml),
            ("ROS_DISTRO".to_string(), "humble".to_string()),
        ])
    }

    /// Write how the run ended (at `at_s` of sim time), the rosbag2 metadata and the
    /// summary, and close the file (synced to disk).
    pub fn finish(mut self, ending: Ending, at_s: f64) -> Result<RecordSummary, RecordError> {
        self.metadata(ENDING_RECORD, ending.entries(at_s))?;
        let rosbag2 = self.rosbag2_metadata();
        self.metadata("rosbag2", rosbag2)?;
        self.writer.finish().map_err(|e| self.write_error(e))?;
        let summary = RecordSummary {
            messages: self.counts(),
            path: self.path.clone(),
            bytes: 0,
            time_range_ns: self.time_range_ns,
            flushes: self.flushes,
        };
        let io = |source: std::io::Error| RecordError::Write {
            path: summary.path.clone(),
            source: source.into(),
        };
        let file = self
            .writer
            .into_inner()
            .into_inner()
            .map_err(|e| io(e.into_error()))?
            .file;
        file.sync_all().map_err(io)?;
        let bytes = file.metadata().map_err(io)?.len();
        Ok(RecordSummary { bytes, ..summary })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;
    use std::io::Cursor;
    use std::rc::Rc;

    /// An in-memory file whose writes fail while `full` is set (a full disk that may
    /// free up again), shared so that its bytes can be read after the writer is gone.
    #[derive(Clone, Default)]
    struct Disk {
        bytes: Rc<RefCell<Cursor<Vec<u8>>>>,
        full: Rc<RefCell<bool>>,
    }

    impl Write for Disk {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if *self.full.borrow() {
                return Err(io::Error::from_raw_os_error(28)); // ENOSPC
            }
            self.bytes.borrow_mut().write(buf)
        }

        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    impl Seek for Disk {
        fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
            self.bytes.borrow_mut().seek(pos)
        }
    }

    /// The disk fills mid-chunk and frees up at once: mcap's writer, finished or dropped
    /// after the error, would rewrite the chunk header and append its summary; the guard
    /// lets nothing after the failed write reach the disk.
    #[test]
    fn nothing_reaches_the_file_after_a_failed_write() {
        let disk = Disk::default();
        // Uncompressed, through a small buffer: message bytes reach the disk as written.
        let mut writer = WriteOptions::new()
            .compression(None)
            .create(BufWriter::with_capacity(
                64,
                StopAtFailure::new(disk.clone()),
            ))
            .unwrap();
        let schema = writer.add_schema("t", "ros2msg", b"float64 x").unwrap();
        let channel = writer
            .add_channel(schema, "/t", "cdr", &BTreeMap::new())
            .unwrap();
        let message = |i: u64| MessageHeader {
            channel_id: channel,
            sequence: i as u32,
            log_time: i,
            publish_time: i,
        };
        for i in 0..10 {
            writer
                .write_to_known_channel(&message(i), &[0; 100])
                .unwrap();
        }
        writer.flush().unwrap();
        let flushed = disk.bytes.borrow().get_ref().len();
        *disk.full.borrow_mut() = true;
        let failed = (10..1000)
            .map(|i| writer.write_to_known_channel(&message(i), &[0; 100]))
            .find_map(Result::err);
        let at_failure = disk.bytes.borrow().get_ref().clone();
        assert!(failed.is_some() && at_failure.len() >= flushed);
        *disk.full.borrow_mut() = false;
        let err = writer.finish().unwrap_err();
        drop(writer);
        assert!(*disk.bytes.borrow().get_ref() == at_failure, "{err}");
    }

    /// The default recording's name: `<stem>-<UTC start>.mcap`, then `-2`, `-3`, … for
    /// a second run started in the same second; the first file is left alone.
    #[test]
    fn default_names_never_overwrite() {
        let dir = std::env::temp_dir().join(format!("gelsim-create-in-{}", std::process::id()));
        let start = chrono::DateTime::from_timestamp(1_800_000_000, 0).unwrap();
        let first = Recorder::create_in(&dir, "w1", start).unwrap();
        let first_path = first.path().to_path_buf();
        first.finish(Ending::Completed, 0.0).unwrap();
        let size = std::fs::metadata(&first_path).unwrap().len();
        let second = Recorder::create_in(&dir, "w1", start).unwrap();
        let third = Recorder::create_in(&dir, "w1", start).unwrap();
        assert_eq!(first_path, dir.join("w1-20270115T080000Z.mcap"));
        assert_eq!(second.path(), dir.join("w1-20270115T080000Z-2.mcap"));
        assert_eq!(third.path(), dir.join("w1-20270115T080000Z-3.mcap"));
        assert_eq!(std::fs::metadata(&first_path).unwrap().len(), size);
        drop((second, third));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
