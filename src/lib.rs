//! gelsim: a reduced-order magneto-photo-elastic simulator for soft hydrogel robots.
//!
//! Layering (DESIGN.md §2): `scene` (YAML) → [`model`] (pure physics, no I/O) →
//! `sim` (stepper, sub-model choice, observations) → adapters (`ros`, `ipc`, `record`, `cli`).
pub mod cli;
pub mod ipc;
pub mod model;
pub mod record;
pub mod ros;
pub mod scene;
pub mod sim;
