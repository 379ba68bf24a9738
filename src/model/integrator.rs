//! Implicit (backward-Euler) time step of the rod network, solved by Newton's method.
//!
//! One step minimises the incremental potential
//! Φ(q) = ½|q ⊖ q̂|²_M / dt² + dt·D((q ⊖ qₙ)/dt) + U_elastic(q) + U_mag(q) + U_grav(q),
//! q̂ = qₙ ⊕ dt·vₙ, whose stationarity is M(vₙ₊₁ − vₙ)/dt = f(qₙ₊₁) − ∂D/∂v(vₙ₊₁):
//! backward Euler, unconditionally stable and dissipative. D is the convex dissipation
//! potential of the joint (Kelvin–Voigt) dampers and of the fluid drag; M includes the
//! fluid's added mass, frozen in the world frame at the step start ([`super::fluid`]).
//! Rotations use world increments and the exact log-map gradient; gyroscopic torques of
//! the thin segments are neglected.
//! The Newton matrix is block-tree structured and solved in O(N) ([`BlockTree`]);
//! indefinite matrices (buckling, antiparallel fields) get a Levenberg–Marquardt shift
//! and every step is globalised by an Armijo line search on Φ.

use super::body::{Attachment, Body, JointParams};
use super::contact::{ContactLaw, ContactPoint};
use super::eigenstrain::RestShapeState;
use super::elastic::{ChildFrame, JointSpring, ParentFrame, evaluate_joint, joint_strain};
use super::fluid::FluidLoads;
use super::so3::{exp, left_jacobian_inverse, log, rotated_vector_hessian};
use super::tree_solver::BlockTree;
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// Positions and orientations of every piece.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    /// Centre of each piece, m.
    pub position_m: Vec<Vector3<f64>>,
    /// Orientation of each piece.
    pub orientation: Vec<UnitQuaternion<f64>>,
}

/// Full mechanical state.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyState {
    /// Configuration.
    pub config: Configuration,
    /// Velocity of each centre, m/s.
    pub velocity_m_per_s: Vec<Vector3<f64>>,
    /// Angular velocity of each piece (world frame), rad/s.
    pub angular_velocity_rad_per_s: Vec<Vector3<f64>>,
}

impl BodyState {
    /// At rest in the given configuration.
    pub fn at_rest(config: Configuration) -> Self {
        let n = config.position_m.len();
        BodyState {
            config,
            velocity_m_per_s: vec![Vector3::zeros(); n],
            angular_velocity_rad_per_s: vec![Vector3::zeros(); n],
        }
    }
}

/// External loads held constant over a step.
#[derive(Debug, Clone, Copy)]
pub struct Loads<'a> {
    /// Uniform magnetic flux density at the end of the step, T.
    pub field_t: Vector3<f64>,
    /// Gravitational acceleration, m/s².
    pub gravity_m_per_s2: Vector3<f64>,
    /// Surrounding fluid (drag, added mass, buoyancy, bubble), or `None` for a dry body.
    pub fluid: Option<&'a FluidLoads>,
    /// Contacts detected at the step start, or `None` without contact.
    pub contact: Option<ContactLoads<'a>>,
}

/// Contact points frozen over a step and the law that resolves them.
#[derive(Debug, Clone, Copy)]
pub struct ContactLoads<'a> {
    /// Points from the collision detection at the step start.
    pub points: &'a [ContactPoint],
    /// Penalty and friction constants.
    pub law: ContactLaw,
}

/// Whether a step includes inertia.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dynamics {
    /// Backward Euler with mass and damping.
    Inertial,
    /// Static equilibrium: minimise the potential alone (clamped bodies only).
    QuasiStatic,
}

/// Newton controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Converged when every piece's Newton update is below this, in rad and in units
    /// of the piece length.
    pub tolerance: f64,
    /// Iteration cap per step.
    pub max_iterations: usize,
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepStats {
    /// Newton iterations used.
    pub iterations: usize,
    /// Whether the tolerance was met.
    pub converged: bool,
    /// Last scaled Newton update.
    pub update_norm: f64,
    /// Whether a Levenberg–Marquardt shift was needed (indefinite Hessian).
    pub regularised: bool,
}

