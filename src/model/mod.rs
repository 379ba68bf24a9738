//! Pure physics of the reduced hydrogel model: no I/O, no clocks, SI units throughout.
//!
//! One file per physical stage, called by the stepper in `sim` in a fixed order:
//! light → photochemistry → swelling → eigenstrain → elastic + magnetic + fluid → integrator.
pub mod anisotropy;
pub mod body;
pub mod collision;
pub mod constants;
pub mod contact;
pub mod eigenstrain;
pub mod elastic;
pub mod expelled_water;
pub mod field;
pub mod fluid;
pub mod integrator;
pub mod layers;
pub mod light;
pub mod material;
pub mod photochem;
pub mod so3;
pub mod squeeze_film;
pub mod swelling;
pub mod tree_solver;
