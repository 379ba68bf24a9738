//! Progress for long runs: a bar on a terminal, a periodic line otherwise.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Reports the fraction of some work that is done.
pub struct Progress {
    bar: Option<ProgressBar>,
    started: Instant,
    last_line: Instant,
}

/// Interval between plain progress lines when stderr is not a terminal.
const LINE_INTERVAL: Duration = Duration::from_secs(5);

/// Steps of the bar.
const BAR_STEPS: u64 = 1000;

impl Progress {
    /// Start reporting.
    pub fn new() -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(BAR_STEPS);
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {percent:>3}% {msg} [{elapsed_precise}]")
                    .expect("static template"),
            );
            bar
        });
        let now = Instant::now();
        Progress {
            bar,
            started: now,
            last_line: now,
        }
    }

    /// `fraction` of the work is done; `what` says how much (e.g. "sim 3.0/10.0 s").
    pub fn update(&mut self, fraction: f64, what: impl FnOnce() -> String) {
        let fraction = fraction.clamp(0.0, 1.0);
        match &self.bar {
            Some(bar) => {
                let pos = (fraction * BAR_STEPS as f64) as u64;
                if pos != bar.position() {
                    bar.set_position(pos);
                    bar.set_message(what());
                }
            }
            None if self.last_line.elapsed() >= LINE_INTERVAL => {
                self.last_line = Instant::now();
                eprintln!(
                    "progress: {} ({:.0}%), wall {:.1} s",
                    what(),
                    100.0 * fraction,
                    self.started.elapsed().as_secs_f64()
                );
            }
            None => {}
        }
    }

    /// Print `line` on stderr without breaking the bar.
    fn println(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    /// Stop and clear the bar.
    pub fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}

/// One run of several that [`while_reporting`] follows.
#[derive(Debug, Clone, Copy)]
pub struct Planned {
    /// Sim time it runs, s.
    pub duration_s: f64,
    /// What one second of its sim time costs, relative to the other runs.
    pub cost_per_s: f64,
}

/// Progress of several runs stepping on one or more threads: each step adds the sim
/// time it advanced its run, each finished run counts whole (one that fails early
/// included), and [`while_reporting`]'s thread shows the share of the planned cost done.
pub struct SharedProgress {
    runs: Vec<Planned>,
    advanced_ns: Vec<AtomicU64>,
    finished: AtomicUsize,
    display: Mutex<Progress>,
}

impl SharedProgress {
    /// A step advanced run `run` by `dt_s` of sim time.
    pub fn advance(&self, run: usize, dt_s: f64) {
        self.advanced_ns[run].fetch_add((dt_s * 1e9).round() as u64, Ordering::Relaxed);
    }

    /// Run `run` has ended (its whole cost is done); print `line` about it.
    pub fn finished(&self, run: usize, line: &str) {
        let whole_ns = (self.runs[run].duration_s * 1e9).round() as u64;
        self.advanced_ns[run].fetch_max(whole_ns, Ordering::Relaxed);
        self.finished.fetch_add(1, Ordering::Relaxed);
        self.lock().println(line);
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Progress> {
        // A reporter that panicked leaves a display that is still fit to print.
        self.display.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Share of the planned cost done, in [0, 1].
    fn fraction(&self) -> f64 {
        let (done, total) = self.runs.iter().zip(&self.advanced_ns).fold(
            (0.0, 0.0),
            |(done, total), (run, advanced)| {
                let advanced_s = 1e-9 * advanced.load(Ordering::Relaxed) as f64;
                (
                    done + run.cost_per_s * advanced_s.min(run.duration_s),
                    total + run.cost_per_s * run.duration_s,
                )
            },
        );
        if total > 0.0 { done / total } else { 1.0 }
    }

    fn report(&self) {
        let fraction = self.fraction();
        let finished = self.finished.load(Ordering::Relaxed);
        let runs = self.runs.len();
        self.lock()
            .update(fraction, || format!("{finished} of {runs} runs done"));
    }
}

/// Sets its flag when dropped.
struct StopOnDrop<'a>(&'a AtomicBool);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// How often [`while_reporting`]'s thread reads the runs' progress.
const REPORT_INTERVAL: Duration = Duration::from_millis(100);

/// Run `work` while a thread reports how far it has taken `runs`: a bar on a terminal,
/// a periodic line otherwise.
pub fn while_reporting<T>(runs: Vec<Planned>, work: impl FnOnce(&SharedProgress) -> T) -> T {
    let shared = SharedProgress {
        advanced_ns: runs.iter().map(|_| AtomicU64::new(0)).collect(),
        runs,
        finished: AtomicUsize::new(0),
        display: Mutex::new(Progress::new()),
    };
    let done = AtomicBool::new(false);
    let out = std::thread::scope(|scope| {
        scope.spawn(|| {
            while !done.load(Ordering::Relaxed) {
                std::thread::sleep(REPORT_INTERVAL);
                shared.report();
            }
        });
        // Set on the way out, a panic of `work` included: the scope waits for the
        // reporter, which would otherwise loop on.
        let _stop = StopOnDrop(&done);
        work(&shared)
    });
    shared
        .display
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .finish();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_progress_weighs_each_run_by_its_cost_and_counts_a_failed_run_whole() {
        let runs = vec![
            Planned {
                duration_s: 10.0,
                cost_per_s: 1.0,
            },
            Planned {
                duration_s: 10.0,
                cost_per_s: 3.0,
            },
        ];
        while_reporting(runs, |progress| {
            assert_eq!(progress.fraction(), 0.0);
            // Half of the cheap run: 5 of 40 cost units.
            progress.advance(0, 2.5);
            progress.advance(0, 2.5);
            assert_eq!(progress.fraction(), 5.0 / 40.0);
            // The costly run fails after 1 s: it counts whole, 30 more units.
            progress.advance(1, 1.0);
            progress.finished(1, "run 2 failed");
            assert_eq!(progress.fraction(), 35.0 / 40.0);
            // A run's steps beyond its planned duration count no more than it.
            progress.advance(0, 7.0);
            assert_eq!(progress.fraction(), 1.0);
        });
    }

    #[test]
    fn a_panic_in_the_work_ends_the_reporter_instead_of_hanging() {
        let planned = vec![Planned {
            duration_s: 1.0,
            cost_per_s: 1.0,
        }];
        // Without the stop on unwind the scope would wait for the reporter forever.
        let result = std::panic::catch_unwind(|| {
            while_reporting(planned, |_| -> () { panic!("a run panicked") })
        });
        assert!(result.is_err());
    }
}
