//! Child processes of the tests: the gelsim binary, scratch folders, output, and waiting
//! with a time limit.
// Each test binary uses only some of these.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus, Output};
use std::time::{Duration, Instant};

/// The gelsim binary, run in the repository root (shipped scene paths resolve).
pub fn gelsim() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gelsim"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// A scratch folder `<tmp>/gelsim-<suite>-<pid>-<name>`, created.
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gelsim-{suite}-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// stdout, then stderr, of a finished command.
pub fn text(out: &Output) -> String {
    format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Send `signal` (libc::SIGINT, ...) to `child`.
pub fn send(child: &Child, signal: libc::c_int) {
    // SAFETY: kill(2) on our own child's pid; no memory is involved.
    let rc = unsafe { libc::kill(child.id() as libc::pid_t, signal) };
    assert_eq!(rc, 0, "kill: {}", std::io::Error::last_os_error());
}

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

/// Stop `child` with SIGTERM (a clean shutdown: a recording is finished, shared memory
/// released), waiting up to 10 s before SIGKILL; its exit status, if it exited by itself.
pub fn terminate(child: &mut Child) -> Option<ExitStatus> {
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(10) {
        if let Ok(Some(status)) = child.try_wait() {
            return Some(status);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}
