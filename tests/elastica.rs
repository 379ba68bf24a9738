//! Hard-magnetic elastica: a cantilever magnetised along its axis in a uniform field at
//! angle φ, EI θ'' + A M B sin(φ − θ) = 0, β = A M B L² / EI.
mod common;

use common::{Cantilever, elastica};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Static solve at N segments; returns (tip angle rad, tip x/L, tip z/L).
fn discrete(segments: usize, beta: f64, phi: f64, perturb: f64) -> (f64, f64, f64) {
    let mut c = Cantilever::new(segments);
    if perturb != 0.0 {
        // Start slightly bent to leave an unstable equilibrium.
        c.bend_uniformly(perturb);
    }
    let b = c.field_for_beta(beta);
    assert!(
        c.solve_static(b * Vector3::new(phi.cos(), 0.0, phi.sin())),
        "Newton did not converge"
    );
    let tip = c.tip_over_length();
    (c.tip_angle(), tip.x, tip.z)
}

#[test]
fn perpendicular_field_matches_the_published_references_at_20_segments() {
    // (β, tip angle °, x/L, y/L) for φ = 90° from the reference table.
    let cases = [
        (1.0, 26.43, 0.94357, 0.30172),
        (5.0, 69.64, 0.61237, 0.71379),
        (20.0, 87.83, 0.31611, 0.86870),
    ];
    for (beta, angle_deg, x, y) in cases {
        let (a, tx, tz) = discrete(20, beta, PI / 2.0, 0.0);
        // Required accuracy at N = 20: 0.5 % on each quantity.
        let rel = |got: f64, want: f64| ((got - want) / want).abs();
        assert!(
            rel(a.to_degrees(), angle_deg) < 5e-3,
            "β={beta}: angle {} vs {angle_deg}",
            a.to_degrees()
        );
        assert!(rel(tx, x) < 5e-3, "β={beta}: x/L {tx} vs {x}");
        assert!(rel(tz, y) < 5e-3, "β={beta}: y/L {tz} vs {y}");
        // The independent shooting solver reproduces the table to its printed digits.
        let r = elastica(beta, PI / 2.0, (0.0, 3.0 * beta + 1.0));
        assert!((r.tip_angle.to_degrees() - angle_deg).abs() < 0.006);
        assert!((r.tip_x - x).abs() < 6e-6 && (r.tip_y - y).abs() < 6e-6);
    }
}

#[test]
fn error_falls_as_one_over_n_squared() {
    for (beta, phi) in [(5.0, PI / 2.0), (10.0, PI / 4.0), (3.0, 3.0 * PI / 4.0)] {
        let r = elastica(beta, phi, (0.0, 3.0 * beta + 1.0));
        let err = |n: usize| {
            let (a, x, z) = discrete(n, beta, phi, 0.0);
            (a - r.tip_angle)
                .abs()
                .max((x - r.tip_x).abs())
                .max((z - r.tip_y).abs())
        };
        let (e10, e20, e40) = (err(10), err(20), err(40));
        eprintln!("β={beta} φ={phi:.4}: max error N=10 {e10:.3e}, N=20 {e20:.3e}, N=40 {e40:.3e}");
        // Second order: halving ds divides the error by ≈ 4 (3 to 5 allows for the
        // higher-order terms at these coarse resolutions).
        for ratio in [e10 / e20, e20 / e40] {
            assert!(
                (3.0..5.0).contains(&ratio),
                "β={beta} φ={phi}: errors {e10:e} {e20:e} {e40:e}"
            );
        }
        // And N = 20 is within 0.5 % of the tip angle for every field angle.
        assert!(e20 < 5e-3 * r.tip_angle.abs(), "β={beta} φ={phi}: {e20:e}");
    }
}

#[test]
fn antiparallel_field_buckles_above_the_threshold() {
    // Linearising θ'' + β sin θ = 0 with θ(0) = 0, θ'(1) = 0 gives β_c = (π/2)².
    let beta_c = (PI / 2.0).powi(2);
    // Below threshold a bent start relaxes back to straight.
    let (a, _, _) = discrete(20, 0.9 * beta_c, PI, 0.05);
    // Static Newton to 1e-12: the straight state is recovered to solver precision.
    assert!(
        a.abs() < 1e-8,
        "below β_c the rod stays straight, tip angle {a}"
    );
    for factor in [1.5, 3.0, 8.0] {
        let beta = factor * beta_c;
        let (a, x, z) = discrete(20, beta, PI, 0.05);
        // The post-buckled branch: θ'(0) > 0 root of the shooting problem.
        let r = elastica(beta, PI, (1e-3, 3.0 * beta + 1.0));
        let tol = 5e-3 * r.tip_angle.abs();
        assert!(
            (a - r.tip_angle).abs() < tol,
            "β={beta}: {a} vs {}",
            r.tip_angle
        );
        assert!(
            (x - r.tip_x).abs() < 5e-3 && (z - r.tip_y).abs() < 5e-3,
            "β={beta}"
        );
    }
}
