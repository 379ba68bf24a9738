//! Drag-based fluid (DESIGN §4.6): settling plate, cantilever in water, scene keys.
mod common;

use common::Cantilever;
use gelsim::model::fluid::{FluidLoads, Medium, PieceFluid};
use gelsim::model::integrator::{Dynamics, Loads, NewtonSettings};
use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use gelsim::sim::submodels::SubModels;
use nalgebra::{Complex, UnitQuaternion, Vector3};
use std::f64::consts::{PI, TAU};

/// A free one-piece 5 × 5 × 0.5 mm sp1 plate, flat, released from rest in `environment`.
fn plate_scene(environment: &str) -> String {
    format!(
        "name: plate\nduration_s: 10\n\
         robot: {{kind: strip, length_m: 0.005, width_m: 0.005, thickness_m: 0.0005, \
         segments: 1}}\n\
         material: {{preset: sp1}}\n\
         environment: {environment}\n\
         solver: {{dt_s: 0.001, newton_tolerance: 1.0e-12}}\n"
    )
}

/// The plate of [`plate_scene`] in water, with what its broadside drag law needs.
struct Plate {
    scene: Scene,
    sim: Simulation,
    water: Medium,
    /// The model's drag and added mass of the piece.
    piece: PieceFluid,
    /// Width, m.
    width_m: f64,
    /// Volume, m³.
    volume_m3: f64,
    /// Mass, kg.
    mass_kg: f64,
    /// Gravity's magnitude, m/s².
    g: f64,
}

fn plate(environment: &str) -> Plate {
    let scene = Scene::from_yaml_str(&plate_scene(environment)).unwrap();
    let sim = Simulation::from_scene(&scene).unwrap();
    let seg = &sim.body().segments[0];
    let (l, b, h) = (sim.mechanics().length_m[0], seg.width_m, seg.thickness_m);
    let water = Medium::water_20c();
    Plate {
        piece: PieceFluid::plate(&water, l, b, h),
        width_m: b,
        volume_m3: l * b * h,
        mass_kg: seg.mass_kg,
        g: -scene.environment.gravity_m_per_s2[2],
        water,
        scene,
        sim,
    }
}

/// The speed v > 0 at which k v + q v² = `force_n` (`q` the broadside quadratic drag).
fn speed_under(k: f64, q: f64, force_n: f64) -> f64 {
    (-k + (k * k + 4.0 * q * force_n).sqrt()) / (2.0 * q)
}

#[test]
fn plate_settles_broadside_at_the_drag_terminal_velocity_without_overshoot() {
    let Plate {
        scene,
        mut sim,
        water,
        piece,
        width_m: b,
        volume_m3,
        mass_kg,
        g,
    } = plate("{medium: {kind: water}}");
    // Net weight (ρ_s − ρ_f) V g; the drag coefficients are the model's broadside ones.
    let net = (mass_kg - water.density_kg_per_m3 * volume_m3) * g;
    let (c, q) = (
        piece.drag.linear_n_s_per_m.z,
        piece.drag.quadratic_n_s2_per_m2.z,
    );
    let terminal = speed_under(c, q, net);
    let dt = sim.dt_s();
    let reynolds = water.density_kg_per_m3 * terminal * b / water.viscosity_pa_s;
    eprintln!(
        "net weight {net:.4e} N, terminal {terminal:.6e} m/s (Re = {reynolds:.0}), \
         linear share {:.2}",
        c * terminal / net
    );
    // First step, from rest: (m + m_a) v₁/dt = F − c v₁ − q v₁², the added mass is
    // accelerated but not weighed.
    let mass = mass_kg + piece.added_mass_kg.z;
    let first = speed_under(c + mass / dt, q, net);
    let mut z = sim.configuration().position_m[0].z;
    let mut previous = 0.0;
    let mut speeds = Vec::new();
    while sim.time_s() < scene.duration_s - 0.5 * dt {
        sim.step().unwrap();
        let now = sim.configuration().position_m[0].z;
        let speed = (z - now) / dt;
        // Backward Euler on a monotone drag law: the speed rises monotonically and never
        // passes the terminal value (up to rounding of Δz/dt: 1e-15 m / 1e-3 s).
        assert!(
            speed >= previous - 1e-12,
            "speed fell: {previous} → {speed}"
        );
        assert!(speed <= terminal + 1e-12, "overshoot: {speed} > {terminal}");
        speeds.push(speed);
        previous = speed;
        z = now;
        // Broadside by symmetry: no torque, the plate stays flat and does not drift.
        let q0 = sim.configuration().orientation[0];
        assert!(q0.angle() < 1e-12, "tilted by {} rad", q0.angle());
        let p = sim.configuration().position_m[0];
        assert!(p.x.abs() < 1e-15 && p.y.abs() < 1e-15);
    }
    let rel_first = (speeds[0] - first) / first;
    // Newton stops at 1e-12 of the piece length per step: Δv ≤ 1e-12 · 5 mm / 1 ms.
    assert!(rel_first.abs() < 1e-6, "first step {rel_first:e}");
    let last = *speeds.last().unwrap();
    let rel = (last - terminal) / terminal;
    // Relaxation time (m + m_a)/(c + 2 q v_T) ≈ 0.3 s: after 10 s the transient is
    // e^{-30}; what is left is the Newton tolerance (≤ 5e-9 m/s ≈ 1e-6 relative).
    eprintln!(
        "first step {:.6e} m/s (expected {first:.6e}), final {last:.9e} m/s, rel {rel:.1e}",
        speeds[0]
    );
    assert!(rel.abs() < 1e-6);
}

