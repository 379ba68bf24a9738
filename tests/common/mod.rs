//! Helpers shared by the integration tests (each test binary uses a part of them).
#![allow(dead_code)]
use gelsim::model::layers::LayerGrid;
use gelsim::model::photochem::{PhotoColumn, PhotoKinetics};

/// Steady column under constant fluxes (einstein/(m²·s)), reached by repeated steps of
/// a dt so long that every step sets r to the r_∞ of its frozen fluxes. From r = 0 the
/// iterates rise monotonically to the fixed point (more SP upstream only lets more light
/// through); stops when no layer moves by more than 1e-14. Returns the column and the
/// number of steps taken.
pub fn steady_column(
    grid: &LayerGrid,
    kinetics: &PhotoKinetics,
    flux_top: f64,
    flux_bottom: f64,
) -> (PhotoColumn, usize) {
    let mut column = PhotoColumn::new(grid);
    for steps in 1..=1_000_000 {
        let before = column.sp().to_vec();
        column.step(grid, kinetics, flux_top, flux_bottom, 1e9);
        let change = before
            .iter()
            .zip(column.sp())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // r is O(1): 1e-14 is a few ulps, the fixed point is reached.
        if change <= 1e-14 {
            return (column, steps);
        }
    }
    panic!("column did not reach steady state");
}

use gelsim::model::body::{Body, Sheet};
use gelsim::model::eigenstrain::RestShapeState;
use gelsim::model::integrator::{
    BodyState, Configuration, Dynamics, Loads, Mechanics, NewtonSettings, Scheme, Stepper,
};
use gelsim::model::material::Material;
use nalgebra::Vector3;

/// A clamped magnetic cantilever in vacuum without gravity.
pub struct Cantilever {
    pub body: Body,
    pub mech: Mechanics,
    pub state: BodyState,
    pub stepper: Stepper,
    pub length_m: f64,
}

pub const LENGTH_M: f64 = 0.015;
pub const WIDTH_M: f64 = 0.005;
pub const THICKNESS_M: f64 = 0.0005;

impl Cantilever {
    pub fn new(segments: usize) -> Self {
        Self::with_size(segments, LENGTH_M, WIDTH_M)
    }

    /// An sp1 cantilever of the given length and width (m), 0.5 mm thick.
    pub fn with_size(segments: usize, length_m: f64, width_m: f64) -> Self {
        let material = Material::sp1();
        let sheet = Sheet {
            thickness_m: THICKNESS_M,
            wire_angle_rad: 0.0,
        };
        let body = Body::strip(&material, sheet, length_m, width_m, segments, true);
        let rest = vec![RestShapeState::flat(); segments];
        let mech = Mechanics::new(&body, &rest);
        let placement = body.rest_placement(&vec![RestShapeState::flat(); body.segments.len()]);
        let state = BodyState::at_rest(Configuration {
            position_m: placement.position_m,
            orientation: placement.orientation,
        });
        let stepper = Stepper::new(&body, Scheme::BackwardEuler);
        Cantilever {
            body,
            mech,
            state,
            stepper,
            length_m,
        }
    }

    /// Bend the rod at uniform curvature toward +z, the tip tangent turned by `tip_angle`
    /// rad from the clamp.
    pub fn bend_uniformly(&mut self, tip_angle: f64) {
        let n = self.body.segments.len();
        let ds = self.length_m / n as f64;
        let config = &mut self.state.config;
        let mut point = Vector3::zeros();
        for i in 0..n {
            let angle = tip_angle * (i as f64 + 0.5) / n as f64;
            let q = nalgebra::UnitQuaternion::from_scaled_axis(Vector3::new(0.0, -angle, 0.0));
            config.orientation[i] = q;
            config.position_m[i] = point + q * Vector3::new(0.5 * ds, 0.0, 0.0);
            point += q * Vector3::new(ds, 0.0, 0.0);
        }
    }

    /// Out-of-plane bending stiffness EI of the section, N·m².
    pub fn bending_stiffness(&self) -> f64 {
        let s = &self.body.segments[0];
        s.axial_modulus_pa * s.width_m * s.thickness_m.powi(3) / 12.0
    }

    /// Field magnitude (T) that gives β = A M B L² / EI.
    pub fn field_for_beta(&self, beta: f64) -> f64 {
        let s = &self.body.segments[0];
        let moment_per_length = s.moment_body_am2.norm() / s.length_m; // = A M
        beta * self.bending_stiffness() / (moment_per_length * self.length_m.powi(2))
    }

    /// Static equilibrium under a uniform field (no gravity).
    pub fn solve_static(&mut self, field_t: Vector3<f64>) -> bool {
        let loads = Loads {
            field_t,
            gravity_m_per_s2: Vector3::zeros(),
            fluid: None,
            contact: None,
        };
        let settings = NewtonSettings {
            tolerance: 1e-12,
            max_iterations: 500,
        };
        let stats = self.stepper.step(
            &self.body,
            &self.mech,
            0.0,
            &mut self.state,
            &loads,
            1.0,
            Dynamics::QuasiStatic,
            &settings,
        );
        stats.converged
    }

    /// Tip tangent angle in the x–z plane, rad (positive toward +z).
    pub fn tip_angle(&self) -> f64 {
        let q = self.state.config.orientation.last().unwrap();
        let t = q * Vector3::x();
        t.z.atan2(t.x)
    }

