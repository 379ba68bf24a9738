//! A Python virtual environment for tests that use independent Python tools (a DDS peer,
//! MCAP readers, rerun-sdk, ...), made once under the target directory and shared.
//!
//! `python_with(&["cyclonedds==11.0.1"])` returns the venv's interpreter with those
//! requirements installed. The venv is `<target>/py-venv`, where `<target>` is
//! `$CARGO_TARGET_DIR` (relative paths taken from the package root) or `<package>/target`;
//! `GELSIM_PY_VENV` overrides the venv path and `GELSIM_PYTHON` the base interpreter
//! (default `python3`, 3.8 or newer, with the `venv` module).
//!
//! Idempotent and safe across test binaries running at once: everything that changes the
//! venv happens under an exclusive lock on `<venv>.lock` (`File::lock`, released by the OS
//! even if a holder dies), and what has been installed is recorded in
//! `<venv>/gelsim-requirements.txt` (replaced by an atomic rename), so a later call with a
//! longer list installs only the requirements not yet recorded. A venv whose interpreter
//! does not run (a half-made one) is made again. Progress goes to stderr.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// The venv's python with `requirements` (pip requirement strings, pinned:
/// `"cyclonedds==11.0.1"`) installed. Panics, saying why, when that cannot be done.
pub fn python_with(requirements: &[&str]) -> PathBuf {
    let venv = venv_dir();
    let python = venv_python(&venv);
    if python.is_file() && missing(&venv, requirements).is_empty() {
        return python;
    }

    if let Some(parent) = venv.parent() {
        fs::create_dir_all(parent)
            .unwrap_or_else(|e| panic!("cannot create {}: {e}", parent.display()));
    }
    let lock_path = venv.with_extension("lock");
    let lock = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .unwrap_or_else(|e| panic!("cannot open {}: {e}", lock_path.display()));
    let waited = Instant::now();
    lock.lock()
        .unwrap_or_else(|e| panic!("cannot lock {}: {e}", lock_path.display()));
    if waited.elapsed().as_secs_f64() > 1.0 {
        progress(&format!(
            "python_env: waited {:.1} s for another test preparing {}",
            waited.elapsed().as_secs_f64(),
            venv.display()
        ));
    }

    // Under the lock: look again, another process may have done the work.
    if !runs(&python) {
        create_venv(&venv);
    }
    let todo = missing(&venv, requirements);
    if !todo.is_empty() {
        install(&venv, &python, &todo);
    }
    drop(lock);
    python
}

/// A line on the process's stderr, past the test harness's output capture (which only
/// takes `print!`/`eprint!`), so that a slow first install shows what it is doing.
pub fn progress(line: &str) {
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// `<target>/py-venv`, or `$GELSIM_PY_VENV`.
pub fn venv_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("GELSIM_PY_VENV") {
        return PathBuf::from(dir);
    }
    target_dir().join("py-venv")
}

/// `$CARGO_TARGET_DIR` (relative to the package root when relative), else `<package>/target`.
pub fn target_dir() -> PathBuf {
    let package = Path::new(env!("CARGO_MANIFEST_DIR"));
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) if !dir.is_empty() => package.join(dir),
        _ => package.join("target"),
    }
}

fn venv_python(venv: &Path) -> PathBuf {
    if cfg!(windows) {
        venv.join("Scripts").join("python.exe")
    } else {
        venv.join("bin").join("python")
    }
}

fn runs(python: &Path) -> bool {
    python.is_file()
        && Command::new(python)
            .args(["-c", "import sys; sys.exit(sys.prefix == sys.base_prefix)"])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
}

