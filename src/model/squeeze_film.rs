//! Squeeze-film (lubrication) resistance of the water between a gel piece and a solid it
//! lies on: the Reynolds equation for two parallel plates closing or opening at ḣ.
//!
//! For a rectangular face L × W (W ≤ L) at gap h the film pressure solves
//! ∇²p = 12 μ ḣ / h³ with p = 0 at the edges, and the force is
//! F = β(W/L) μ L W³ ḣ / h³, with β(λ) = 1 − (192/π⁵) λ Σ_{n odd} tanh(nπ/(2λ))/n⁵,
//! the series solution of that Poisson problem (β → 1 for a long strip, 0.4217 for a
//! square). It is what
//! keeps a flat wet sheet on the floor (Stefan adhesion): lifting it needs water to flow
//! into a micron gap, while an arch resting on its tips (edge contacts that pivot) feels
//! almost nothing — the asymmetry behind the thesis's "flat sheet does not respond"
//! (§4.3.3).

use std::f64::consts::PI;

/// Smallest film thickness, m: the roughness of gel and glass. Below it the film does not
/// thin further (contact). The outcome is insensitive to it: at 10 µm a flat 7.5 mm sheet
/// still needs ~10³ N·s/m to lift, so it stays put under µN loads.
pub const MIN_FILM_M: f64 = 1e-6;

/// Damping of a film of gap `gap_m` under a face `length_m` × `width_m`, N·s/m (F = c ḣ).
pub fn face_damping_n_s_per_m(viscosity_pa_s: f64, length_m: f64, width_m: f64, gap_m: f64) -> f64 {
    let (long, short) = if length_m >= width_m {
        (length_m, width_m)
    } else {
        (width_m, length_m)
    };
    let lambda = short / long;
    // Odd n up to 15: the truncated tail is below 1e-6 of β.
    let series: f64 = (1..=15)
        .step_by(2)
        .map(|n| {
            let n = f64::from(n);
            (n * PI / (2.0 * lambda)).tanh() / n.powi(5)
        })
        .sum();
    let beta = 1.0 - 192.0 / PI.powi(5) * lambda * series;
    let h = gap_m.max(MIN_FILM_M);
    beta * viscosity_pa_s * long * short.powi(3) / h.powi(3)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shape factor tends to 1 for a long strip (as 1 − 0.63 W/L) and is 0.42173 for a
    /// square, the value of the converged series.
    #[test]
    fn shape_factor_limits() {
        let strip = face_damping_n_s_per_m(1.0, 1e3, 1.0, 1.0);
        assert!((strip / 1e3 - 1.0).abs() < 1e-3);
        let square = face_damping_n_s_per_m(1.0, 1.0, 1.0, 1.0);
        assert!((square - 0.42173).abs() < 1e-5, "{square}");
    }

    /// Damping grows as h⁻³ and saturates at the roughness.
    #[test]
    fn inverse_cube_with_floor() {
        let a = face_damping_n_s_per_m(1e-3, 2e-3, 1e-3, 1e-5);
        let b = face_damping_n_s_per_m(1e-3, 2e-3, 1e-3, 2e-5);
        assert!((a / b - 8.0).abs() < 1e-12);
        let touching = face_damping_n_s_per_m(1e-3, 2e-3, 1e-3, -1e-6);
        let at_floor = face_damping_n_s_per_m(1e-3, 2e-3, 1e-3, MIN_FILM_M);
        assert_eq!(touching, at_floor);
    }
}