/// Quantities of the body that change only when the rest shape changes.
#[derive(Debug, Clone, PartialEq)]
pub struct Mechanics {
    /// Joint stiffness, rest rotation, lever arms.
    pub joints: Vec<JointParams>,
    /// Principal inertia of each piece at its current length, kg·m².
    pub inertia_body: Vec<Vector3<f64>>,
    /// Current length of each piece, m.
    pub length_m: Vec<f64>,
}

impl Mechanics {
    /// Evaluate for per-piece rest shapes.
    pub fn new(body: &Body, rest: &[RestShapeState]) -> Self {
        let length_m: Vec<f64> = body
            .segments
            .iter()
            .zip(rest)
            .map(|(s, r)| s.current_length_m(r))
            .collect();
        Mechanics {
            joints: body.joint_params(rest),
            inertia_body: body
                .segments
                .iter()
                .zip(&length_m)
                .map(|(s, l)| s.principal_inertia(*l))
                .collect(),
            length_m,
        }
    }
}

/// Step-start data: predicted pose, frozen world inertia, damped joint springs.
struct StepFrame {
    start: Configuration,
    predicted: Configuration,
    /// Rotational inertia (with the fluid's added inertia), kg·m².
    inertia_world: Vec<Matrix3<f64>>,
    /// Fluid terms of an inertial step in a fluid; `None` costs nothing per step.
    fluid: Option<FluidFrame>,
    springs: Vec<JointSpring>,
}

/// Fluid data frozen at the step start.
struct FluidFrame {
    /// Piece orientation at the step start (the frame drag is measured in).
    start_rotation: Vec<Matrix3<f64>>,
    /// Translational mass with the added mass, kg.
    mass_world: Vec<Matrix3<f64>>,
}

/// Reusable Newton workspace for one body.
#[derive(Debug, Clone)]
pub struct Stepper {
    tree: BlockTree,
    grad: Vec<Vector6<f64>>,
    /// Newton direction (translation, world rotation increment) of every piece.
    direction: Vec<Vector6<f64>>,
}

impl Stepper {
    /// Workspace for `body`.
    pub fn new(body: &Body) -> Self {
        let n = body.segments.len();
        Stepper {
            tree: BlockTree::new(body.parents()),
            grad: vec![Vector6::zeros(); n],
            direction: vec![Vector6::zeros(); n],
        }
    }

