//! Child processes of the tests: waiting for one with a time limit.

use std::process::{Child, ExitStatus};
use std::time::{Duration, Instant};

/// Wait for `child` to exit; kill it and panic, naming `what`, after `limit`.
pub fn finish(mut child: Child, what: &str, limit: Duration) -> ExitStatus {
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            panic!("{what} did not finish within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}
