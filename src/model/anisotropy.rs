//! Nanowire reinforcement (eq. 4.1–4.2): uniaxial modulus of the incompressible,
//! transversely isotropic gel along a direction at an angle to the wires.

/// Young's modulus (Pa) for uniaxial stress along a direction at `wire_angle_rad` to the
/// nanowires lying in the sheet plane, in the small-strain limit of
/// U = ½G(tr C − 3) + ½γG(A·CA − 1)² with incompressibility.
///
/// With ε_tt = e imposed, the in-plane normal strain x = ε_nn and shear y = ε_tn are
/// free (ε_zz = −e − x), and the energy density is
/// W = G(e² + x² + (e + x)² + 2y²) + 2γG(c²e + 2csy + s²x)²;  E = 2 W_min / e².
/// Closed forms: E(0) = G(3 + 4γ) (along the wires), E(90°) = G(4 − 1/(1 + γ)).
pub fn uniaxial_modulus_pa(shear_modulus_pa: f64, gamma: f64, wire_angle_rad: f64) -> f64 {
    let (s, c) = wire_angle_rad.sin_cos();
    // W/G = e² + x² + (e+x)² + 2y² + 2γ(c²e + 2cs y + s² x)², take e = 1 and solve
    // ∂W/∂x = ∂W/∂y = 0 (a 2×2 linear system).
    let (a_x, a_y, a_e) = (s * s, 2.0 * c * s, c * c);
    let k = 4.0 * gamma;
    // ∂/∂x: 2x + 2(1+x) + k a_x (a_e + a_y y + a_x x) = 0
    // ∂/∂y: 4y + k a_y (a_e + a_y y + a_x x) = 0
    let m11 = 4.0 + k * a_x * a_x;
    let m12 = k * a_x * a_y;
    let m22 = 4.0 + k * a_y * a_y;
    let r1 = -2.0 - k * a_x * a_e;
    let r2 = -k * a_y * a_e;
    let det = m11 * m22 - m12 * m12;
    let x = (r1 * m22 - m12 * r2) / det;
    let y = (m11 * r2 - m12 * r1) / det;
    let wire_strain = a_e + a_y * y + a_x * x;
    let w =
        1.0 + x * x + (1.0 + x) * (1.0 + x) + 2.0 * y * y + 2.0 * gamma * wire_strain * wire_strain;
    2.0 * shear_modulus_pa * w
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn closed_forms_along_and_across_the_wires() {
        for gamma in [0.0, 0.5, 1.0, 4.0] {
            let g = 2000.0;
            // Exact algebra: agreement to rounding.
            let along = uniaxial_modulus_pa(g, gamma, 0.0);
            assert!((along - g * (3.0 + 4.0 * gamma)).abs() < 1e-9 * along);
            let across = uniaxial_modulus_pa(g, gamma, FRAC_PI_2);
            assert!((across - g * (4.0 - 1.0 / (1.0 + gamma))).abs() < 1e-9 * across);
        }
    }

    #[test]
    fn isotropic_gel_is_three_g_at_any_angle() {
        for angle in [0.1, 0.7, 1.3] {
            assert!((uniaxial_modulus_pa(1.0, 0.0, angle) - 3.0).abs() < 1e-12);
        }
    }

    #[test]
    fn minimum_is_a_minimum() {
        // Perturbing the solved free strains must not lower W: check E against a coarse
        // brute-force minimisation over (x, y) on a grid around the solution.
        let (g, gamma, angle) = (1.0, 2.0, 0.6_f64);
        let (s, c) = angle.sin_cos();
        let w = |x: f64, y: f64| {
            let a = c * c + 2.0 * c * s * y + s * s * x;
            g * (1.0 + x * x + (1.0 + x) * (1.0 + x) + 2.0 * y * y) + 2.0 * gamma * g * a * a
        };
        let mut best = f64::INFINITY;
        for i in -400..=400 {
            for j in -400..=400 {
                best = best.min(w(i as f64 * 0.0025, j as f64 * 0.0025));
            }
        }
        let e = uniaxial_modulus_pa(g, gamma, angle);
        // Grid spacing 2.5e-3 → W error O(spacing²) ≈ 1e-5 relative.
        assert!(
            e <= 2.0 * best + 1e-12 && 2.0 * best - e < 1e-4 * e,
            "{e} vs {}",
            2.0 * best
        );
    }
}
