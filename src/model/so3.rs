//! Rotation-group helpers: exponential and logarithm maps and the inverse left Jacobian.
//!
//! Orientation increments are world-frame (left) perturbations, R ← exp(δφ) R, throughout.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The cross-product matrix [v]×, so that `skew(a) * b == a.cross(&b)`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// exp: rotation vector (rad) → unit quaternion.
pub fn exp(theta: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(*theta)
}

/// log: unit quaternion → rotation vector (rad), angle in [0, π].
pub fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = (q.w, q.imag());
    let s = v.norm();
    // θ = 2 atan2(s, w) on the hemisphere w ≥ 0. Below s/w = 0.02 (θ < 2.3°, every step
    // increment) the series 2 atan(t)/t = 2 (1 − t²/3 + t⁴/5 − t⁶/7 + t⁸/9) is exact to
    // f64 rounding (next term t¹⁰/11 < 1e-18) and saves the atan2.
    if w > 0.0 && s < 0.02 * w {
        let t2 = (s / w) * (s / w);
        let series = 1.0 - t2 * (1.0 / 3.0 - t2 * (0.2 - t2 * (1.0 / 7.0 - t2 / 9.0)));
        return v * (2.0 * series / w);
    }
    q.scaled_axis()
}

/// Inverse left Jacobian J_l⁻¹(θ): exp(θ + J_l⁻¹(θ) w) = exp(w) exp(θ) to first order in w.
pub fn left_jacobian_inverse(theta: &Vector3<f64>) -> Matrix3<f64> {
    let angle = theta.norm();
    let k = skew(theta);
    // Coefficient of [θ]×²: 1/θ² − (1 + cos θ)/(2 θ sin θ) = 1/θ² − cot(θ/2)/(2θ); its
    // series below 0.03 rad (1/12 + θ²/720 + θ⁴/30240 + θ⁶/1209600, next term
    // θ⁸/47900160 < 2e-20) is exact to f64 rounding there and saves the cos and sin.
    let c = if angle < 0.03 {
        let a2 = angle * angle;
        1.0 / 12.0 + a2 * (1.0 / 720.0 + a2 * (1.0 / 30240.0 + a2 / 1209600.0))
    } else {
        1.0 / (angle * angle) - (1.0 + angle.cos()) / (2.0 * angle * angle.sin())
    };
    Matrix3::identity() - 0.5 * k + c * k * k
}

/// Hessian of w ↦ a·(exp(w) r) at w = 0, symmetrised: ½(a rᵀ + r aᵀ) − (a·r) I.
///
/// Second-order term of a potential linear in a rotated vector (magnetic −m·B, a
/// lever arm under a joint force).
pub fn rotated_vector_hessian(a: &Vector3<f64>, r: &Vector3<f64>) -> Matrix3<f64> {
    0.5 * (a * r.transpose() + r * a.transpose()) - a.dot(r) * Matrix3::identity()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn left_jacobian_inverse_matches_finite_composition() {
        for theta in [
            Vector3::new(0.3, -0.2, 0.5),
            Vector3::new(1e-6, 2e-6, -1e-6),
            Vector3::new(2.5, 0.1, -0.4),
        ] {
            let w = Vector3::new(1e-7, -2e-7, 3e-7);
            let composed = log(&(exp(&w) * exp(&theta)));
            let predicted = theta + left_jacobian_inverse(&theta) * w;
            // First-order identity: residual is O(|w|²) ≈ 1e-13 plus rounding of log.
            assert!((composed - predicted).norm() < 1e-12, "{theta:?}");
        }
    }

    /// The small-angle log agrees with the exact one on both sides of its threshold and
    /// on both quaternion hemispheres; the Jacobian series with the closed form.
    #[test]
    fn small_angle_series_match_the_closed_forms() {
        for angle in [1e-9, 1e-5, 0.01, 0.0399, 0.0401, 0.029, 0.031, 0.5] {
            let theta = Vector3::new(0.6, -0.48, 0.64) * angle;
            let q = exp(&theta);
            let negated = UnitQuaternion::new_unchecked(-q.into_inner());
            for q in [q, negated] {
                // Rounding of the exp/log round trip: a few ulps of θ.
                assert!(
                    (log(&q) - theta).norm() <= 1e-15 * angle.max(1e-3),
                    "{angle}"
                );
            }
            let k = skew(&theta);
            let closed = 1.0 / (angle * angle) - (1.0 + angle.cos()) / (2.0 * angle * angle.sin());
            let exact = Matrix3::identity() - 0.5 * k + closed * k * k;
            // The closed form loses ≈ ε/θ² of its coefficient to cancellation, times the
            // θ² of [θ]×²: a few ulps; below 1e-3 rad it is too noisy to compare.
            if angle > 1e-3 {
                assert!(
                    (left_jacobian_inverse(&theta) - exact).amax() < 1e-13,
                    "{angle}"
                );
            }
        }
    }

    #[test]
    fn rotated_vector_hessian_matches_second_difference() {
        let a = Vector3::new(0.3, -1.0, 0.7);
        let r = Vector3::new(-0.5, 0.2, 1.1);
        let f = |w: Vector3<f64>| a.dot(&(exp(&w) * r));
        let h = rotated_vector_hessian(&a, &r);
        let eps = 1e-4;
        for i in 0..3 {
            for j in 0..3 {
                let ei = Vector3::ith(i, eps);
                let ej = Vector3::ith(j, eps);
                let fd = (f(ei + ej) - f(ei - ej) - f(ej - ei) + f(-ei - ej)) / (4.0 * eps * eps);
                // Central second difference: O(eps²) ≈ 1e-8 truncation.
                assert!(
                    (fd - h[(i, j)]).abs() < 1e-7,
                    "({i},{j}) {fd} vs {}",
                    h[(i, j)]
                );
            }
        }
    }
}
