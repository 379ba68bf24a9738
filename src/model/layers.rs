//! Through-thickness layer grid of a sheet, shared by the photochemistry column and the
//! eigenstrain integrals.
//!
//! Depth Z is measured from the TOP face (Z = 0) to the bottom face (Z = h), metres.

/// Layers of a sheet of thickness h, ordered from the top face down.
#[derive(Debug, Clone, PartialEq)]
pub struct LayerGrid {
    /// Face depths Z_0 = 0 < Z_1 < … < Z_n = h, m.
    faces_m: Vec<f64>,
    /// Layer thicknesses Δz_i = Z_{i+1} − Z_i, m.
    thicknesses_m: Vec<f64>,
    /// Layer centre depths (Z_i + Z_{i+1})/2, m.
    centres_m: Vec<f64>,
}

/// Bisection steps for the growth ratio, bisected in ln q ∈ (0, ln(h/first)]: that
/// interval is shorter than 710 (the log of the largest f64), and 200 halvings of it reach
/// f64 resolution for any ratio. (Bisecting q itself leaves an error of (h/first)·2⁻²⁰⁰,
/// which for a first layer of 1e-100 m overflows the layer sum.)
const GROWTH_BISECTIONS: usize = 200;

impl LayerGrid {
    fn from_faces(faces_m: Vec<f64>) -> Self {
        let thicknesses_m = faces_m.windows(2).map(|w| w[1] - w[0]).collect();
        let centres_m = faces_m.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        LayerGrid {
            faces_m,
            thicknesses_m,
            centres_m,
        }
    }

    /// `layers` equal layers through `thickness_m` (m).
    ///
    /// # Panics
    /// If `thickness_m` ≤ 0 or `layers` = 0.
    pub fn uniform(thickness_m: f64, layers: usize) -> Self {
        assert!(
            thickness_m > 0.0 && layers > 0,
            "need h > 0 and at least one layer"
        );
        let faces = (0..=layers)
            .map(|i| thickness_m * i as f64 / layers as f64)
            .collect();
        Self::from_faces(faces)
    }

    /// `layers` layers growing geometrically from `first_layer_m` (m) at the top face,
    /// with the ratio chosen so that they sum to `thickness_m` (the bottom face is exactly
    /// h). Falls back to [`LayerGrid::uniform`] when layers · first ≥ h. Fine only at the
    /// top face: a sheet lit on its bottom face needs [`LayerGrid::graded_both_faces`].
    ///
    /// # Panics
    /// If `thickness_m` ≤ 0, `first_layer_m` ≤ 0 or `layers` = 0.
    pub fn graded(thickness_m: f64, layers: usize, first_layer_m: f64) -> Self {
        Self::geometric(thickness_m, layers, first_layer_m, |k| k)
    }

    /// `layers` layers growing geometrically from `first_layer_m` (m) at BOTH faces
    /// toward the middle (layer k has first · q^min(k, n−1−k)), the ratio chosen so that
    /// they sum to `thickness_m`. Either face may be the lit one (a body that turns over,
    /// or light from below), and the bleaching layer at a lit face is a few penetration
    /// depths thin, so both faces need the fine layers. Falls back to
    /// [`LayerGrid::uniform`] when layers · first ≥ h.
    ///
    /// # Panics
    /// If `thickness_m` ≤ 0, `first_layer_m` ≤ 0 or `layers` = 0.
    pub fn graded_both_faces(thickness_m: f64, layers: usize, first_layer_m: f64) -> Self {
        Self::geometric(thickness_m, layers, first_layer_m, |k| {
            k.min(layers - 1 - k)
        })
    }