    /// Advance `state` by `dt_s` (ignored for [`Dynamics::QuasiStatic`] except as the
    /// damping horizon, which it then disables).
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        body: &Body,
        mech: &Mechanics,
        damping_time_s: f64,
        state: &mut BodyState,
        loads: &Loads,
        dt_s: f64,
        dynamics: Dynamics,
        settings: &NewtonSettings,
    ) -> StepStats {
        let frame = self.step_frame(body, mech, damping_time_s, state, loads, dt_s, dynamics);
        let mut config = frame.predicted.clone();
        let mut stats = StepStats {
            iterations: 0,
            converged: false,
            update_norm: f64::INFINITY,
            regularised: false,
        };
        let mut trial = config.clone();
        // Whether `self.grad`/`self.tree` already hold the derivatives at `config` (an
        // accepted full Newton step assembled them while measuring its merit).
        let mut assembled = None;
        for iteration in 1..=settings.max_iterations {
            stats.iterations = iteration;
            let merit = match assembled.take() {
                Some(merit) => merit,
                None => self.assemble(body, mech, &frame, &config, loads, dt_s, dynamics, true),
            };
            stats.regularised |= self.newton_direction();
            let direction = &self.direction;
            let slope: f64 = self.grad.iter().zip(direction).map(|(g, p)| g.dot(p)).sum();
            let full_norm = direction
                .iter()
                .zip(&mech.length_m)
                .map(|(p, len)| {
                    let dx = p.fixed_rows::<3>(0).norm() / len;
                    let dphi = p.fixed_rows::<3>(3).norm();
                    dx.max(dphi)
                })
                .fold(0.0, f64::max);
            // Line search. Once the predicted decrease is at rounding level of Φ, take the
            // full Newton step (Φ differences are no longer informative there).
            let mut alpha = 1.0;
            let rounding = -slope <= 1e-13 * (merit.abs() + f64::MIN_POSITIVE);
            loop {
                apply(&config, &self.direction, alpha, &mut trial);
                if rounding {
                    break;
                }
                // The full step's derivatives serve the next iteration if it is accepted
                // and does not already meet the tolerance (the matrix is already at hand).
                let reuse = alpha == 1.0 && full_norm > settings.tolerance;
                let trial_merit =
                    self.assemble(body, mech, &frame, &trial, loads, dt_s, dynamics, reuse);
                if trial_merit <= merit + 1e-4 * alpha * slope || alpha < 1e-10 {
                    if reuse {
                        assembled = Some(trial_merit);
                    }
                    break;
                }
                alpha *= 0.5;
            }
            std::mem::swap(&mut config, &mut trial);
            // α is a power of two, so this equals the scaled norm of α·direction exactly.
            stats.update_norm = alpha * full_norm;
            if stats.update_norm <= settings.tolerance {
                stats.converged = true;
                break;
            }
        }
        if dynamics == Dynamics::Inertial {
            for i in 0..config.position_m.len() {
                state.velocity_m_per_s[i] =
                    (config.position_m[i] - frame.start.position_m[i]) / dt_s;
                state.angular_velocity_rad_per_s[i] =
                    log(&(config.orientation[i] * frame.start.orientation[i].inverse())) / dt_s;
            }
        }
        state.config = config;
        stats
    }

    #[allow(clippy::too_many_arguments)]
    fn step_frame(
        &self,
        body: &Body,
        mech: &Mechanics,
        damping_time_s: f64,
        state: &BodyState,
        loads: &Loads,
        dt_s: f64,
        dynamics: Dynamics,
    ) -> StepFrame {
        let start = state.config.clone();
        let n = start.position_m.len();
        let inertial = dynamics == Dynamics::Inertial;
        let predicted = if inertial {
            Configuration {
                position_m: (0..n)
                    .map(|i| start.position_m[i] + dt_s * state.velocity_m_per_s[i])
                    .collect(),
                orientation: (0..n)
                    .map(|i| {
                        exp(&(dt_s * state.angular_velocity_rad_per_s[i])) * start.orientation[i]
                    })
                    .collect(),
            }
        } else {
            start.clone()
        };
        let rotation: Vec<Matrix3<f64>> = start
            .orientation
            .iter()
            .map(|q| q.to_rotation_matrix().into_inner())
            .collect();
        let world = |i: usize, d: &Vector3<f64>| {
            rotation[i] * Matrix3::from_diagonal(d) * rotation[i].transpose()
        };
        let mut inertia_world: Vec<Matrix3<f64>> =
            (0..n).map(|i| world(i, &mech.inertia_body[i])).collect();
        let fluid = loads.fluid.filter(|_| inertial).map(|fluid| {
            let mass_world = body
                .segments
                .iter()
                .zip(&fluid.pieces)
                .enumerate()
                .map(|(i, (seg, piece))| {
                    inertia_world[i] += world(i, &piece.added_inertia_kg_m2);
                    Matrix3::identity() * seg.mass_kg + world(i, &piece.added_mass_kg)
                })
                .collect();
            FluidFrame {
                start_rotation: rotation.clone(),
                mass_world,
            }
        });
        let damping = if inertial { damping_time_s } else { 0.0 };
        let springs = body
            .joints
            .iter()
            .zip(&mech.joints)
            .map(|(joint, params)| {
                let (p, c) = joint_frames(joint, params, &start);
                let (theta_n, gap_n) = joint_strain(&p, &c);
                JointSpring::with_damping(params, damping, dt_s, theta_n, gap_n)
            })
            .collect();
        StepFrame {
            start,
            predicted,
            inertia_world,
            fluid,
            springs,
        }
    }

    /// Φ at `config`; with `derivatives`, also fills `self.grad` and `self.tree`.
    #[allow(clippy::too_many_arguments)]
    fn assemble(
        &mut self,
        body: &Body,
        mech: &Mechanics,
        frame: &StepFrame,
        config: &Configuration,
        loads: &Loads,
        dt_s: f64,
        dynamics: Dynamics,
        derivatives: bool,
    ) -> f64 {
        if derivatives {
            self.tree.clear();
            self.grad.iter_mut().for_each(|g| *g = Vector6::zeros());
        }
        let mut merit = 0.0;
        let inertial = dynamics == Dynamics::Inertial;
        for (i, seg) in body.segments.iter().enumerate() {
            let x = config.position_m[i];
            let q = config.orientation[i];
            let mut g = Vector6::zeros();
            let mut h = Matrix6::zeros();
            // Potentials linear in the pose are measured from the step start (rounding).
            let dx0 = x - frame.start.position_m[i];
            // Net weight (m − ρ_f V) g: buoyancy included, the added mass is not weighed.
            let displaced = loads.fluid.map_or(0.0, |f| f.pieces[i].displaced_mass_kg);
            let weight = (seg.mass_kg - displaced) * loads.gravity_m_per_s2;
            merit -= weight.dot(&dx0);
            g.fixed_rows_mut::<3>(0).sub_assign(&weight);
            add_rotated_vector_potential(
                &mut merit,
                &mut g,
                &mut h,
                &loads.field_t,
                &(q * seg.moment_body_am2),
                &(frame.start.orientation[i] * seg.moment_body_am2),
            );
            if let Some(bubble) = loads
                .fluid
                .and_then(|f| f.bubble)
                .filter(|b| b.segment == i)
            {
                // Lift −ρ_f V_b g at a point of the piece: force plus its lever-arm torque.
                let lift = -bubble.displaced_mass_kg * loads.gravity_m_per_s2;
                let arm0 = frame.start.orientation[i] * bubble.offset_m;
                merit -= lift.dot(&dx0);
                g.fixed_rows_mut::<3>(0).sub_assign(&lift);
                add_rotated_vector_potential(
                    &mut merit,
                    &mut g,
                    &mut h,
                    &lift,
                    &(q * bubble.offset_m),
                    &arm0,
                );
            }
            if inertial {
                let inv_dt2 = 1.0 / (dt_s * dt_s);
                let dx = x - frame.predicted.position_m[i];
                let mass = frame
                    .fluid
                    .as_ref()
                    .map_or(Matrix3::identity() * seg.mass_kg, |f| f.mass_world[i]);
                let m_dx = mass * dx * inv_dt2;
                merit += 0.5 * dx.dot(&m_dx);
                g.fixed_rows_mut::<3>(0).add_assign(&m_dx);
                h.fixed_view_mut::<3, 3>(0, 0).add_assign(&(mass * inv_dt2));
                let psi = log(&(q * frame.predicted.orientation[i].inverse()));
                let k = frame.inertia_world[i] * inv_dt2;
                add_rotation_term(&mut merit, &mut g, &mut h, &psi, quadratic(&k, &psi));
                if let (Some(ff), Some(fluid)) = (&frame.fluid, loads.fluid) {
                    let r0 = &ff.start_rotation[i];
                    let drag = &fluid.pieces[i].drag;
                    let (value, grad, hess) = dissipation(
                        r0,
                        &dx0,
                        dt_s,
                        &drag.linear_n_s_per_m,
                        &drag.quadratic_n_s2_per_m2,
                    );
                    merit += value;
                    g.fixed_rows_mut::<3>(0).add_assign(&grad);
                    h.fixed_view_mut::<3, 3>(0, 0).add_assign(&hess);
                    let chi = log(&(q * frame.start.orientation[i].inverse()));
                    let term = dissipation(
                        r0,
                        &chi,
                        dt_s,
                        &drag.angular_linear_n_m_s,
                        &drag.angular_quadratic_n_m_s2,
                    );
                    add_rotation_term(&mut merit, &mut g, &mut h, &chi, term);
                }
            }
            if derivatives {
                self.grad[i] += g;
                self.tree.diag[i] += h;
            }
        }
        for ((joint, params), spring) in body.joints.iter().zip(&mech.joints).zip(&frame.springs) {
            let (p, c) = joint_frames(joint, params, config);
            let eval = evaluate_joint(spring, &p, &c, derivatives);
            merit += eval.energy_j;
            if derivatives {
                self.grad[joint.child] += eval.grad_child;
                self.tree.diag[joint.child] += eval.h_cc;
                if let Some(pb) = joint.parent_body() {
                    self.grad[pb] += eval.grad_parent;
                    self.tree.diag[pb] += eval.h_pp;
                    self.tree.coupling[joint.child] += eval.h_cp;
                }
            }
        }
        if let Some(contact) = &loads.contact {
            for point in contact.points {
                let term = point.evaluate(
                    &contact.law,
                    &config.position_m,
                    &config.orientation,
                    &frame.start.position_m,
                    &frame.start.orientation,
                    dt_s,
                    derivatives,
                );
                merit += term.energy_j;
                if derivatives {
                    self.grad[point.piece] += term.grad_a;
                    self.tree.diag[point.piece] += term.hess_a;
                    if let Some(b) = point.partner_piece() {
                        self.grad[b] += term.grad_b;
                        self.tree.diag[b] += term.hess_b;
                    }
                }
            }
        }
        merit
    }

    /// Newton direction H p = −∇Φ into `self.direction`, shifting the diagonal until H
    /// is positive definite. Returns whether a shift was needed.
    fn newton_direction(&mut self) -> bool {
        let negate = |direction: &mut [Vector6<f64>], grad: &[Vector6<f64>]| {
            for (p, g) in direction.iter_mut().zip(grad) {
                *p = -g;
            }
        };
        negate(&mut self.direction, &self.grad);
        if self.tree.solve(&mut self.direction).is_ok() {
            return false;
        }
        // Shift scale per DOF kind: the mean diagonal of translations and of rotations.
        let n = self.tree.diag.len() as f64;
        let mut scale = [0.0; 6];
        for block in &self.tree.diag {
            for (k, s) in scale.iter_mut().enumerate() {
                *s += block[(k, k)].abs() / n;
            }
        }
        let mut factor = 1e-8;
        loop {
            let shift: [f64; 6] = std::array::from_fn(|k| factor * scale[k].max(f64::MIN_POSITIVE));
            self.tree.add_diagonal(&shift);
            negate(&mut self.direction, &self.grad);
            if self.tree.solve(&mut self.direction).is_ok() {
                return true;
            }
            factor *= 10.0;
        }
    }
}

