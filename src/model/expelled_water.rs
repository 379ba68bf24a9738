//! Water a gel sheet gives off through each face as its layers de-swell (thesis eq. 1.27:
//! a layer at SP fraction r holds J(r) = λ_A λ_⊥² times its reference volume), and the
//! rate at which that water enters a film the face lies on.
//!
//! Light bleaches a thin layer at the lit face (DESIGN.md §4.1), so the water leaves
//! through that face: each half of the thickness is counted at the face it is next to
//! (its diffusion path is at most h/2). Per unit face area the half next to a face holds
//! W = ∫(1 − J(Z)) dZ of water less than in the dark reference (> 0: given off). A sheet
//! lit from below on a floor thus pours its bending layer's water into the squeeze film
//! under it ([`super::squeeze_film`]): of the order of κh²/2 per area (≈ 12 µm at κ = 100
//! 1/m, h = 0.5 mm), far more than the micron film, which is how a wet sheet that bends
//! can rise off the floor at all.
//!
//! The water lags the chemistry by τ_sw as the rest shape does
//! ([`super::eigenstrain::RestShapeState::relax_toward`]): it is the same de-swelling.

use super::layers::LayerGrid;

/// A quantity per face of a sheet: water per unit face area, m (m³/m²), or its rate,
/// m/s, as the name of the holder says.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PerFace {
    /// At the top face (depth 0).
    pub top: f64,
    /// At the bottom face (depth h).
    pub bottom: f64,
}

impl PerFace {
    /// Relax each face toward `target` keeping the fraction `keep` = e^{−dt/τ_sw} of the
    /// difference, as [`super::eigenstrain::lag_toward`] does for the rest shape.
    pub fn relax_toward(&mut self, target: &PerFace, keep: f64) {
        super::eigenstrain::lag_toward(&mut self.top, target.top, keep);
        super::eigenstrain::lag_toward(&mut self.bottom, target.bottom, keep);
    }

    /// (self − earlier)/dt_s: the mean rate over an interval of `dt_s` s.
    pub fn rate_since(&self, earlier: &PerFace, dt_s: f64) -> PerFace {
        PerFace {
            top: (self.top - earlier.top) / dt_s,
            bottom: (self.bottom - earlier.bottom) / dt_s,
        }
    }
}

/// Water given off through each face at free-swelling equilibrium, m per unit area:
/// W = ∫(1 − e^{3 ε_v(Z)}) dZ over the half thickness next to that face, with
/// `volumetric_log_strain` = (ln J)/3 per layer on `grid` (constant over each layer; a
/// layer across the mid-plane is split at it, so the integrals are exact for that
/// profile).
///
/// # Panics
/// If there is not one strain per layer.
pub fn free_swelling_water(grid: &LayerGrid, volumetric_log_strain: &[f64]) -> PerFace {
    assert_eq!(
        volumetric_log_strain.len(),
        grid.layer_count(),
        "one volumetric strain per layer"
    );
    let mid = 0.5 * grid.thickness_m();
    let faces = grid.faces_m();
    let mut water = PerFace::default();
    for (k, eps_v) in volumetric_log_strain.iter().enumerate() {
        let loss = 1.0 - (3.0 * eps_v).exp();
        let (z0, z1) = (faces[k], faces[k + 1]);
        let upper = (z1.min(mid) - z0).max(0.0);
        water.top += loss * upper;
        water.bottom += loss * (z1 - z0 - upper);
    }
    water
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A contracted layer at the bottom face gives its water to the bottom face only;
    /// a uniform contraction splits evenly; a layer straddling the mid-plane is split.
    #[test]
    fn water_goes_to_the_nearer_face() {
        let h = 1e-3;
        let grid = LayerGrid::uniform(h, 10);
        let eps = -0.05_f64;
        let loss = 1.0 - (3.0 * eps).exp();
        let bottom_layer: Vec<f64> = (0..10).map(|k| if k == 9 { eps } else { 0.0 }).collect();
        let w = free_swelling_water(&grid, &bottom_layer);
        // Exact for a piecewise-constant profile: rounding only.
        assert!((w.bottom - loss * 0.1 * h).abs() < 1e-18, "{w:?}");
        assert_eq!(w.top, 0.0);
        let w = free_swelling_water(&grid, &[eps; 10]);
        assert!((w.top - w.bottom).abs() < 1e-18 && (w.top - 0.5 * loss * h).abs() < 1e-18);
        let odd = LayerGrid::uniform(h, 3);
        let w = free_swelling_water(&odd, &[0.0, eps, 0.0]);
        assert!((w.top - w.bottom).abs() < 1e-18 && (w.top - loss * h / 6.0).abs() < 1e-18);
    }

    /// Swelling back (ε_v > 0) takes water up: W < 0.
    #[test]
    fn swelling_takes_water_up() {
        let grid = LayerGrid::uniform(1e-3, 4);
        let w = free_swelling_water(&grid, &[0.01; 4]);
        assert!(w.top < 0.0 && w.bottom < 0.0);
    }

    /// Relaxation keeps the given fraction of the difference; the rate is the mean one.
    #[test]
    fn lag_and_rate() {
        let target = PerFace {
            top: 2e-6,
            bottom: 4e-6,
        };
        let mut w = PerFace::default();
        let before = w;
        w.relax_toward(&target, 0.25);
        assert!((w.top - 1.5e-6).abs() < 1e-21 && (w.bottom - 3e-6).abs() < 1e-21);
        let r = w.rate_since(&before, 0.5);
        assert!((r.top - 3e-6).abs() < 1e-20 && (r.bottom - 6e-6).abs() < 1e-20);
    }
}