/// Euler–Bernoulli first clamped-free mode: β₁L, and σ₁ of φ = cosh − cos − σ(sinh − sin).
const BETA1_L: f64 = 1.875_104_068_711_961;

fn mode_shape(s: f64) -> (f64, f64) {
    let sigma = (BETA1_L.cosh() + BETA1_L.cos()) / (BETA1_L.sinh() + BETA1_L.sin());
    let x = BETA1_L * s;
    let phi = x.cosh() - x.cos() - sigma * (x.sinh() - x.sin());
    let dphi = BETA1_L * (x.sinh() + x.sin() - sigma * (x.cosh() - x.cos()));
    (phi, dphi)
}

/// Natural frequency (rad/s) and damping ratio of the first mode of a 6 × 3 × 0.5 mm
/// sp1 leg, released from the mode shape with tip amplitude `tip_m`, recovered from
/// the backward-Euler signal by inverting the BE map. Also the raw (uncorrected) pair.
fn leg_first_mode(fluid: bool, tip_m: f64, dt: f64) -> ((f64, f64), (f64, f64)) {
    let segments = 20;
    let mut c = Cantilever::with_size(segments, 6e-3, 3e-3);
    let ds = c.length_m / segments as f64;
    let phi_tip = mode_shape(1.0).0;
    for i in 0..segments {
        let s = (i as f64 + 0.5) * ds / c.length_m;
        let (phi, dphi) = mode_shape(s);
        c.state.config.position_m[i] = Vector3::new(s * c.length_m, 0.0, tip_m * phi / phi_tip);
        let slope = tip_m * dphi / (phi_tip * c.length_m);
        c.state.config.orientation[i] =
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -slope.atan());
    }
    let water =
        fluid.then(|| FluidLoads::new(Medium::water_20c(), None, &c.body, &c.mech.length_m));
    let loads = Loads {
        field_t: Vector3::zeros(),
        gravity_m_per_s2: Vector3::zeros(),
        fluid: water.as_ref(),
        contact: None,
    };
    let newton = NewtonSettings {
        tolerance: 1e-10,
        max_iterations: 50,
    };
    let (mut crossings, mut peaks) = (Vec::new(), Vec::new());
    let mut z = [c.tip_over_length().z; 3];
    let steps = (2.5 / dt) as usize;
    for k in 1..=steps {
        // Kelvin–Voigt damping off: only the fluid dissipates.
        c.stepper.step(
            &c.body,
            &c.mech,
            0.0,
            &mut c.state,
            &loads,
            dt,
            Dynamics::Inertial,
            &newton,
        );
        z = [z[1], z[2], c.tip_over_length().z];
        let t = k as f64 * dt;
        if z[1] > 0.0 && z[2] <= 0.0 {
            crossings.push(t - dt + dt * z[1] / (z[1] - z[2]));
        }
        if z[1] > z[0] && z[1] >= z[2] {
            // Parabola through three samples: peak time and height.
            let curvature = z[0] - 2.0 * z[1] + z[2];
            let shift = 0.5 * (z[0] - z[2]) / curvature;
            peaks.push((t - dt + shift * dt, z[1] - 0.25 * (z[0] - z[2]) * shift));
        }
    }
    // Skip the first period (the stiff shear and axial modes of the release die out).
    let crossings = &crossings[1..];
    let peaks = &peaks[1..];
    let omega_d = TAU * (crossings.len() - 1) as f64 / (crossings.last().unwrap() - crossings[0]);
    let (first, last) = (peaks[0], *peaks.last().unwrap());
    let decay = (first.1 / last.1).ln() / (last.0 - first.0);
    let raw = (
        (omega_d * omega_d + decay * decay).sqrt(),
        decay / (omega_d * omega_d + decay * decay).sqrt(),
    );
    // BE maps each continuous eigenvalue λ to the multiplier μ = 1/(1 − λ dt); the signal
    // gives μ = exp((−decay + i ω_d) dt), so λ = (1 − 1/μ)/dt exactly for a linear mode.
    let mu = (Complex::new(-decay, omega_d) * dt).exp();
    let lambda = (Complex::new(1.0, 0.0) - mu.inv()) / dt;
    ((lambda.norm(), -lambda.re / lambda.norm()), raw)
}

