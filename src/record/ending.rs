//! How a recorded run ended: the `gelsim_end` metadata record, written as the file is
//! finished, so that a reader tells a run that ran its duration from one cut short.

use std::collections::BTreeMap;

/// Name of the metadata record.
pub const ENDING_RECORD: &str = "gelsim_end";

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ending<'a> {
    /// It ran its duration.
    Completed,
    /// A signal (or a client) ended it early.
    Interrupted,
    /// The simulation diverged: the divergence guard's error.
    Diverged(&'a str),
    /// Something else stopped it: the error (a failed trace write or publish).
    Failed(&'a str),
}

impl Ending<'_> {
    /// The record's entries: `outcome` (`completed`, `interrupted`, `diverged`,
    /// `failed`), `sim_time_s` where the run stopped, and `error` when there is one.
    pub fn entries(&self, at_s: f64) -> BTreeMap<String, String> {
        let (outcome, error) = match self {
            Ending::Completed => ("completed", None),
            Ending::Interrupted => ("interrupted", None),
            Ending::Diverged(e) => ("diverged", Some(e)),
            Ending::Failed(e) => ("failed", Some(e)),
        };
        let mut entries = BTreeMap::from([
            ("outcome".to_string(), outcome.to_string()),
            ("sim_time_s".to_string(), at_s.to_string()),
        ]);
        if let Some(e) = error {
            entries.insert("error".into(), e.to_string());
        }
        entries
    }
}

/// One line saying how the run of a `gelsim_end` record's `entries` ended, e.g.
/// "diverged at t = 3.200 s sim: …".
pub fn describe(entries: &BTreeMap<String, String>) -> String {
    let outcome = entries.get("outcome").map_or("?", String::as_str);
    let at = entries.get("sim_time_s").map_or("?".into(), |t| {
        t.parse::<f64>().map_or(t.clone(), |t| format!("{t:.3}"))
    });
    let mut line = format!("{outcome} at t = {at} s sim");
    if let Some(e) = entries.get("error") {
        line.push_str(": ");
        line.push_str(e);
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ending_reads_back_as_one_line() {
        let line = |ending: Ending| describe(&ending.entries(3.25));
        assert_eq!(line(Ending::Completed), "completed at t = 3.250 s sim");
        assert_eq!(line(Ending::Interrupted), "interrupted at t = 3.250 s sim");
        assert_eq!(
            line(Ending::Diverged("step 812: joint 3 strain is NaN")),
            "diverged at t = 3.250 s sim: step 812: joint 3 strain is NaN"
        );
        assert_eq!(
            line(Ending::Failed("trace: disk full")),
            "failed at t = 3.250 s sim: trace: disk full"
        );
    }
}
