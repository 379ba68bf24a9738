//! Water a gel sheet gives off through each face as its layers de-swell (thesis eq. 1.27:
//! a layer at SP fraction r holds J(r) = λ_A λ_⊥² times its reference volume), and the
//! rate at which that water enters a film the face lies on.
//!
//! Light bleaches a thin layer at the lit face (DESIGN.md §4.1), so the water leaves
//! through that face: each half of the thickness is counted at the face it is next to
//! (its diffusion path is at most h/2). The layer also thins, by λ_z = λ_⊥ across the
//! sheet (the wires lie in its plane), and the face recedes into room that the water
//! first fills; the body's pieces keep their reference thickness, so what widens the
//! gap between a piece and the solid is the rest, per unit face area
//! W = ∫(λ_⊥(Z) − J(Z)) dZ over that half (> 0: given off; 4/7 of ∫(1 − J) dZ at small
//! strain with γ = 1, about a third at the sp1 gel's full bleach). A sheet lit from below
//! on a floor thus pours its bending layer's water into the squeeze film under it
//! ([`super::squeeze_film`]): of the order of κh²/2 per area (≈ 12 µm at κ = 100 1/m, h =
//! 0.5 mm), far more than the micron film, which is how a wet sheet that bends can rise
//! off the floor at all. (A face that takes water back up draws it through the film at
//! the suction the Reynolds equation gives for that sink.)
//!
//! The water lags the chemistry by τ_sw as the rest shape does
//! ([`super::eigenstrain::RestShapeState::relax_toward`]): it is the same de-swelling.

use super::layers::LayerGrid;
use super::swelling::FreeSwellingStrains;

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

/// Water given off through each face beyond the room its recession makes, at
/// free-swelling equilibrium, m per unit area: W = ∫(λ_⊥(Z) − J(Z)) dZ over the half
/// thickness next to that face, with the free-swelling `strains` per layer on `grid`
/// (constant over each layer; a layer across the mid-plane is split at it, so the
/// integrals are exact for that profile).
///
/// # Panics
/// If there are not one set of strains per layer.
pub fn free_swelling_water(grid: &LayerGrid, strains: &[FreeSwellingStrains]) -> PerFace {
    assert_eq!(
        strains.len(),
        grid.layer_count(),
        "one set of strains per layer"
    );
    let mid = 0.5 * grid.thickness_m();
    let faces = grid.faces_m();
    let mut water = PerFace::default();
    for (k, layer) in strains.iter().enumerate() {
        let loss = layer.across_wires.exp() - (3.0 * layer.volumetric()).exp();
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

    /// Isotropic strain ε in every direction.
    fn isotropic(eps: f64) -> FreeSwellingStrains {
        FreeSwellingStrains {
            along_wires: eps,
            across_wires: eps,
        }
    }

    /// A contracted layer at the bottom face gives its water to the bottom face only;
    /// a uniform contraction splits evenly; a layer straddling the mid-plane is split.
    #[test]
    fn water_goes_to_the_nearer_face() {
        let h = 1e-3;
        let grid = LayerGrid::uniform(h, 10);
        let eps = -0.05_f64;
        // Given off, less the recession: e^ε − e^{3ε} per unit of layer thickness.
        let loss = eps.exp() - (3.0 * eps).exp();
        let bottom_layer: Vec<_> = (0..10)
            .map(|k| isotropic(if k == 9 { eps } else { 0.0 }))
            .collect();
        let w = free_swelling_water(&grid, &bottom_layer);
        // Exact for a piecewise-constant profile: rounding only.
        assert!((w.bottom - loss * 0.1 * h).abs() < 1e-18, "{w:?}");
        assert_eq!(w.top, 0.0);
        let w = free_swelling_water(&grid, &[isotropic(eps); 10]);
        assert!((w.top - w.bottom).abs() < 1e-18 && (w.top - 0.5 * loss * h).abs() < 1e-18);
        let odd = LayerGrid::uniform(h, 3);
        let w = free_swelling_water(&odd, &[isotropic(0.0), isotropic(eps), isotropic(0.0)]);
        assert!((w.top - w.bottom).abs() < 1e-18 && (w.top - loss * h / 6.0).abs() < 1e-18);
    }

    /// At small strain the recession takes ε_⊥/(3 ε_v) of what the layer gives off: with
    /// the γ = 1 split (ε_A = 3/7, ε_⊥ = 9/7 of ε_v) 3/7, leaving 4/7 for the film.
    #[test]
    fn recession_takes_its_share() {
        let grid = LayerGrid::uniform(1e-3, 1);
        let eps_v = -1e-6;
        let strains = FreeSwellingStrains {
            along_wires: 3.0 / 7.0 * eps_v,
            across_wires: 9.0 / 7.0 * eps_v,
        };
        let w = free_swelling_water(&grid, &[strains]);
        let given_off = -3.0 * eps_v * 1e-3;
        // Second-order terms: O(ε) ≈ 1e-6 relative.
        assert!(
            ((w.top + w.bottom) / given_off - 4.0 / 7.0).abs() < 1e-5,
            "{w:?}"
        );
    }

    /// Swelling back (ε > 0) takes water up: W < 0.
    #[test]
    fn swelling_takes_water_up() {
        let grid = LayerGrid::uniform(1e-3, 4);
        let w = free_swelling_water(&grid, &[isotropic(0.01); 4]);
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