#[test]
fn leg_first_mode_in_water_matches_beam_theory_with_added_mass_and_drag() {
    let (tip, dt) = (1e-6, 2e-4);
    let ((omega_vac, zeta_vac), _) = leg_first_mode(false, tip, dt);
    let ((omega, zeta), (omega_raw, zeta_raw)) = leg_first_mode(true, tip, dt);
    // Thin-beam theory per unit length.
    let c = Cantilever::with_size(20, 6e-3, 3e-3);
    let water = Medium::water_20c();
    let (length, b) = (c.length_m, c.body.segments[0].width_m);
    let m_s = c.body.mass_kg() / length;
    let m_a = water.density_kg_per_m3 * PI * b * b / 4.0;
    let c_lin = 8.0 * water.viscosity_pa_s;
    let q = 0.5 * water.density_kg_per_m3 * 1.2 * b;
    let omega_eb_vac = BETA1_L.powi(2) * (c.bending_stiffness() / (m_s * length.powi(4))).sqrt();
    let factor = 1.0 / (1.0 + m_a / m_s).sqrt();
    let omega_eb = omega_eb_vac * factor;
    let zeta_eb = c_lin / (2.0 * (m_s + m_a) * omega_eb);
    let zeta_model = c_lin / (2.0 * (m_s + m_a) * omega);
    // Quadratic drag at amplitude V = ω A is equivalent to a linear (8/3π) q V (harmonic
    // balance); bounded by the tip speed everywhere, its share of ζ is at most:
    let quadratic_share = 8.0 / (3.0 * PI) * q * omega * tip / c_lin;
    eprintln!(
        "m_a/m_s = {:.3}; vacuum ω {omega_vac:.5} rad/s (EB {omega_eb_vac:.5}, ζ {zeta_vac:.1e}); \
         water ω {omega:.5} rad/s (EB {omega_eb:.5}), ζ {zeta:.6} (beam {zeta_model:.6}, EB {zeta_eb:.6}); \
         uncorrected BE ω {omega_raw:.5}, ζ {zeta_raw:.6}; quadratic share ≤ {quadratic_share:.1e}",
        m_a / m_s
    );
    // Vacuum: no dissipation at all once BE's own damping is inverted (rounding and the
    // 1e-10 Newton tolerance leave ≪ 1e-4).
    assert!(zeta_vac.abs() < 1e-4);
    // Added mass: ω_water/ω_vac = 1/√(1 + m_a/m_s). The simulated vacuum run cancels
    // discretisation, shear and rotary inertia; what is left is the section's rotary
    // inertia m_s h²/12, which the added mass does not scale: (β₁ h/L)²/12 ≈ 2e-3.
    let ratio_error = omega / omega_vac / factor - 1.0;
    assert!(ratio_error.abs() < 2e-3, "ratio error {ratio_error:e}");
    // Against Euler–Bernoulli itself: the vacuum run's own offset (shear with E/κG = 8.4,
    // rotary inertia, O(1/N²)) carries over, plus the 2e-3 above.
    let vac_offset = omega_vac / omega_eb_vac - 1.0;
    assert!((omega / omega_eb - 1.0).abs() < vac_offset.abs() + 2e-3);
    // Damping: uniform c and m_s + m_a make the damping proportional, ζ = c/(2 m ω) with
    // the simulated ω, up to the quadratic share and the non-proportional rotary terms
    // (≈ 2e-3 as above).
    let zeta_error = zeta / zeta_model - 1.0;
    assert!(
        zeta_error.abs() < quadratic_share + 2e-3,
        "ζ error {zeta_error:e}"
    );
    // What the inversion removed is backward Euler's own damping ratio ≈ ω dt/2 (≈ 10 %
    // of ζ here), to first order in ω dt (the next order is ζ ω dt ≈ 2 % of it).
    let numerical = zeta_raw - zeta;
    assert!(
        (numerical / (0.5 * omega * dt) - 1.0).abs() < 0.05,
        "{numerical:e}"
    );
}

