//! Scene files: the YAML schema, parsing and validation (DESIGN.md §2, §3, §5).
//!
//! A pure data layer: [`Scene::from_yaml_str`] and [`Scene::load`] parse *and* validate,
//! so every `Scene` they return is in range, with unit directions, intensities in W/m² and
//! orthonormal rotation bases. SI units throughout; every key names its unit.
//! (The types also implement `Deserialize` so they can be serialised back; deserialising
//! them directly skips validation — load scenes through `Scene` instead.)

mod command;
mod error;
mod field;
mod fluid;
mod hints;
mod initial;
mod light;
mod material;
mod overrides;
mod robot;
mod solver;
mod source;
mod surroundings;
mod tagged;
mod validate;

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use command::Command;
pub use error::{SceneError, Violation};
pub use field::{
    Constant, FieldSpec, Oscillating, Plane, PlaneAsGiven, Program, ProgramStep, Rotating, Sense,
};
pub use fluid::{BubbleSpec, CustomMedium, M3_PER_MICROLITRE, MediumSpec};
pub use initial::Initial;
pub use light::{Light, MAX_LIGHT_SOURCES, Spot, W_PER_M2_PER_MW_PER_CM2};
pub use material::MaterialSpec;
pub use overrides::{Override, listed};
pub use robot::{Clamp, Magnetization, Robot, Strip, Walker};
pub use solver::{Integrator, Solver};
pub use source::SceneSource;
pub use surroundings::{BoxObstacle, Floor};

use crate::model::constants::STANDARD_GRAVITY_M_PER_S2;
use crate::model::material::Material;
use validate::{Checker, Range};

/// Simulated duration, s.
const DURATION_S: Range = Range::open_closed(0.0, 1e6, "s");
/// Largest |g|, m/s².
const MAX_GRAVITY_M_PER_S2: f64 = 100.0;

/// A whole scene: robot, gel, lights, field, environment, solver and sub-model switches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Non-empty name.
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Simulated time, s, (0, 1e6].
    pub duration_s: f64,
    /// The body.
    pub robot: Robot,
    /// The gel.
    pub material: MaterialSpec,
    /// Light sources; default none.
    #[serde(default)]
    pub lights: Vec<Light>,
    /// Applied magnetic field; default off.
    #[serde(default)]
    pub field: FieldSpec,
    /// Surroundings; default standard gravity, no fluid.
    #[serde(default)]
    pub environment: Environment,
    /// Start state; default flat and dark.
    #[serde(default)]
    pub initial: Initial,
    /// Numerical settings; defaults in [`Solver::default`].
    #[serde(default)]
    pub solver: Solver,
    /// Sub-model switches; default all auto.
    #[serde(default)]
    pub models: Models,
}

/// The surroundings of the robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Environment {
    /// Gravitational acceleration, m/s², |g| <= 100; default (0, 0, −9.80665).
    pub gravity_m_per_s2: [f64; 3],
    /// A floor under the robot; default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor: Option<Floor>,
    /// Box obstacles; default none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<BoxObstacle>,
    /// Surrounding fluid; default none (dry).
    pub medium: MediumSpec,
    /// A bubble on the robot (needs a medium); default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bubble: Option<BubbleSpec>,
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            gravity_m_per_s2: [0.0, 0.0, -STANDARD_GRAVITY_M_PER_S2],
            floor: None,
            obstacles: Vec::new(),
            medium: MediumSpec::None,
            bubble: None,
        }
    }
}

impl Environment {
    /// Whether anything solid surrounds the robot (a floor or an obstacle).
    pub fn has_solids(&self) -> bool {
        self.floor.is_some() || !self.obstacles.is_empty()
    }
}

/// Per-sub-model choice (DESIGN.md §5): `auto` lets the engine infer from the scene.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Models {
    /// Light absorption and spiropyran photoisomerisation.
    pub photochemistry: Switch,
    /// Swelling kinetics.
    pub swelling: Switch,
    /// Magnetic torques on the nanowires.
    pub magnetics: Switch,
    /// Weight of the body.
    pub gravity: Switch,
    /// Contact with the floor and obstacles.
    pub contact: Switch,
    /// Contact between non-neighbouring pieces of the body (curling).
    pub self_contact: Switch,
    /// Drag, added mass and buoyancy of the surrounding fluid.
    pub fluid: Switch,
}

/// Whether a sub-model runs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Switch {
    /// The engine decides from the scene (e.g. no lights → no photochemistry).
    #[default]
    Auto,
    /// Always run.
    On,
    /// Never run.
    Off,
}

impl Scene {
    /// Parse and validate a scene from YAML text.
    ///
    /// ```
    /// use gelsim::scene::Scene;
    /// let text = "name: demo\nduration_s: 10\nmaterial: {preset: sp1}\n\
    ///             robot: {kind: strip, length_m: 0.03, width_m: 0.005, \
    ///                     thickness_m: 0.0005, segments: 0}\n";
    /// let err = Scene::from_yaml_str(text).unwrap_err();
    /// assert_eq!(err.to_string(), "robot.segments = 0: must be an integer in [1, 2000]");
    /// let ok = Scene::from_yaml_str(&text.replace("segments: 0", "segments: 20")).unwrap();
    /// assert_eq!(ok.material().name, "sp1");
    /// ```
    pub fn from_yaml_str(text: &str) -> Result<Scene, SceneError> {
        Scene::from_yaml_str_with(text, &[])
    }