/// A term of Φ in ψ = log(R R_refᵀ): (value, gradient in ψ, Hessian in ψ).
type RotationTerm = (f64, Vector3<f64>, Matrix3<f64>);

/// ½ ψᵀ K ψ.
fn quadratic(k: &Matrix3<f64>, psi: &Vector3<f64>) -> RotationTerm {
    let k_psi = k * psi;
    (0.5 * psi.dot(&k_psi), k_psi, *k)
}

/// Add a term of ψ = log(R R_refᵀ) to Φ: its exact gradient J_l⁻ᵀ(ψ) ∂ψ and the
/// Gauss–Newton Hessian J_l⁻ᵀ ∂²ψ J_l⁻¹ in the world rotation increment.
fn add_rotation_term(
    merit: &mut f64,
    g: &mut Vector6<f64>,
    h: &mut Matrix6<f64>,
    psi: &Vector3<f64>,
    (value, grad, hess): RotationTerm,
) {
    *merit += value;
    let jl_inv = left_jacobian_inverse(psi);
    g.fixed_rows_mut::<3>(3)
        .add_assign(&(jl_inv.transpose() * grad));
    h.fixed_view_mut::<3, 3>(3, 3)
        .add_assign(&(jl_inv.transpose() * hess * jl_inv));
}