fn create_venv(venv: &Path) {
    let base = std::env::var("GELSIM_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let started = Instant::now();
    progress(&format!(
        "python_env: creating {} with {base}",
        venv.display()
    ));
    if venv.exists() {
        fs::remove_dir_all(venv)
            .unwrap_or_else(|e| panic!("cannot remove the broken {}: {e}", venv.display()));
    }
    // Made beside the final path, then renamed: a crash leaves no half-made venv at it.
    let partial = venv.with_extension(format!("partial-{}", std::process::id()));
    let _ = fs::remove_dir_all(&partial);
    let status = Command::new(&base)
        .args(["-c", "import sys; sys.exit(sys.version_info < (3, 8))"])
        .status()
        .unwrap_or_else(|e| panic!("python_env: cannot run `{base}` ({e}); install Python 3"));
    assert!(status.success(), "python_env: `{base}` is older than 3.8");
    let status = Command::new(&base)
        .arg("-m")
        .arg("venv")
        .arg(&partial)
        .stdout(std::io::stderr())
        .status()
        .unwrap_or_else(|e| panic!("cannot run {base} -m venv: {e}"));
    assert!(
        status.success(),
        "python_env: `{base} -m venv` failed (on Debian: apt-get install python3-venv)"
    );
    fs::rename(&partial, venv).unwrap_or_else(|e| {
        panic!(
            "cannot rename {} to {}: {e}",
            partial.display(),
            venv.display()
        )
    });
    // The rename moved the scripts' shebangs out of date; `python -m pip` needs none.
    progress(&format!(
        "python_env: venv ready in {:.1} s",
        started.elapsed().as_secs_f64()
    ));
}

fn install(venv: &Path, python: &Path, todo: &[String]) {
    let started = Instant::now();
    progress(&format!(
        "python_env: pip install {} into {} (this can take a minute)",
        todo.join(" "),
        venv.display()
    ));
    let status = Command::new(python)
        .args([
            "-m",
            "pip",
            "install",
            "--disable-pip-version-check",
            "--no-input",
            "--progress-bar",
            "off",
        ])
        .args(todo)
        .env("PIP_REQUIRE_VIRTUALENV", "1")
        .stdin(Stdio::null())
        .stdout(std::io::stderr())
        .status()
        .unwrap_or_else(|e| panic!("cannot run pip: {e}"));
    assert!(
        status.success(),
        "python_env: pip install {} failed (see above)",
        todo.join(" ")
    );
    let mut recorded = recorded(venv);
    for requirement in todo {
        recorded.insert(project_name(requirement), requirement.clone());
    }
    write_recorded(venv, &recorded);
    progress(&format!(
        "python_env: installed {} in {:.1} s",
        todo.join(" "),
        started.elapsed().as_secs_f64()
    ));
}

/// The requirements not yet recorded as installed (exact strings, so a new pin of an
/// installed package counts as missing and pip changes it).
fn missing(venv: &Path, requirements: &[&str]) -> Vec<String> {
    let recorded = recorded(venv);
    let mut todo: Vec<String> = Vec::new();
    for requirement in requirements {
        let requirement = requirement.trim().to_string();
        if recorded.get(&project_name(&requirement)) != Some(&requirement)
            && !todo.contains(&requirement)
        {
            todo.push(requirement);
        }
    }
    todo
}

fn record_path(venv: &Path) -> PathBuf {
    venv.join("gelsim-requirements.txt")
}

/// Recorded requirements by normalised project name.
fn recorded(venv: &Path) -> BTreeMap<String, String> {
    fs::read_to_string(record_path(venv))
        .unwrap_or_default()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(|l| (project_name(l), l.to_string()))
        .collect()
}

fn write_recorded(venv: &Path, recorded: &BTreeMap<String, String>) {
    let path = record_path(venv);
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    let mut file = File::create(&tmp).unwrap_or_else(|e| panic!("{}: {e}", tmp.display()));
    for requirement in recorded.values() {
        writeln!(file, "{requirement}").unwrap_or_else(|e| panic!("{}: {e}", tmp.display()));
    }
    drop(file);
    fs::rename(&tmp, &path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// PEP 503 name of a requirement: `Foo_Bar[extra]>=1` → `foo-bar`.
fn project_name(requirement: &str) -> String {
    let end = requirement
        .find(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.')))
        .unwrap_or(requirement.len());
    let mut name = String::new();
    for c in requirement[..end].chars() {
        let c = if matches!(c, '_' | '.') { '-' } else { c };
        if !(c == '-' && name.ends_with('-')) {
            name.push(c.to_ascii_lowercase());
        }
    }
    name
}

#[cfg(test)]
mod tests {
    use super::project_name;

    #[test]
    fn project_names_are_normalised() {
        assert_eq!(project_name("cyclonedds==11.0.1"), "cyclonedds");
        assert_eq!(project_name("mcap_ros2-support>=0.5"), "mcap-ros2-support");
        assert_eq!(project_name("Rerun.SDK[notebook]"), "rerun-sdk");
    }
}
