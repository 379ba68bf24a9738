//! gelsim: a reduced-order magneto-photo-elastic simulator for soft hydrogel robots.
//!
//! Layering (DESIGN.md §2): `scene` (YAML) → [`model`] (pure physics, no I/O) →
//! `sim` (stepper, sub-model choice, observations) → adapters (`cli`).
pub mod bench;
pub mod cli;
pub mod model;
pub mod record;
pub mod ros;
pub mod scene;
pub mod sim;