#[test]
fn half_microlitre_bubble_lifts_the_plate_at_its_terminal_velocity() {
    let Plate {
        scene,
        mut sim,
        water,
        piece,
        volume_m3,
        mass_kg,
        g,
        ..
    } = plate("{medium: {kind: water}, bubble: {volume_ul: 0.5}}");
    // Lift ρ_f V_b g (4.894 µN, thesis §5.4 "≈ 5 µN") minus the net weight.
    let up = water.density_kg_per_m3 * (0.5e-9 + volume_m3) * g - mass_kg * g;
    let terminal = speed_under(
        piece.drag.linear_n_s_per_m.z,
        piece.drag.quadratic_n_s2_per_m2.z,
        up,
    );
    let dt = sim.dt_s();
    let mut z = sim.configuration().position_m[0].z;
    let mut speed = 0.0;
    while sim.time_s() < scene.duration_s - 0.5 * dt {
        sim.step().unwrap();
        let now = sim.configuration().position_m[0].z;
        speed = (now - z) / dt;
        z = now;
    }
    let tilt = sim.configuration().orientation[0].angle();
    eprintln!("rising at {speed:.6e} m/s, expected {terminal:.6e} m/s, tilt {tilt:.1e} rad");
    // As for settling: transient e^{-30}, Newton tolerance ≈ 1e-6 relative.
    assert!((speed / terminal - 1.0).abs() < 1e-6);
    // The bubble sits on the top face centre: its lift passes through the centre.
    assert!(tilt < 1e-12);
}

#[test]
fn bubble_at_an_edge_turns_the_plate_until_the_bubble_is_on_top() {
    // A viscous medium (50 mPa·s) makes the turn overdamped: lever stiffness
    // 4.9 µN × 2.5 mm against the pitch drag c_z ℓ²/12 and added inertia m_a ℓ²/12
    // gives a slow rate ≈ 3/s, so 10 s leave e^{-30} of the initial π/2.
    let env = "{medium: {kind: custom, density_kg_per_m3: 998.21, viscosity_pa_s: 0.05}, \
               bubble: {volume_ul: 0.5, segment: 0, offset_m: [0.0025, 0, 0]}}";
    let scene = Scene::from_yaml_str(&plate_scene(env)).unwrap();
    let mut sim = Simulation::from_scene(&scene).unwrap();
    sim.run_until(scene.duration_s, |_| {}).unwrap();
    let axis = sim.configuration().orientation[0] * Vector3::x();
    let from_vertical = axis.xy().norm().atan2(axis.z);
    eprintln!("plate axis {axis:?}, {from_vertical:.1e} rad from vertical");
    // The lift −ρ_f V_b g acts at the +x end: the stable state has that end straight up.
    assert!(from_vertical < 1e-6);
}

#[test]
fn negative_custom_density_is_rejected_with_key_and_range() {
    let text =
        plate_scene("{medium: {kind: custom, density_kg_per_m3: -1, viscosity_pa_s: 0.001}}");
    let msg = Scene::from_yaml_str(&text).unwrap_err().to_string();
    assert_eq!(
        msg,
        "environment.medium.density_kg_per_m3 = -1: must be in (0, 20000] kg/m³"
    );
}

#[test]
fn bubble_without_medium_is_rejected() {
    let text = plate_scene("{bubble: {volume_ul: 0.5}}");
    let msg = Scene::from_yaml_str(&text).unwrap_err().to_string();
    assert!(
        msg.starts_with("environment.bubble: a bubble needs a fluid"),
        "{msg}"
    );
}

#[test]
fn dry_scene_reports_fluid_off_and_water_on() {
    let dry = Scene::from_yaml_str(&plate_scene("{}")).unwrap();
    let decision = SubModels::choose(&dry).unwrap().fluid;
    assert!(!decision.active);
    assert_eq!(decision.reason, "environment.medium is none (dry)");
    let wet = Scene::from_yaml_str(&plate_scene("{medium: {kind: water}}")).unwrap();
    let decision = SubModels::choose(&wet).unwrap().fluid;
    assert!(decision.active, "{}", decision.reason);
    assert!(decision.reason.contains("water"));
    let forced = plate_scene("{}") + "models: {fluid: on}\n";
    let err = Simulation::from_scene(&Scene::from_yaml_str(&forced).unwrap()).unwrap_err();
    assert!(err.to_string().contains("models.fluid = on needs a fluid"));
}