/// Add −a·(r − r₀) for a constant world vector `a` and a vector `r` turning with the
/// piece (r₀ at the step start): magnetic −B·m, or a point force on a lever arm.
fn add_rotated_vector_potential(
    merit: &mut f64,
    g: &mut Vector6<f64>,
    h: &mut Matrix6<f64>,
    a: &Vector3<f64>,
    r: &Vector3<f64>,
    r0: &Vector3<f64>,
) {
    *merit -= a.dot(&(r - r0));
    g.fixed_rows_mut::<3>(3).sub_assign(&r.cross(a));
    h.fixed_view_mut::<3, 3>(3, 3)
        .sub_assign(&rotated_vector_hessian(a, r));
}

/// Drag dissipation over a step, dt Σ_k [½ c_k u_k² + ⅓ q_k |u_k|³] with u = R₀ᵀ d / dt
/// (the step's mean velocity in the frozen piece frame), with its exact gradient
/// R₀ (c u + q |u| u) and Hessian R₀ diag((c + 2 q |u|)/dt) R₀ᵀ in d.
fn dissipation(
    r0: &Matrix3<f64>,
    d: &Vector3<f64>,
    dt_s: f64,
    c: &Vector3<f64>,
    q: &Vector3<f64>,
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let u = r0.transpose() * d / dt_s;
    let mut value = 0.0;
    let mut force = Vector3::zeros();
    let mut stiffness = Vector3::zeros();
    for k in 0..3 {
        let a = u[k].abs();
        value += dt_s * (0.5 * c[k] + q[k] * a / 3.0) * u[k] * u[k];
        force[k] = (c[k] + q[k] * a) * u[k];
        stiffness[k] = (c[k] + 2.0 * q[k] * a) / dt_s;
    }
    (
        value,
        r0 * force,
        r0 * Matrix3::from_diagonal(&stiffness) * r0.transpose(),
    )
}