    /// Layer k of thickness first · q^power(k), q chosen so that the layers sum to h;
    /// `power` is 0 for at least one layer and at most n − 1.
    fn geometric(
        thickness_m: f64,
        layers: usize,
        first_layer_m: f64,
        power: impl Fn(usize) -> usize,
    ) -> Self {
        assert!(first_layer_m > 0.0, "first layer must be positive");
        // Without a growing layer (one layer, or two that are both first layers) the
        // layers cannot sum to h unless they are uniform.
        if layers as f64 * first_layer_m >= thickness_m || (0..layers).all(|k| power(k) == 0) {
            return Self::uniform(thickness_m, layers);
        }
        // first · Σ_k q^power(k) grows with q, is below h at q = 1 and reaches h by
        // q = h/first (the largest power is ≥ 1 and at most n − 1), so bisection finds
        // the ratio.
        let total =
            |q: f64| first_layer_m * (0..layers).map(|k| q.powi(power(k) as i32)).sum::<f64>();
        let (mut lo, mut hi) = (0.0, thickness_m.ln() - first_layer_m.ln());
        for _ in 0..GROWTH_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if total(mid.exp()) < thickness_m {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let q = (0.5 * (lo + hi)).exp();
        let mut faces = Vec::with_capacity(layers + 1);
        faces.push(0.0);
        let mut depth = 0.0;
        for k in 0..layers {
            depth += first_layer_m * q.powi(power(k) as i32);
            faces.push(depth);
        }
        // Remove the bisection residual so that the bottom face sits exactly at h.
        let scale = thickness_m / depth;
        for face in &mut faces {
            *face *= scale;
        }
        faces[layers] = thickness_m;
        Self::from_faces(faces)
    }

    /// Number of layers.
    pub fn layer_count(&self) -> usize {
        self.thicknesses_m.len()
    }

    /// Sheet thickness h, m.
    pub fn thickness_m(&self) -> f64 {
        self.faces_m[self.faces_m.len() - 1]
    }

    /// Layer thicknesses Δz_i from the top face down, m.
    pub fn thicknesses_m(&self) -> &[f64] {
        &self.thicknesses_m
    }

    /// Layer centre depths Z_i from the top face, m.
    pub fn centres_m(&self) -> &[f64] {
        &self.centres_m
    }

    /// Face depths Z_0 = 0, …, Z_n = h, m.
    pub fn faces_m(&self) -> &[f64] {
        &self.faces_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graded_grid_sums_to_thickness_and_grows_geometrically() {
        let grid = LayerGrid::graded(0.5e-3, 120, 0.5e-6);
        let dz = grid.thicknesses_m();
        let sum: f64 = dz.iter().sum();
        // Summing 120 positive terms of size ≤ h rounds to within 120 ε h.
        assert!((sum - 0.5e-3).abs() < 120.0 * f64::EPSILON * 0.5e-3);
        assert_eq!(grid.thickness_m(), 0.5e-3);
        // The first layer is the requested one up to the bisection residual (f64 level).
        assert!(
            (dz[0] / 0.5e-6 - 1.0).abs() < 1e-12,
            "first layer {}",
            dz[0]
        );
        let q = dz[1] / dz[0];
        assert!(q > 1.0);
        for w in dz.windows(2) {
            // Ratio of successive layers is q up to rounding of the face differences.
            assert!((w[1] / w[0] / q - 1.0).abs() < 1e-9);
        }
        for (i, c) in grid.centres_m().iter().enumerate() {
            assert!(grid.faces_m()[i] < *c && *c < grid.faces_m()[i + 1]);
        }
    }

    #[test]
    fn a_vanishing_first_layer_still_gives_a_finite_grid() {
        // Smallest positive first layers the scene allows: growth ratios up to 5e296.
        for (layers, first) in [(40, 1e-100), (1000, 1e-300), (2, 1e-300)] {
            let grid = LayerGrid::graded(0.5e-3, layers, first);
            let dz = grid.thicknesses_m();
            assert!(dz.iter().all(|d| d.is_finite() && *d >= 0.0), "{dz:?}");
            assert_eq!(grid.thickness_m(), 0.5e-3);
            // The bisection residual in ln q is f64 rounding: the sum matches h and the
            // first layer is the requested one (to the relative rounding of q^(n−1)).
            assert!((dz.iter().sum::<f64>() / 0.5e-3 - 1.0).abs() < 1e-9);
            assert!((dz[0] / first - 1.0).abs() < 1e-6, "{} vs {first}", dz[0]);
        }
    }

    #[test]
    fn coarse_request_falls_back_to_uniform() {
        let graded = LayerGrid::graded(1e-3, 10, 2e-4);
        assert_eq!(graded, LayerGrid::uniform(1e-3, 10));
        assert!(
            graded
                .thicknesses_m()
                .iter()
                .all(|d| (d - 1e-4).abs() < 1e-18)
        );
    }

    #[test]
    fn two_sided_grid_is_fine_at_both_faces_and_symmetric() {
        assert_eq!(
            LayerGrid::graded_both_faces(0.5e-3, 2, 1e-6),
            LayerGrid::uniform(0.5e-3, 2)
        );
        for layers in [3, 7, 40, 41] {
            let grid = LayerGrid::graded_both_faces(0.5e-3, layers, 1e-6);
            let dz = grid.thicknesses_m();
            assert_eq!(grid.thickness_m(), 0.5e-3);
            assert!((dz.iter().sum::<f64>() / 0.5e-3 - 1.0).abs() < 1e-12);
            assert!((dz[0] / 1e-6 - 1.0).abs() < 1e-9, "{}", dz[0]);
            for k in 0..layers {
                // Mirror images up to the rounding of the face differences.
                assert!((dz[k] / dz[layers - 1 - k] - 1.0).abs() < 1e-9, "layer {k}");
            }
            for w in dz[..layers / 2].windows(2) {
                assert!(w[1] > w[0]);
            }
        }
    }
}
