//! The node's MCAP recording: a failed write ends it, the simulation goes on.

use crate::record::{RecordError, Recorder};
use crate::ros::messages::{DiagnosticStatus, KeyValue, RosMessage};
use crate::scene::Scene;

/// The node's recording. A failed write ends it (the file keeps what was flushed before;
/// nothing more is written to it) while the simulation goes on: a full disk must not take
/// the robots away from the ROS graph driving them. The failure is reported on stderr at
/// once, on /diagnostics from then on, and in the exit status.
pub(super) enum Recording {
    Off,
    On(Box<Recorder>),
    Failed { error: RecordError, at_s: f64 },
}

impl Recording {
    /// Run `write` on the recorder, if recording; a failure at sim time `time_s` ends
    /// the recording.
    pub(super) fn with(
        &mut self,
        time_s: f64,
        write: impl FnOnce(&mut Recorder) -> Result<(), RecordError>,
    ) {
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
    pub(super) fn write<M: RosMessage>(&mut self, topic: &str, time_s: f64, msg: &M) {
        self.with(time_s, |rec| rec.write(topic, time_s, msg));
    }

    /// The recorder's status on /diagnostics (none when not recording): OK with the file
    /// and the message count, or ERROR with the failure.
    pub(super) fn status(&self) -> Option<DiagnosticStatus> {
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

/// `<ns1>+<ns2>…` of a node's robots, as a file name stem (`/a/b` → `a_b`).
pub(super) fn recording_stem(robots: &[(Scene, String)]) -> String {
    let names: Vec<String> = robots
        .iter()
        .map(|(_, ns)| ns.trim_matches('/').replace('/', "_"))
        .collect();
    names.join("+")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::RecordError;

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
