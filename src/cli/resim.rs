//! `gelsim resim FILE.mcap`: re-simulate a recording and report whether every recorded
//! observation is reproduced bit for bit (exit 0), or the first mismatch (exit 1).

use super::progress::Progress;
use crate::record::read::Recording;
use crate::record::resim::{ResimReport, resim_reporting};
use crate::scene::Scene;
use std::error::Error;
use std::io::Write;
use std::path::Path;

/// Re-simulate `file` (with `scene` instead of the attached scene, if given); print the
/// report (and write it as JSON to `out`). A mismatch exits with status 1.
pub fn resim(file: &Path, scene: Option<&Path>, out: Option<&Path>) -> Result<(), Box<dyn Error>> {
    let rec = Recording::read(file)?;
    let scene = scene.map(Scene::load).transpose()?;
    let mut progress = Progress::new();
    let report = resim_reporting(&rec, scene.as_ref(), &mut |t_s, end_s| {
        progress.update(t_s / end_s.max(f64::MIN_POSITIVE), || {
            format!("re-simulated {t_s:.1}/{end_s:.1} s")
        })
    });
    progress.finish();
    let report = report.map_err(|e| format!("{}: {e}", file.display()))?;
    print_report(file, &report);
    if let Some(out) = out {
        let json = serde_json::to_string_pretty(&report)?;
        std::fs::write(out, json + "\n")
            .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    }
    if !report.reproduced() {
        std::io::stdout().flush()?;
        std::process::exit(1);
    }
    Ok(())
}

fn print_report(file: &Path, r: &ResimReport) {
    println!("recording       {}", file.display());
    for robot in &r.robots {
        println!(
            "robot {:<10} scene \"{}\", {} drive, {} steps, {} command(s) re-applied ({} rejected again)",
            robot.namespace,
            robot.scene,
            robot.drive,
            robot.steps,
            robot.commands_accepted + robot.commands_rejected,
            robot.commands_rejected
        );
    }
    for note in &r.notes {
        println!("note            {note}");
    }
    for (topic, why) in &r.not_compared {
        println!("not compared    {topic} ({why})");
    }
    match &r.mismatch {
        None => println!(
            "reproduced: {} messages on {} channels match bit for bit",
            r.matched_messages(),
            r.matched.len()
        ),
        Some(m) => {
            println!(
                "NOT reproduced: {} messages on {} channels matched before the first mismatch",
                r.matched_messages(),
                r.matched.len()
            );
            println!("first mismatch  {m}");
        }
    }
}
