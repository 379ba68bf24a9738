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
    /// h). Falls back to [`LayerGrid::uniform`] when layers · first ≥ h.
    ///
    /// # Panics
    /// If `thickness_m` ≤ 0, `first_layer_m` ≤ 0 or `layers` = 0.
    pub fn graded(thickness_m: f64, layers: usize, first_layer_m: f64) -> Self {
        assert!(first_layer_m > 0.0, "first layer must be positive");
        if layers as f64 * first_layer_m >= thickness_m {
            return Self::uniform(thickness_m, layers);
        }
        // first · Σ_{k<n} q^k grows with q, is below h at q = 1 and reaches h by
        // q = h/first (n ≥ 2 here, since n·first < h), so bisection finds the ratio.
        let total = |q: f64| first_layer_m * (0..layers).map(|k| q.powi(k as i32)).sum::<f64>();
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
            depth += first_layer_m * q.powi(k as i32);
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
}
