//! Dynamics of the rod network: free vibration and a rigid magnet in a rotating field.
mod common;

use common::Cantilever;
use gelsim::model::body::{Body, Sheet};
use gelsim::model::eigenstrain::RestShapeState;
use gelsim::model::fluid::{Drag, FluidLoads, Medium, PieceFluid};
use gelsim::model::integrator::{
    BodyState, Configuration, Dynamics, Loads, Mechanics, NewtonSettings, Scheme, Stepper,
};
use gelsim::model::material::Material;
use nalgebra::Vector3;
use std::f64::consts::TAU;

const NEWTON: NewtonSettings = NewtonSettings {
    tolerance: 1e-10,
    max_iterations: 50,
};

#[test]
fn cantilever_first_mode_matches_euler_bernoulli() {
    let mut c = Cantilever::new(20);
    // Pre-bend gently (β = 0.02, tip angle ≈ 0.5°, linear regime) and release.
    let b = c.field_for_beta(0.02);
    assert!(c.solve_static(Vector3::new(0.0, 0.0, b)));
    let rho_a = c.body.mass_kg() / c.length_m;
    let omega_eb =
        1.875_104_068_7_f64.powi(2) * (c.bending_stiffness() / (rho_a * c.length_m.powi(4))).sqrt();
    let dt = 2e-4;
    let loads = Loads {
        field_t: Vector3::zeros(),
        gravity_m_per_s2: Vector3::zeros(),
        fluid: None,
        contact: None,
    };
    let mut crossings = Vec::new();
    let mut previous = c.tip_over_length().z;
    let periods = 6.0;
    let steps = (periods * TAU / omega_eb / dt) as usize;
    for k in 1..=steps {
        c.stepper.step(
            &c.body,
            &c.mech,
            0.0,
            &mut c.state,
            &loads,
            dt,
            Dynamics::Inertial,
            &NEWTON,
        );
        let z = c.tip_over_length().z;
        if previous > 0.0 && z <= 0.0 {
            // Linear interpolation of the downward zero crossing.
            crossings.push(dt * (k as f64 - 1.0 + previous / (previous - z)));
        }
        previous = z;
    }
    // Skip the first crossing (higher modes of the release shape decay under BE damping).
    let measured = &crossings[1..];
    let period = (measured.last().unwrap() - measured[0]) / (measured.len() - 1) as f64;
    let omega = TAU / period;
    let rel = (omega - omega_eb) / omega_eb;
    eprintln!("ω = {omega:.5} rad/s, Euler–Bernoulli {omega_eb:.5} rad/s, relative {rel:.2e}");
    // Discretisation O(1/N²) plus backward-Euler phase error (ω dt)²/3 ≈ 1e-6 and shear and
    // rotary-inertia corrections ~ (h/L)² ≈ 1e-3: within the required 1 %.
    assert!(rel.abs() < 0.01);
}

/// A single rigid magnetic piece with strong rotational drag in a rotating field in the
/// x–y plane: the overdamped Adler equation ζ θ̇ = m B sin(ω t − θ).
fn rigid_magnet_slip_rate(omega_over_critical: f64) -> (f64, f64, f64) {
    let material = Material::sp1();
    let sheet = Sheet {
        thickness_m: 5e-4,
        wire_angle_rad: 0.0,
    };
    let body = Body::strip(&material, sheet, 5e-3, 5e-3, 1, false);
    let mech = Mechanics::new(&body, &[RestShapeState::flat()]);
    let placement = body.rest_placement(&vec![RestShapeState::flat(); body.segments.len()]);
    let mut state = BodyState::at_rest(Configuration {
        position_m: placement.position_m,
        orientation: placement.orientation,
    });
    let moment = body.segments[0].moment_body_am2.norm();
    let field = 0.01;
    // ζ makes the inertial time I/ζ ≈ 2 ms, far below the field period (inertia ≪ drag).
    let zeta = 3e-8;
    let omega_c = moment * field / zeta;
    let omega = omega_over_critical * omega_c;
    // Pure linear rotational drag: no added mass, buoyancy or translational drag.
    let fluid = FluidLoads {
        medium: Medium::water_20c(),
        pieces: vec![PieceFluid {
            drag: Drag {
                angular_linear_n_m_s: Vector3::repeat(zeta),
                ..Drag::default()
            },
            ..PieceFluid::default()
        }],
        bubble: None,
    };
    let mut stepper = Stepper::new(&body, Scheme::BackwardEuler);
    let dt = 2e-3 / omega_c;
    let steps = (40.0 * TAU / omega_c / dt) as usize;
    let mut angle = 0.0;
    let mut last = 0.0;
    let mut lag_samples = Vec::new();
    let mut slip_times = Vec::new();
    let mut next_slip = TAU;
    for k in 1..=steps {
        let t = k as f64 * dt;
        let b = field * Vector3::new((omega * t).cos(), (omega * t).sin(), 0.0);
        let loads = Loads {
            field_t: b,
            gravity_m_per_s2: Vector3::zeros(),
            fluid: Some(&fluid),
            contact: None,
        };
        stepper.step(
            &body,
            &mech,
            0.0,
            &mut state,
            &loads,
            dt,
            Dynamics::Inertial,
            &NEWTON,
        );
        let axis = state.config.orientation[0] * Vector3::x();
        let raw = axis.y.atan2(axis.x);
        let mut d = raw - last;
        d -= TAU * (d / TAU).round();
        angle += d;
        last = raw;
        let lag = omega * t - angle;
        if t > 10.0 * TAU / omega_c {
            lag_samples.push(lag);
        }
        while lag >= next_slip {
            slip_times.push(t);
            next_slip += TAU;
        }
    }
    let lag = lag_samples.iter().sum::<f64>() / lag_samples.len() as f64;
    let slip_rate = if slip_times.len() > 2 {
        let n = slip_times.len() - 2;
        TAU * n as f64 / (slip_times[slip_times.len() - 1] - slip_times[1])
    } else {
        0.0
    };
    (omega_c, lag, slip_rate)
}

#[test]
fn rigid_magnet_follows_below_step_out_and_slips_above() {
    for ratio in [0.3, 0.8] {
        let (_, lag, slip) = rigid_magnet_slip_rate(ratio);
        // Locked: constant lag δ with sin δ = ω/ω_c, no slips.
        let expected = ratio.asin();
        eprintln!("ω/ω_c = {ratio}: lag {lag:.5} rad, Adler {expected:.5} rad");
        assert_eq!(slip, 0.0);
        // Within 2 % (BE error O(ω_c dt) = 2e-3; inertia (ω I/ζ)² ≈ 1e-5).
        assert!(((lag - expected) / expected).abs() < 0.02);
    }
    for ratio in [1.2, 2.0, 4.0] {
        let (omega_c, _, slip) = rigid_magnet_slip_rate(ratio);
        // Slipping: the lag grows by 2π at the beat rate √(ω² − ω_c²) (Adler).
        let expected = omega_c * (ratio * ratio - 1.0).sqrt();
        eprintln!("ω/ω_c = {ratio}: slip rate {slip:.5} rad/s, Adler {expected:.5} rad/s");
        assert!(((slip - expected) / expected).abs() < 0.02);
    }
}