    /// [`Scene::from_yaml_str`] with `overrides` applied to the YAML first, in order
    /// (`--set`); the result is validated as a whole.
    ///
    /// ```
    /// use gelsim::scene::{Override, Scene};
    /// let text = "name: demo\nduration_s: 10\nmaterial: {preset: sp1}\n\
    ///             robot: {kind: strip, length_m: 0.03, width_m: 0.005, \
    ///                     thickness_m: 0.0005, segments: 20}\n";
    /// let finer: Override = "robot.segments=40".parse().unwrap();
    /// assert_eq!(Scene::from_yaml_str_with(text, &[finer]).unwrap().robot.piece_count(), 40);
    /// let none: Override = "robot.segments=0".parse().unwrap();
    /// let err = Scene::from_yaml_str_with(text, &[none]).unwrap_err();
    /// assert_eq!(err.to_string(), "robot.segments = 0: must be an integer in [1, 2000]");
    /// ```
    pub fn from_yaml_str_with(text: &str, overrides: &[Override]) -> Result<Scene, SceneError> {
        let mut scene: Scene = if overrides.is_empty() {
            serde_norway::from_str(text).map_err(|e| SceneError::syntax(&e))?
        } else {
            let mut document: serde_norway::Value =
                serde_norway::from_str(text).map_err(|e| SceneError::syntax(&e))?;
            for change in overrides {
                change
                    .apply(&mut document)
                    .map_err(|message| SceneError::Override {
                        file: None,
                        message,
                    })?;
            }
            serde_norway::from_value(document.clone())
                .map_err(|_| Scene::schema_error(text, &document, overrides))?
        };
        scene.validate()?;
        Ok(scene)
    }

    /// Why the scene `text` as `overrides` changed it into `document` does not fit the
    /// schema: the file's own error (with its position) when the file alone does not fit
    /// either, else the changed scene's, with its key path, saying it is the changed one.
    fn schema_error(
        text: &str,
        document: &serde_norway::Value,
        overrides: &[Override],
    ) -> SceneError {
        if let Err(e) = serde_norway::from_str::<Scene>(text) {
            return SceneError::syntax(&e);
        }
        // Deserialised from text, the error carries the key path (from a value it has none).
        let changed = serde_norway::to_string(document).unwrap_or_default();
        match serde_norway::from_str::<Scene>(&changed) {
            Err(e) => SceneError::syntax(&e).changed_by(overrides),
            Ok(_) => SceneError::Override {
                file: None,
                message: format!(
                    "the scene as changed by {} does not fit the schema",
                    overrides::listed(overrides)
                ),
            },
        }
    }

    /// Read, parse and validate a scene file; errors name the path.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        Scene::load_with(path, &[])
    }

    /// [`Scene::load`] with `overrides` applied as [`Scene::from_yaml_str_with`] does
    /// (see also [`SceneSource`]).
    pub fn load_with(path: &Path, overrides: &[Override]) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Scene::from_yaml_str_with(&text, overrides).map_err(|e| e.in_file(path))
    }

    /// The scene as YAML (normalised: W/m², unit vectors, defaults written out).
    pub fn to_yaml(&self) -> String {
        serde_norway::to_string(self).expect("a scene always serialises to YAML")
    }

    /// The gel: the preset with the scene's overrides applied.
    pub fn material(&self) -> Material {
        self.material.resolve()
    }

    /// Check every value, normalise vectors and units, and report all problems at once.
    fn validate(&mut self) -> Result<(), SceneError> {
        let mut c = Checker::default();
        if self.name.trim().is_empty() {
            c.fail(
                "name",
                Some(format!("{:?}", self.name)),
                "must be a non-empty name",
            );
        }
        c.range("duration_s", self.duration_s, DURATION_S);
        let thickness_ok = c.within("robot", |c| self.robot.check(c));
        c.within("material", |c| self.material.check(c));
        light::check_all(&mut self.lights, &mut c);
        c.within("field", |c| self.field.check(c));
        c.within("environment", |c| {
            let g = &self.environment.gravity_m_per_s2;
            c.magnitude("gravity_m_per_s2", g, MAX_GRAVITY_M_PER_S2, "m/s²");
            if let Some(floor) = &self.environment.floor {
                c.within("floor", |c| floor.check(c));
            }
            for (i, obstacle) in self.environment.obstacles.iter().enumerate() {
                c.within(format!("obstacles[{i}]"), |c| obstacle.check(c));
            }
            let medium = &self.environment.medium;
            c.within("medium", |c| medium.check(c));
            if let Some(bubble) = &self.environment.bubble {
                let pieces = Some(self.robot.piece_count()).filter(|n| *n > 0);
                let wet = *medium != MediumSpec::None;
                c.within("bubble", |c| bubble.check(c, pieces, wet));
            }
        });
        let chemistry_dt =
            Some(self.solver.chemistry_dt_s).filter(|dt| dt.is_finite() && *dt > 0.0);
        c.within("initial", |c| self.initial.check(c, chemistry_dt));
        let thickness_m = thickness_ok.then(|| self.robot.thickness_m());
        c.within("solver", |c| self.solver.check(c, thickness_m));
        let violations = c.finish();
        if violations.is_empty() {
            Ok(())
        } else {
            Err(SceneError::Invalid {
                file: None,
                violations,
            })
        }
    }
}
