//! Output files that are opened before a run and written once it has started (a trace or
//! a sweep's CSV as it goes) or after it: an unwritable path fails before anything runs,
//! and a run that fails before writing leaves the path as it was.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// An output file, open for writing once the run is done.
pub struct LateFile {
    path: PathBuf,
    file: File,
    /// Whether opening it made the file (then it goes again unless written).
    created: bool,
    written: bool,
}

impl LateFile {
    /// Open `path` for writing without touching what it holds; an error names the path.
    pub fn open(path: &Path) -> Result<Self, String> {
        let cannot = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
        // A new file is made only when none is there, so a file that was there (or
        // appears meanwhile) is never taken for ours and removed.
        let (file, created) = match OpenOptions::new().write(true).create_new(true).open(path) {
            Ok(file) => (file, true),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => (
                OpenOptions::new().write(true).open(path).map_err(cannot)?,
                false,
            ),
            Err(e) => return Err(cannot(e)),
        };
        Ok(LateFile {
            path: path.to_path_buf(),
            file,
            created,
            written: false,
        })
    }

    /// The file, emptied if it is a regular file (a pipe, a terminal or `/dev/stdout`
    /// cannot be truncated and needs not be), to be written from the start.
    pub fn into_emptied(mut self) -> Result<File, String> {
        let failed = |e: std::io::Error| format!("cannot write {}: {e}", self.path.display());
        if self.file.metadata().map_err(failed)?.is_file() {
            self.file.set_len(0).map_err(failed)?;
        }
        self.written = true;
        self.file.try_clone().map_err(failed)
    }

    /// Replace the file's contents with `bytes`.
    pub fn write(self, bytes: &[u8]) -> Result<(), String> {
        let path = self.path.clone();
        let mut file = self.into_emptied()?;
        file.write_all(bytes)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
}

impl Drop for LateFile {
    /// A file opened for a run that never wrote it goes again, so a failed run leaves
    /// no empty output behind.
    fn drop(&mut self) {
        if self.created && !self.written {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_late_file_keeps_old_contents_until_written_and_leaves_nothing_when_abandoned() {
        let dir = std::env::temp_dir().join(format!("gelsim-late-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let old = dir.join("old.json");
        std::fs::write(&old, "previous run").unwrap();
        drop(LateFile::open(&old).unwrap());
        assert_eq!(std::fs::read_to_string(&old).unwrap(), "previous run");
        LateFile::open(&old).unwrap().write(b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&old).unwrap(), "new");
        let fresh = dir.join("fresh.json");
        drop(LateFile::open(&fresh).unwrap());
        assert!(!fresh.exists());
        let err = LateFile::open(&dir.join("missing/x.json")).err().unwrap();
        assert!(err.starts_with("cannot write "), "{err}");
        // Not a regular file: written without truncating (which a device refuses).
        LateFile::open(Path::new("/dev/null"))
            .unwrap()
            .write(b"{}")
            .unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
