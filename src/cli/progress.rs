//! Progress for long runs: a bar on a terminal, a periodic line otherwise.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Reports sim-time progress toward an end time.
pub struct Progress {
    bar: Option<ProgressBar>,
    end_s: f64,
    started: Instant,
    last_line: Instant,
}

/// Interval between plain progress lines when stderr is not a terminal.
const LINE_INTERVAL: Duration = Duration::from_secs(5);

impl Progress {
    /// Start reporting toward `end_s` of sim time.
    pub fn new(end_s: f64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {percent:>3}% sim {msg} [{elapsed_precise}]",
                )
                .expect("static template"),
            );
            bar
        });
        let now = Instant::now();
        Progress {
            bar,
            end_s,
            started: now,
            last_line: now,
        }
    }

    /// Sim time has reached `t_s`.
    pub fn update(&mut self, t_s: f64) {
        let fraction = (t_s / self.end_s).clamp(0.0, 1.0);
        match &self.bar {
            Some(bar) => {
                let pos = (fraction * 1000.0) as u64;
                if pos != bar.position() {
                    bar.set_position(pos);
                    bar.set_message(format!("{t_s:.1}/{:.1} s", self.end_s));
                }
            }
            None if self.last_line.elapsed() >= LINE_INTERVAL => {
                self.last_line = Instant::now();
                eprintln!(
                    "progress: sim {t_s:.1}/{:.1} s ({:.0}%), wall {:.1} s",
                    self.end_s,
                    100.0 * fraction,
                    self.started.elapsed().as_secs_f64()
                );
            }
            None => {}
        }
    }

    /// Stop and clear the bar.
    pub fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}
