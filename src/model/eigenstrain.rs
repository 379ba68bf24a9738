//! Placeholder types shared with the chemistry branch (replaced on merge).

/// Stress-free shape of one segment after swelling relaxation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestShapeState {
    /// Rest curvature κ₀, 1/m; > 0 curls toward the top face.
    pub curvature_per_m: f64,
    /// Rest axial strain ε̄₀ (log strain of the mid-plane).
    pub axial_strain: f64,
    /// Bending stiffness relative to the dark reference section.
    pub bending_stiffness_factor: f64,
    /// Axial stiffness relative to the dark reference section.
    pub axial_stiffness_factor: f64,
}

impl RestShapeState {
    /// The dark, flat reference state.
    pub fn flat() -> Self {
        RestShapeState {
            curvature_per_m: 0.0,
            axial_strain: 0.0,
            bending_stiffness_factor: 1.0,
            axial_stiffness_factor: 1.0,
        }
    }
}
