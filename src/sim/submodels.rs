//! Which sub-models a scene runs, and why (DESIGN §5: model only what a scene needs).

use crate::scene::{MediumSpec, Scene, Switch};
use serde::Serialize;
use std::fmt;

/// One sub-model's decision.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Decision {
    /// Sub-model name.
    pub name: &'static str,
    /// Whether it runs.
    pub active: bool,
    /// Why, in words.
    pub reason: String,
}

/// The decisions for a scene.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SubModels {
    /// Photochemistry columns (eq. 2.1, 2.5).
    pub photochemistry: Decision,
    /// Swelling and rest-shape relaxation (eq. 1.27, τ_sw).
    pub swelling: Decision,
    /// Magnetic torques (eq. 4.4).
    pub magnetics: Decision,
    /// Gravity.
    pub gravity: Decision,
    /// Contact with the floor and obstacles (rapier detection, implicit response).
    pub contact: Decision,
    /// Contact between non-neighbouring pieces of the body.
    pub self_contact: Decision,
    /// Fluid drag, added mass and buoyancy (DESIGN §4.6).
    pub fluid: Decision,
}

/// How a simulation's drive (light, field) changes over the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drive {
    /// Only as the scene file schedules it.
    Scripted,
    /// Also by commands at run time (ROS 2, IPC): anything the scene could switch on is
    /// modelled from the start.
    Commanded,
}

/// A contradictory choice of sub-models.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Conflict(pub String);

impl fmt::Display for Conflict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Conflict {}

fn decide(
    name: &'static str,
    switch: Switch,
    needed: bool,
    why_needed: String,
    why_not: &str,
) -> Decision {
    match switch {
        Switch::On => Decision {
            name,
            active: true,
            reason: "forced on by models.".to_string() + name,
        },
        Switch::Off => Decision {
            name,
            active: false,
            reason: "forced off by models.".to_string() + name,
        },
        Switch::Auto if needed => Decision {
            name,
            active: true,
            reason: why_needed,
        },
        Switch::Auto => Decision {
            name,
            active: false,
            reason: why_not.into(),
        },
    }
}

impl SubModels {
    /// Decide for `scene` run as it is written.
    pub fn choose(scene: &Scene) -> Result<Self, Conflict> {
        Self::choose_for(scene, Drive::Scripted)
    }

    /// Decide for `scene` driven as `drive` says.
    pub fn choose_for(scene: &Scene, drive: Drive) -> Result<Self, Conflict> {
        let commanded = drive == Drive::Commanded;
        let lit = scene
            .lights
            .iter()
            .filter(|l| commanded || l.intensity_w_per_m2() > 0.0)
            .count();
        let photochemistry = decide(
            "photochemistry",
            scene.models.photochemistry,
            lit > 0,
            if commanded {
                format!("{lit} light source(s) that commands may switch on")
            } else {
                format!("{lit} light source(s) with non-zero intensity")
            },
            if commanded {
                "the scene names no light source for commands to set"
            } else {
                "no light source with non-zero intensity"
            },
        );
        let swelling = decide(
            "swelling",
            scene.models.swelling,
            photochemistry.active,
            "photochemistry runs, so the rest shape follows it".into(),
            "no photochemistry: the rest shape stays flat",
        );
        if swelling.active && !photochemistry.active {
            return Err(Conflict(
                "models.swelling = on needs the photochemistry it follows: set \
                 models.photochemistry to on or auto with a light source"
                    .into(),
            ));
        }
        let field_off = super::build::field_program(&scene.field).is_off();
        let magnetics = decide(
            "magnetics",
            scene.models.magnetics,
            commanded || !field_off,
            if commanded {
                "field commands may arrive".into()
            } else {
                "a non-zero magnetic field program is set".into()
            },
            "the field is off or identically zero",
        );
        let g = scene.environment.gravity_m_per_s2;
        let gravity = decide(
            "gravity",
            scene.models.gravity,
            g.iter().any(|c| *c != 0.0),
            format!("gravity {:?} m/s²", g),
            "environment.gravity_m_per_s2 is zero",
        );
        let env = &scene.environment;
        let contact = decide(
            "contact",
            scene.models.contact,
            env.has_solids(),
            format!(
                "{} and {} obstacle(s)",
                if env.floor.is_some() {
                    "a floor"
                } else {
                    "no floor"
                },
                env.obstacles.len()
            ),
            "no floor or obstacle in environment",
        );
        let self_contact = decide(
            "self_contact",
            scene.models.self_contact,
            photochemistry.active,
            "light can curl the body onto itself".into(),
            "no light: the body cannot curl onto itself",
        );
        let medium = scene.environment.medium.resolve();
        let fluid = decide(
            "fluid",
            scene.models.fluid,
            medium.is_some(),
            medium.map_or_else(String::new, |m| {
                format!(
                    "environment.medium is {}: drag, added mass, buoyancy",
                    m.name
                )
            }),
            "environment.medium is none (dry)",
        );
        if fluid.active && scene.environment.medium == MediumSpec::None {
            return Err(Conflict(
                "models.fluid = on needs a fluid: set environment.medium.kind to water or \
                 custom"
                    .into(),
            ));
        }
        Ok(SubModels {
            photochemistry,
            swelling,
            magnetics,
            gravity,
            contact,
            self_contact,
            fluid,
        })
    }

    /// Whether any collision detection runs.
    pub fn detects_collisions(&self) -> bool {
        self.contact.active || self.self_contact.active
    }

    /// All decisions in a fixed order.
    pub fn all(&self) -> [&Decision; 7] {
        [
            &self.photochemistry,
            &self.swelling,
            &self.magnetics,
            &self.gravity,
            &self.contact,
            &self.self_contact,
            &self.fluid,
        ]
    }
}

impl fmt::Display for SubModels {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for d in self.all() {
            let state = if d.active { "on " } else { "off" };
            writeln!(f, "  {:<15} {state}  {}", d.name, d.reason)?;
        }
        Ok(())
    }
}
