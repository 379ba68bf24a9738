//! gelsim: a reduced-order magneto-photo-elastic simulator for soft hydrogel robots.
//!
//! Layering (DESIGN.md §2): `scene` (YAML) → [`model`] (pure physics, no I/O) →
//! `sim` (stepper, sub-model choice, observations) → planning ([`plan`]), the
//! work–precision harness ([`bench`]) and adapters (`cli`, `ros`, `ipc`, `record`, `view`).
pub mod bench;
pub mod cli;
pub mod ipc;
pub mod model;
pub mod plan;
pub mod record;
pub mod ros;
pub mod scene;
pub mod sim;
pub mod view;
