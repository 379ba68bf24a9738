//! `gelsim replay FILE.mcap [--rrd OUT.rrd | --connect ADDR | --spawn]`: a recording shown
//! in Rerun (see [`crate::view`] for what is logged where).

use super::progress::Progress;
use crate::record::read::Recording;
use crate::view::{self, Sink};
use std::error::Error;
use std::path::Path;

/// Replay `file` into `sink` and print what was logged.
pub fn replay(file: &Path, sink: &Sink) -> Result<(), Box<dyn Error>> {
    let rec = Recording::read(file)?;
    if rec.metadata_named("gelsim").next().is_none() {
        return Err(format!(
            "{}: not a gelsim recording (no `gelsim` metadata record); open a foreign MCAP \
             file in the Rerun viewer directly (`rerun FILE.mcap`)",
            file.display()
        )
        .into());
    }
    let total = rec.messages.len();
    let mut progress = Progress::new();
    let summary = view::log_recording(&rec, sink.open()?, &mut |done| {
        progress.update(done as f64 / total as f64, || {
            format!("{done}/{total} messages")
        })
    });
    progress.finish();
    let summary = summary?;
    for note in &summary.notes {
        eprintln!("note: {note}");
    }
    let count = |leaf: &str| -> u64 {
        summary
            .messages
            .iter()
            .filter(|(topic, _)| topic.ends_with(&format!("/{leaf}")))
            .map(|(_, n)| n)
            .sum()
    };
    println!(
        "replayed {}: {:.3} s of sim time, {} state and {} body frames, {} entities",
        file.display(),
        summary.end_s,
        count("pose"),
        count("markers"),
        summary.entities.len()
    );
    if let Sink::Rrd(out) = sink {
        println!(
            "wrote {} (open it with `rerun {}`)",
            out.display(),
            out.display()
        );
    }
    Ok(())
}