    /// Tip point (free end of the last segment) over L.
    pub fn tip_over_length(&self) -> Vector3<f64> {
        let i = self.body.segments.len() - 1;
        let q = self.state.config.orientation[i];
        let tip = self.state.config.position_m[i]
            + q * Vector3::new(0.5 * self.mech.length_m[i], 0.0, 0.0);
        tip / self.length_m
    }
}

/// Independent reference: the hard-magnetic elastica θ'' + β sin(φ − θ) = 0 on s ∈ [0, 1],
/// θ(0) = 0, θ'(1) = 0, by shooting on θ'(0) with RK4 (4000 steps, error ~1e-13). Of all
/// shooting roots in the scanned range, the one of least energy
/// ∫ ½θ'² − β cos(φ − θ) ds (the stable equilibrium) is returned.
pub struct Elastica {
    pub tip_angle: f64,
    pub tip_x: f64,
    pub tip_y: f64,
}

/// Integrate from θ'(0) = c; returns (θ, θ', x, y, energy) at s = 1.
fn shoot(beta: f64, phi: f64, c: f64) -> [f64; 5] {
    let n = 4000;
    let h = 1.0 / n as f64;
    let f = |y: [f64; 5]| {
        [
            y[1],
            -beta * (phi - y[0]).sin(),
            y[0].cos(),
            y[0].sin(),
            0.5 * y[1] * y[1] - beta * (phi - y[0]).cos(),
        ]
    };
    let mut y = [0.0, c, 0.0, 0.0, 0.0];
    for _ in 0..n {
        let add = |a: [f64; 5], b: [f64; 5], s: f64| {
            std::array::from_fn::<f64, 5, _>(|k| a[k] + s * b[k])
        };
        let k1 = f(y);
        let k2 = f(add(y, k1, 0.5 * h));
        let k3 = f(add(y, k2, 0.5 * h));
        let k4 = f(add(y, k3, h));
        y = std::array::from_fn(|k| y[k] + h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]));
    }
    y
}

/// Solve the elastica with θ'(0) searched in `c_range` (scanned, then bisected).
pub fn elastica(beta: f64, phi: f64, c_range: (f64, f64)) -> Elastica {
    let g = |c: f64| shoot(beta, phi, c)[1];
    let scan = 400;
    let (lo, hi) = c_range;
    let mut best: Option<[f64; 5]> = None;
    let mut a = lo;
    let mut ga = g(a);
    for k in 1..=scan {
        let b = lo + (hi - lo) * k as f64 / scan as f64;
        let gb = g(b);
        if ga * gb <= 0.0 {
            let (mut l, mut r) = (a, b);
            for _ in 0..200 {
                let m = 0.5 * (l + r);
                if g(l) * g(m) <= 0.0 {
                    r = m;
                } else {
                    l = m;
                }
            }
            let y = shoot(beta, phi, 0.5 * (l + r));
            if best.is_none_or(|bst| y[4] < bst[4]) {
                best = Some(y);
            }
        }
        a = b;
        ga = gb;
    }
    let y = best.expect("no shooting root in range");
    Elastica {
        tip_angle: y[0],
        tip_x: y[2],
        tip_y: y[3],
    }
}

use gelsim::sim::Simulation;

/// Net centroid displacement per drive cycle, m: runs `sim` through `skip` cycles of
/// `period_s` (the start-up transient), then `cycles` more, and returns
/// (x(end) − x(start)) / cycles between whole-cycle boundaries, so the in-cycle
/// oscillation cancels. Also returns the centroid at every boundary.
pub fn displacement_per_cycle(
    sim: &mut Simulation,
    period_s: f64,
    skip: usize,
    cycles: usize,
) -> (Vector3<f64>, Vec<Vector3<f64>>) {
    let mut at = Vec::with_capacity(cycles + 1);
    for k in skip..=skip + cycles {
        sim.run_until(k as f64 * period_s, |_| {}).expect("run");
        at.push(Vector3::from(sim.observe().centroid_m));
    }
    ((at[cycles] - at[0]) / cycles as f64, at)
}

use gelsim::scene::Scene;

/// The shipped scene `launch_configs/<name>.yaml` with text substitutions applied (each
/// must match).
pub fn shipped_scene(name: &str, edits: &[(&str, &str)]) -> Scene {
    let path = format!("{}/launch_configs/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{name}: no {from:?} to replace");
        text = text.replace(from, to);
    }
    Scene::from_yaml_str(&text).unwrap()
}

/// Each limb's bend, its mean curvature (the tangent's turning over the arc length, taken
/// positive), 1/m.
pub fn limb_bends(sim: &gelsim::sim::Simulation) -> Vec<f64> {
    sim.observe()
        .limbs
        .iter()
        .map(|l| l.bend_curvature_per_m.abs())
        .collect()
}

/// Raise each of `peaks` to its limb's bend now ([`limb_bends`]), 1/m.
pub fn track_peak_bends(peaks: &mut [f64], sim: &gelsim::sim::Simulation) {
    for (peak, bend) in peaks.iter_mut().zip(limb_bends(sim)) {
        *peak = peak.max(bend);
    }
}