/// World frames of both sides of a joint.
fn joint_frames(
    joint: &super::body::Joint,
    params: &JointParams,
    config: &Configuration,
) -> (ParentFrame, ChildFrame) {
    let parent = match &joint.parent {
        Attachment::World { position_m, frame } => ParentFrame {
            point_m: *position_m,
            frame: *frame,
            arm_m: Vector3::zeros(),
        },
        Attachment::SegmentTip(p) => {
            let arm = config.orientation[*p] * params.parent_offset_m;
            ParentFrame {
                point_m: config.position_m[*p] + arm,
                frame: config.orientation[*p],
                arm_m: arm,
            }
        }
        Attachment::Rigid { body, frame, .. } => {
            let arm = config.orientation[*body] * params.parent_offset_m;
            ParentFrame {
                point_m: config.position_m[*body] + arm,
                frame: config.orientation[*body] * frame,
                arm_m: arm,
            }
        }
    };
    let q = config.orientation[joint.child];
    let arm = q * params.child_offset_m;
    let child = ChildFrame {
        point_m: config.position_m[joint.child] + arm,
        orientation: q,
        arm_m: arm,
    };
    (parent, child)
}

/// trial = config ⊕ α·direction.
fn apply(
    config: &Configuration,
    direction: &[Vector6<f64>],
    alpha: f64,
    trial: &mut Configuration,
) {
    for (i, p) in direction.iter().enumerate() {
        trial.position_m[i] = config.position_m[i] + alpha * p.fixed_rows::<3>(0);
        let q = exp(&(alpha * p.fixed_rows::<3>(3))) * config.orientation[i];
        // Renormalise so that rounding does not accumulate over millions of steps.
        trial.orientation[i] = UnitQuaternion::new_normalize(q.into_inner());
    }
}

use std::ops::{AddAssign, SubAssign};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drag_dissipation_derivatives_match_finite_differences() {
        let r0 = exp(&Vector3::new(0.4, -0.7, 1.1))
            .to_rotation_matrix()
            .into_inner();
        let (c, q, dt) = (
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(50.0, 0.0, 80.0),
            0.01,
        );
        // Mixed signs, so every axis and both branches of |u| are exercised.
        let d = r0 * Vector3::new(2e-3, -1e-3, 3e-3);
        let (_, grad, hess) = dissipation(&r0, &d, dt, &c, &q);
        let eps = 1e-8;
        for k in 0..3 {
            let e = Vector3::ith(k, eps);
            let (fp, gp, _) = dissipation(&r0, &(d + e), dt, &c, &q);
            let (fm, gm, _) = dissipation(&r0, &(d - e), dt, &c, &q);
            // Central differences: O(eps²) truncation against values of order 1e-3.
            assert!(((fp - fm) / (2.0 * eps) - grad[k]).abs() < 1e-9 * grad.norm());
            let column = (gp - gm) / (2.0 * eps);
            assert!((column - hess.column(k)).norm() < 1e-7 * hess.norm());
        }
    }
}
