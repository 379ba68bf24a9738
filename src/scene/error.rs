//! Errors of loading a scene: unreadable file, YAML/schema mismatch, or invalid values.

use std::fmt;
use std::path::{Path, PathBuf};

use thiserror::Error;

/// Why a scene could not be loaded. Display is one line that names the key path.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The scene file could not be read.
    #[error("cannot read scene file {}: {source}", path.display())]
    Io {
        /// The file that was asked for.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The text is not YAML or does not fit the schema: unknown or missing key, wrong type,
    /// unknown `kind`. The message is serde's (with key path, line and column).
    #[error("{}{message}{}", in_file(.file), hint_suffix(.hint))]
    Syntax {
        /// The scene file, when loaded from one.
        file: Option<PathBuf>,
        /// serde's message, including its position.
        message: String,
        /// 1-based line of the error, when known.
        line: Option<usize>,
        /// 1-based column of the error, when known.
        column: Option<usize>,
        /// A suggestion, e.g. the key with the expected unit.
        hint: Option<String>,
    },
    /// A `--set KEY=VALUE` change could not be applied to the scene's YAML (its message
    /// names the change and why).
    #[error("{}{message}", in_file(.file))]
    Override {
        /// The scene file, when loaded from one.
        file: Option<PathBuf>,
        /// What failed.
        message: String,
    },
    /// The scene parses but values are out of range or inconsistent; every problem found is
    /// listed, not just the first.
    #[error("{}{}", in_file(.file), ViolationList(.violations))]
    Invalid {
        /// The scene file, when loaded from one.
        file: Option<PathBuf>,
        /// All problems, in document order.
        violations: Vec<Violation>,
    },
}

impl SceneError {
    /// The problems of an [`SceneError::Invalid`] error (empty for other kinds).
    pub fn violations(&self) -> &[Violation] {
        match self {
            SceneError::Invalid { violations, .. } => violations,
            _ => &[],
        }
    }

    /// Attach the file the scene text came from.
    pub(crate) fn in_file(mut self, path: &Path) -> Self {
        match &mut self {
            SceneError::Syntax { file, .. }
            | SceneError::Override { file, .. }
            | SceneError::Invalid { file, .. } => {
                *file = Some(path.to_path_buf());
            }
            SceneError::Io { .. } => {}
        }
        self
    }

    /// A schema error of the scene as `overrides` changed it, found in its YAML written
    /// out again: says so, without the position in that text (which is not the file's).
    pub(crate) fn changed_by(mut self, overrides: &[super::Override]) -> Self {
        if let SceneError::Syntax {
            message,
            line,
            column,
            ..
        } = &mut self
        {
            if let Some(at) = message.rfind(" at line ") {
                message.truncate(at);
            }
            (*line, *column) = (None, None);
            message.push_str(&format!(
                ", in the scene as changed by {}",
                super::overrides::listed(overrides)
            ));
        }
        self
    }

    /// Wrap a serde/YAML error, keeping its position and adding a hint where one helps.
    pub(crate) fn syntax(err: &serde_norway::Error) -> Self {
        let message = err.to_string();
        let location = err.location();
        SceneError::Syntax {
            file: None,
            hint: super::hints::hint(&message),
            message,
            line: location.as_ref().map(|l| l.line()),
            column: location.as_ref().map(|l| l.column()),
        }
    }
}

/// One invalid value: which key, what it was, and what is allowed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Violation {
    /// Key path in the scene, e.g. `robot.length_m` or `lights[1].direction`.
    pub key: String,
    /// The offending value as written (after YAML parsing), if a single value is at fault.
    pub value: Option<String>,
    /// What is wrong or allowed, with the unit, e.g. `must be in (0, 1] m`.
    pub problem: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.value {
            Some(value) => write!(f, "{} = {}: {}", self.key, value, self.problem),
            None => write!(f, "{}: {}", self.key, self.problem),
        }
    }
}

struct ViolationList<'a>(&'a [Violation]);

impl fmt::Display for ViolationList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            [one] => write!(f, "{one}"),
            many => {
                write!(f, "{} problems: ", many.len())?;
                for (i, v) in many.iter().enumerate() {
                    if i > 0 {
                        f.write_str("; ")?;
                    }
                    write!(f, "{v}")?;
                }
                Ok(())
            }
        }
    }
}

fn in_file(file: &Option<PathBuf>) -> String {
    file.as_ref()
        .map(|p| format!("{}: ", p.display()))
        .unwrap_or_default()
}

fn hint_suffix(hint: &Option<String>) -> String {
    hint.as_ref().map(|h| format!(" ({h})")).unwrap_or_default()
}
