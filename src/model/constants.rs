//! Physical constants (CODATA 2018 exact values), SI units.

/// Boltzmann constant k_B, J/K.
pub const BOLTZMANN_J_PER_K: f64 = 1.380_649e-23;
/// Avogadro constant N_A, 1/mol.
pub const AVOGADRO_PER_MOL: f64 = 6.022_140_76e23;
/// Planck constant h, J·s.
pub const PLANCK_J_S: f64 = 6.626_070_15e-34;
/// Speed of light in vacuum c, m/s.
pub const LIGHT_SPEED_M_PER_S: f64 = 299_792_458.0;
/// Standard gravity g, m/s².
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.806_65;
