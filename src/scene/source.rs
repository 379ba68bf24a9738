//! Where a scene comes from: its file, and the `--set` changes applied to it.

use std::path::PathBuf;

use super::{Override, Scene, SceneError, listed};

/// A scene file and the changes (`--set KEY=VALUE`, in order) made to it before it is
/// validated.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSource {
    /// The scene file.
    pub path: PathBuf,
    /// The changes, applied in order.
    pub overrides: Vec<Override>,
}

impl SceneSource {
    /// Read, change, parse and validate the scene ([`Scene::load_with`]).
    pub fn load(&self) -> Result<Scene, SceneError> {
        Scene::load_with(&self.path, &self.overrides)
    }

    /// The changes as `KEY=VALUE, KEY=VALUE` (empty when there are none).
    pub fn changes(&self) -> String {
        listed(&self.overrides)
    }

    /// The scene text to keep with a record of a run of `scene` (loaded from here): the
    /// file as written (with its comments) when nothing was changed, otherwise `scene`
    /// normalised ([`Scene::to_yaml`]) under a comment naming the file and the changes.
    pub fn text(&self, scene: &Scene) -> Vec<u8> {
        if self.overrides.is_empty()
            && let Ok(text) = std::fs::read(&self.path)
        {
            return text;
        }
        let mut text = String::new();
        if !self.overrides.is_empty() {
            text.push_str(&format!(
                "# {} changed by {}\n",
                self.path.display(),
                self.changes()
            ));
        }
        text.push_str(&scene.to_yaml());
        text.into_bytes()
    }
}
