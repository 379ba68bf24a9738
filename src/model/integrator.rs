//! Implicit (backward-Euler or BDF2) time step of the rod network, solved by Newton's
//! method.
//!
//! One step minimises the incremental potential
//! Φ(q) = ½|q ⊖ q̂|²_M / dt² + dt·D((q ⊖ qₙ)/dt) + U_elastic(q) + U_mag(q) + U_grav(q),
//! q̂ = qₙ ⊕ dt·vₙ, whose stationarity is M(vₙ₊₁ − vₙ)/dt = f(qₙ₊₁) − ∂D/∂v(vₙ₊₁):
//! backward Euler, unconditionally stable and dissipative. D is the convex dissipation
//! potential of the joint (Kelvin–Voigt) dampers and of the fluid drag; M includes the
//! fluid's added mass, frozen in the world frame at the step start ([`super::fluid`]).
//! BDF2 is the same minimisation with another start: (3qₙ₊₁ − 4qₙ + qₙ₋₁)/(2dt) = vₙ₊₁
//! and (3vₙ₊₁ − 4vₙ + vₙ₋₁)/(2dt) = aₙ₊₁ read qₙ₊₁ − q̃ = h vₙ₊₁, vₙ₊₁ − ṽ = h aₙ₊₁ with
//! h = 2dt/3, q̃ = qₙ + (qₙ − qₙ₋₁)/3 and ṽ = vₙ + (vₙ − vₙ₋₁)/3: a backward-Euler step of
//! length h from (q̃, ṽ) ([`Scheme::Bdf2`]); after a step of another length the 1/3 and
//! 2/3 are those of variable-step BDF2 ([`Bdf2Weights`]).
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
use std::borrow::Cow;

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

/// Time discretisation of an inertial step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// First order, L-stable, dissipates O(dt) of the motion's energy.
    BackwardEuler,
    /// Second order (BDF2, variable-step: a step may be up to
    /// [`MAX_BDF2_STEP_RATIO`] times the one before), A- and L-stable; a step falls back
    /// to backward Euler when the pairs in contact changed since the step before (a
    /// landing or a lift-off: BDF2's history does not hold across the velocity jump of
    /// an impact; [`Stepper::contact_event`] tells beforehand), on the first step, after
    /// a step more than that ratio shorter and after [`Stepper::forget_history`]. Pieces
    /// that stay in contact (a standing foot) keep BDF2.
    Bdf2,
}

impl std::fmt::Display for Scheme {
    /// The scene file's name of the scheme (`solver.integrator`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Scheme::BackwardEuler => "backward_euler",
            Scheme::Bdf2 => "bdf2",
        })
    }
}

/// Largest ratio of a BDF2 step to the step before: variable-step BDF2 is zero-stable
/// below 1 + √2 (Grigorieff 1983); 2 keeps a margin and lets a run return from
/// quarter steps to its step in two doublings.
pub const MAX_BDF2_STEP_RATIO: f64 = 2.0;

/// How a BDF2 step of dt is cut where the pairs pressing on a solid change (a landing
/// or a lift-off), as fractions of dt: backward Euler, first order, over a quarter step
/// only, then BDF2 over a quarter and a half, and the next step of dt at ratio 2. The
/// impact's first-order error, once per contact event, shrinks 16-fold for two more
/// solves of Newton on each such step ([`Stepper::contact_event`]).
pub const CONTACT_EVENT_SUBSTEPS: [f64; 3] = [0.25, 0.25, 0.5];

/// Weights of a variable-step BDF2 step of ω times the step before (Hairer, Nørsett &
/// Wanner I, §III.5): y₊ = yₙ + a (yₙ − yₙ₋₁) + h f(y₊) with a = ω²/(1+2ω) and
/// h = (1+ω)/(1+2ω)·dt; a = 1/3 and h = 2 dt/3 at equal steps.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bdf2Weights {
    /// a, dimensionless.
    extrapolation: f64,
    /// h / dt, dimensionless.
    step_fraction: f64,
}

impl Bdf2Weights {
    fn for_ratio(ratio: f64) -> Self {
        let denominator = 1.0 + 2.0 * ratio;
        Bdf2Weights {
            extrapolation: ratio * ratio / denominator,
            step_fraction: (1.0 + ratio) / denominator,
        }
    }
}

/// Newton controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Converged when every piece's Newton update, or the rest of the iteration that the
    /// contraction predicts, is below this, in rad and in units of the piece length.
    pub tolerance: f64,
    /// Iteration cap per step.
    pub max_iterations: usize,
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepStats {
    /// Newton iterations used.
    pub iterations: usize,
    /// Whether the tolerance was met: by the last update, or by the rest of the iteration
    /// that the contraction of the last two full updates predicts.
    pub converged: bool,
    /// Last scaled Newton update.
    pub update_norm: f64,
    /// Largest gradient entry of Φ at the last assembled iterate, N or N·m (NaN when Φ or
    /// its gradient was not finite).
    pub residual: f64,
    /// Whether a Levenberg–Marquardt shift was needed (indefinite Hessian).
    pub regularised: bool,
    /// Whether the step was BDF2 (false: backward Euler, or a quasi-static solve).
    pub second_order: bool,
}

impl StepStats {
    /// The stats of a step taken as the sub-steps `self` then `next`: iterations add
    /// up, it converged and was second order only if both were, the norms are the
    /// larger (NaN if either is).
    pub fn then(self, next: StepStats) -> StepStats {
        let larger = |a: f64, b: f64| {
            if a.is_nan() || b.is_nan() {
                f64::NAN
            } else {
                a.max(b)
            }
        };
        StepStats {
            iterations: self.iterations + next.iterations,
            converged: self.converged && next.converged,
            update_norm: larger(self.update_norm, next.update_norm),
            residual: larger(self.residual, next.residual),
            regularised: self.regularised || next.regularised,
            second_order: self.second_order && next.second_order,
        }
    }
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

/// Mechanical energy of a state under loads held constant, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// Kinetic: ½ Σ (vᵀ M v + ωᵀ I ω), with the fluid's added mass and inertia.
    pub kinetic_j: f64,
    /// Elastic: Σ over joints of ½ (θ − θ_r)ᵀ K_θ (θ − θ_r) + ½ (d − d_r)ᵀ K_d (d − d_r).
    pub elastic_j: f64,
    /// Potential of the uniform field and the net weight, −Σ (B·m + (m − ρ_f V) g·x),
    /// measured from x = 0 and m ⊥ B (eq. 4.4: U_mag = −m·B).
    pub potential_j: f64,
}

impl Energy {
    /// Kinetic + elastic + potential, J. Without contact, a run whose loads do not change
    /// conserves it up to the dissipation (dampers, drag, backward Euler's own).
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.elastic_j + self.potential_j
    }
}

/// The mechanical energy of `state` (contact and bubble terms left out).
pub fn energy(body: &Body, mech: &Mechanics, state: &BodyState, loads: &Loads) -> Energy {
    let config = &state.config;
    let mut e = Energy {
        kinetic_j: 0.0,
        elastic_j: 0.0,
        potential_j: 0.0,
    };
    for (i, seg) in body.segments.iter().enumerate() {
        let rotation = config.orientation[i].to_rotation_matrix().into_inner();
        let fluid = loads.fluid.map(|f| &f.pieces[i]);
        let in_world =
            |d: &Vector3<f64>| rotation * Matrix3::from_diagonal(d) * rotation.transpose();
        let (v, w) = (
            state.velocity_m_per_s[i],
            state.angular_velocity_rad_per_s[i],
        );
        let mut mass = Matrix3::identity() * seg.mass_kg;
        let mut inertia = in_world(&mech.inertia_body[i]);
        if let Some(f) = fluid {
            mass += in_world(&f.added_mass_kg);
            inertia += in_world(&f.added_inertia_kg_m2);
        }
        e.kinetic_j += 0.5 * (v.dot(&(mass * v)) + w.dot(&(inertia * w)));
        let displaced = fluid.map_or(0.0, |f| f.displaced_mass_kg);
        e.potential_j -= loads
            .field_t
            .dot(&(config.orientation[i] * seg.moment_body_am2))
            + (seg.mass_kg - displaced) * loads.gravity_m_per_s2.dot(&config.position_m[i]);
    }
    for (joint, params) in body.joints.iter().zip(&mech.joints) {
        let spring =
            JointSpring::with_damping(params, 0.0, 1.0, Vector3::zeros(), Vector3::zeros());
        let (p, c) = joint_frames(joint, params, config);
        e.elastic_j += evaluate_joint(&spring, &p, &c, false).energy_j;
    }
    e
}

/// Step-start data: predicted pose, frozen world inertia, damped joint springs.
struct StepFrame {
    /// Length of the equivalent backward-Euler step, s: dt, or 2dt/3 for BDF2 at equal
    /// steps.
    h_s: f64,
    /// Pose the step's displacement is measured from: qₙ, or BDF2's q̃.
    start: Configuration,
    predicted: Configuration,
    /// Each piece's inertial term: fixed over the step, so formed once, not at every
    /// assembly.
    inertia: Vec<InertialTerm>,
    /// Each piece's magnetic moment at `start`, A·m² (U_mag is measured from it).
    start_moment_am2: Vec<Vector3<f64>>,
    /// Fluid terms of an inertial step in a fluid; `None` costs nothing per step.
    fluid: Option<FluidFrame>,
    springs: Vec<JointSpring>,
}

/// A piece's inertial term ½ Δxᵀ M Δx/h² + ½ ψᵀ I ψ/h² over one step.
struct InertialTerm {
    /// Mass, with the fluid's added mass where there is one, kg (world frame).
    mass: Matrix3<f64>,
    /// M/h², kg/s².
    mass_hessian: Matrix3<f64>,
    /// I/h², the rotational inertia with the fluid's added inertia over h², kg·m²/s².
    rotational_hessian: Matrix3<f64>,
}

/// Fluid data frozen at the step start.
struct FluidFrame {
    /// Piece orientation at the step start (the frame drag is measured in).
    start_rotation: Vec<Matrix3<f64>>,
    /// Translational mass with the added mass, kg.
    mass_world: Vec<Matrix3<f64>>,
}

/// Hessian blocks of one piece–piece contact, kept apart from the tree.
#[derive(Debug, Clone, Copy)]
struct PairCoupling {
    a: usize,
    b: usize,
    h_aa: Matrix6<f64>,
    h_bb: Matrix6<f64>,
    h_ab: Matrix6<f64>,
}

/// Largest move of the Newton warm start away from the inertial prediction, in rad and
/// in piece lengths.
const WARM_START_LIMIT: f64 = 1e-2;

/// Linear (m/s) and angular (rad/s) velocity of every piece.
type Velocities = (Vec<Vector3<f64>>, Vec<Vector3<f64>>);

/// Reusable Newton workspace for one body.
#[derive(Debug, Clone)]
pub struct Stepper {
    /// Newton matrix with each piece–piece contact's coupling replaced by doubled diagonal
    /// blocks: with H ⪰ 0, [[A, B], [Bᵀ, C]] ≼ 2·diag(A, C), so it keeps the tree
    /// structure and bounds the exact matrix from above (the preconditioner of
    /// [`Stepper::newton_direction`]).
    tree: BlockTree,
    /// The piece–piece contacts of the last assembly (the off-tree part of the matrix).
    pairs: Vec<PairCoupling>,
    grad: Vec<Vector6<f64>>,
    /// Velocities (linear, angular) that the last inertial step started from: with the
    /// current ones they extrapolate the Newton start (a warm start only; Φ and its
    /// minimiser do not depend on it).
    previous_velocity: Option<Velocities>,
    /// Steps still to take on the plain prediction after [`Stepper::forget_history`].
    plain_steps: u8,
    scheme: Scheme,
    /// The state the last step started from, for BDF2.
    previous: Option<PreviousStep>,
}

/// What a [`Stepper`] carries from one step to the next: enough to take a step again
/// from where it started ([`Stepper::history`], [`Stepper::restore_history`]).
#[derive(Debug, Clone)]
pub struct StepperHistory {
    previous_velocity: Option<Velocities>,
    plain_steps: u8,
    previous: Option<PreviousStep>,
}

/// State at the start of the last step, and how it was taken.
#[derive(Debug, Clone)]
struct PreviousStep {
    state: BodyState,
    dt_s: f64,
    pressing: Vec<PressingPair>,
}

/// A piece pressing on a solid at a step start: the piece, and the partner piece
/// (`None` for a static solid).
type PressingPair = (usize, Option<usize>);

/// The distinct pairs that press (penetrate, so carry a normal force) at the step start,
/// in detection order (listed by piece, then partner).
fn pressing_pairs(contacts: &[ContactPoint]) -> Vec<PressingPair> {
    let mut pairs: Vec<PressingPair> = Vec::new();
    for c in contacts {
        let pair = (c.piece, c.partner_piece());
        if c.lagged_normal_force_n > 0.0 && !pairs.contains(&pair) {
            pairs.push(pair);
        }
    }
    pairs
}

impl Stepper {
    /// Workspace for `body`, stepping with `scheme`.
    pub fn new(body: &Body, scheme: Scheme) -> Self {
        let n = body.segments.len();
        Stepper {
            tree: BlockTree::new(body.parents()),
            pairs: Vec::new(),
            grad: vec![Vector6::zeros(); n],
            previous_velocity: None,
            plain_steps: 0,
            scheme,
            previous: None,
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
        // Only BDF2 compares them (backward Euler keeps no history).
        let pressing = if self.scheme == Scheme::Bdf2 {
            pressing_pairs(loads.contact.map_or(&[], |c| c.points))
        } else {
            Vec::new()
        };
        let previous = self.previous.take();
        let history = previous.as_ref().filter(|p| {
            self.scheme == Scheme::Bdf2
                && dynamics == Dynamics::Inertial
                && p.pressing == pressing
                && dt_s <= MAX_BDF2_STEP_RATIO * p.dt_s
        });
        let frame = self.step_frame(
            body,
            mech,
            damping_time_s,
            state,
            history.map(|p| (&p.state, Bdf2Weights::for_ratio(dt_s / p.dt_s))),
            loads,
            dt_s,
            dynamics,
        );
        let h_s = frame.h_s;
        let mut config = self.newton_start(&frame, state, &mech.length_m, dt_s, dynamics);
        let mut stats = StepStats {
            iterations: 0,
            converged: false,
            update_norm: f64::INFINITY,
            residual: f64::INFINITY,
            regularised: false,
            second_order: history.is_some(),
        };
        let mut trial = config.clone();
        // The Newton update of each iteration, in one buffer for the whole step.
        let mut direction = vec![Vector6::zeros(); config.position_m.len()];
        // Whether `self.grad`/`self.tree` already hold the derivatives at `config` (an
        // accepted full Newton step assembled them while measuring its merit).
        let mut assembled = None;
        // The last full Newton update, for the contraction estimate.
        let mut previous_full_norm: Option<f64> = None;
        for iteration in 1..=settings.max_iterations {
            stats.iterations = iteration;
            let merit = match assembled.take() {
                Some(merit) => merit,
                None => self.assemble(body, mech, &frame, &config, loads, dynamics, true),
            };
            stats.residual = self.grad.iter().map(|g| g.amax()).fold(0.0, f64::max);
            if !(merit.is_finite() && stats.residual.is_finite()) {
                // Φ or its gradient overflowed: no Newton step is defined. Keep the last
                // finite iterate and report the residual (the caller stops the run).
                stats.residual = f64::NAN;
                break;
            }
            let Some(shifted) = self.newton_direction(&mut direction) else {
                stats.update_norm = f64::NAN;
                break;
            };
            stats.regularised |= shifted;
            let slope: f64 = self
                .grad
                .iter()
                .zip(&direction)
                .map(|(g, p)| g.dot(p))
                .sum();
            let full_norm = direction
                .iter()
                .zip(&mech.length_m)
                .map(|(p, len)| {
                    let dx = p.fixed_rows::<3>(0).norm() / len;
                    let dphi = p.fixed_rows::<3>(3).norm();
                    dx.max(dphi)
                })
                .fold(0.0, f64::max);
            // This update is the last if it meets the tolerance, or if the one after it
            // would: with the contraction θ = |Δₖ|/|Δₖ₋₁| of two full updates, the rest of
            // the iteration is about θ/(1 − θ)|Δₖ| (the stopping rule of Hairer & Wanner,
            // Solving ODEs II §IV.8). Near the solution Newton converges quadratically, so
            // θ is small and the step is done one solve early.
            let last = full_norm <= settings.tolerance
                || previous_full_norm.is_some_and(|previous| {
                    let theta = full_norm / previous;
                    theta < 1.0 && theta / (1.0 - theta) * full_norm <= settings.tolerance
                });
            // Once the predicted decrease is at rounding level of Φ, or the update is the
            // last (Newton is then in its quadratic range, where the full step is the
            // descent a line search would accept), take the full Newton step without
            // measuring Φ there.
            let (alpha, stalled) = if -slope <= 1e-13 * (merit.abs() + f64::MIN_POSITIVE) || last {
                apply(&config, &direction, 1.0, &mut trial);
                (1.0, false)
            } else {
                match self.line_search(
                    body, mech, &frame, loads, dynamics, &config, &direction, merit, slope,
                    &mut trial,
                ) {
                    LineStep::Accepted { alpha, merit } => {
                        assembled = merit;
                        (alpha, false)
                    }
                    LineStep::Stalled { alpha } => (alpha, true),
                }
            };
            std::mem::swap(&mut config, &mut trial);
            stats.update_norm = alpha * full_norm;
            if stalled {
                // No decrease of Φ down to α = 1e-10: the update is small only because α
                // is, so the step ends here without having converged.
                break;
            }
            if stats.update_norm <= settings.tolerance || (last && alpha == 1.0) {
                stats.converged = true;
                break;
            }
            previous_full_norm = (alpha == 1.0).then_some(full_norm);
        }
        // BDF2 keeps the state this step started from (reusing the last one's storage).
        let started = (self.scheme == Scheme::Bdf2).then(|| {
            let mut started = previous.map_or_else(|| state.clone(), |p| p.state);
            started.clone_from(state);
            started
        });
        if dynamics == Dynamics::Inertial {
            for i in 0..config.position_m.len() {
                state.velocity_m_per_s[i] =
                    (config.position_m[i] - frame.start.position_m[i]) / h_s;
                state.angular_velocity_rad_per_s[i] =
                    log(&(config.orientation[i] * frame.start.orientation[i].inverse())) / h_s;
            }
        }
        state.config = config;
        self.previous = started
            .filter(|_| self.plain_steps == 0)
            .map(|state| PreviousStep {
                state,
                dt_s,
                pressing,
            });
        stats
    }

    /// Whether a BDF2 step from here under `contacts` would fall back to backward Euler
    /// because the pairs pressing on a solid changed since the step before (a landing or
    /// a lift-off), not for want of a history.
    pub fn contact_event(&self, contacts: &[ContactPoint]) -> bool {
        self.scheme == Scheme::Bdf2
            && self
                .previous
                .as_ref()
                .is_some_and(|p| p.pressing != pressing_pairs(contacts))
    }

    /// Its history as it stands before a step.
    pub fn history(&self) -> StepperHistory {
        StepperHistory {
            previous_velocity: self.previous_velocity.clone(),
            plain_steps: self.plain_steps,
            previous: self.previous.clone(),
        }
    }

    /// Put back a history taken by [`Stepper::history`], so the step after it is taken
    /// again from the same start.
    pub fn restore_history(&mut self, history: StepperHistory) {
        self.previous_velocity = history.previous_velocity;
        self.plain_steps = history.plain_steps;
        self.previous = history.previous;
    }

    /// The time discretisation this stepper uses.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// Start the velocity history anew (the loads changed, e.g. a command): the next two
    /// steps start Newton from the plain prediction and are backward Euler, so the
    /// extrapolation and BDF2 only ever use states of steps taken under the new loads. A
    /// body at rest carries rounding-level velocities that differ with how long it
    /// rested; without this they would enter the first extrapolation after the change,
    /// and the same command would act differently (in the last bits) depending on when
    /// it arrived.
    pub fn forget_history(&mut self) {
        self.previous_velocity = None;
        self.previous = None;
        self.plain_steps = 2;
    }

    /// Where Newton starts: for an inertial step, the pose reached with the velocity
    /// extrapolated linearly from the last two steps' starts, vₙ + (vₙ − vₙ₋₁) (the
    /// inertial prediction q̂ = qₙ ⊕ dt·vₙ is off by dt²·aₙ, this by O(dt³)); the
    /// prediction itself on the first step and for quasi-static solves. Touching bodies
    /// use it too: stick–slip makes their acceleration jump between steps, but the
    /// shipped walker still saves 0.11 of its 3.08 Newton iterations per step, and its
    /// trajectory does not depend on where Newton starts (the same 60 s travel to the µm
    /// from either start, as at tolerances 1e-9 to 1e-12).
    fn newton_start(
        &mut self,
        frame: &StepFrame,
        state: &BodyState,
        length_m: &[f64],
        dt_s: f64,
        dynamics: Dynamics,
    ) -> Configuration {
        if dynamics != Dynamics::Inertial {
            self.previous_velocity = None;
            return frame.predicted.clone();
        }
        if self.plain_steps > 0 {
            self.plain_steps -= 1;
            // The step right after the change starts from velocities of before it.
            self.previous_velocity = (self.plain_steps == 0).then(|| {
                (
                    state.velocity_m_per_s.clone(),
                    state.angular_velocity_rad_per_s.clone(),
                )
            });
            return frame.predicted.clone();
        }
        let (v, w) = (&state.velocity_m_per_s, &state.angular_velocity_rad_per_s);
        // The extrapolation moves every piece by dt·(vₙ − vₙ₋₁) from the prediction; on a
        // non-convex step (a large dt, a body far from equilibrium) a large move could
        // lead Newton to another stationary point of Φ, so it is used only while that
        // move is small (the inertial prediction is then already close).
        let small = |(v0, w0): &Velocities| {
            (0..v.len()).all(|i| {
                dt_s * (v[i] - v0[i]).norm() <= WARM_START_LIMIT * length_m[i]
                    && dt_s * (w[i] - w0[i]).norm() <= WARM_START_LIMIT
            })
        };
        let start = match &self.previous_velocity {
            Some(previous) if previous.0.len() == v.len() && small(previous) => {
                let (v0, w0) = previous;
                Configuration {
                    position_m: (0..v.len())
                        .map(|i| state.config.position_m[i] + dt_s * (2.0 * v[i] - v0[i]))
                        .collect(),
                    orientation: (0..v.len())
                        .map(|i| exp(&(dt_s * (2.0 * w[i] - w0[i]))) * state.config.orientation[i])
                        .collect(),
                }
            }
            _ => frame.predicted.clone(),
        };
        self.previous_velocity = Some((v.clone(), w.clone()));
        start
    }

    /// The frame of a step from `state`; with `before` (the state one step earlier, and
    /// the weights of this step's length against that one's) a BDF2 step, otherwise
    /// backward Euler. BDF2 freezes the drag frames and
    /// the added mass at the predicted end pose (at the start they would be O(dt) off and
    /// cost the second order) and damps the joints from the extrapolated strain
    /// εₙ + a (εₙ − εₙ₋₁) ((4εₙ − εₙ₋₁)/3 at equal steps), not the strain of q̃, which
    /// differs by O(dt²).
    #[allow(clippy::too_many_arguments)]
    fn step_frame(
        &self,
        body: &Body,
        mech: &Mechanics,
        damping_time_s: f64,
        state: &BodyState,
        before: Option<(&BodyState, Bdf2Weights)>,
        loads: &Loads,
        dt_s: f64,
        dynamics: Dynamics,
    ) -> StepFrame {
        let n = state.config.position_m.len();
        let inertial = dynamics == Dynamics::Inertial;
        let (start, v, w, h_s) = match before {
            Some((b, weights)) => {
                let a = weights.extrapolation;
                let extrapolate = |now: &Vector3<f64>, then: &Vector3<f64>| now + a * (now - then);
                let (c, c0) = (&state.config, &b.config);
                let start = Configuration {
                    position_m: (0..n)
                        .map(|i| extrapolate(&c.position_m[i], &c0.position_m[i]))
                        .collect(),
                    orientation: (0..n)
                        .map(|i| {
                            let back = log(&(c.orientation[i] * c0.orientation[i].inverse()));
                            exp(&(a * back)) * c.orientation[i]
                        })
                        .collect(),
                };
                let v = (0..n)
                    .map(|i| extrapolate(&state.velocity_m_per_s[i], &b.velocity_m_per_s[i]))
                    .collect();
                let w = (0..n)
                    .map(|i| {
                        extrapolate(
                            &state.angular_velocity_rad_per_s[i],
                            &b.angular_velocity_rad_per_s[i],
                        )
                    })
                    .collect();
                (
                    start,
                    Cow::Owned(v),
                    Cow::Owned(w),
                    weights.step_fraction * dt_s,
                )
            }
            None => (
                state.config.clone(),
                Cow::Borrowed(&state.velocity_m_per_s),
                Cow::Borrowed(&state.angular_velocity_rad_per_s),
                dt_s,
            ),
        };
        let predicted = if inertial {
            Configuration {
                position_m: (0..n).map(|i| start.position_m[i] + h_s * v[i]).collect(),
                orientation: (0..n)
                    .map(|i| exp(&(h_s * w[i])) * start.orientation[i])
                    .collect(),
            }
        } else {
            start.clone()
        };
        let frozen = if before.is_some() { &predicted } else { &start };
        let rotation: Vec<Matrix3<f64>> = frozen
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
        let inv_h2 = 1.0 / (h_s * h_s);
        let inertia = body
            .segments
            .iter()
            .zip(&inertia_world)
            .enumerate()
            .map(|(i, (seg, rotational))| {
                let mass = fluid
                    .as_ref()
                    .map_or(Matrix3::identity() * seg.mass_kg, |f| f.mass_world[i]);
                InertialTerm {
                    mass,
                    mass_hessian: mass * inv_h2,
                    rotational_hessian: rotational * inv_h2,
                }
            })
            .collect();
        let start_moment_am2 = body
            .segments
            .iter()
            .zip(&start.orientation)
            .map(|(seg, q)| q * seg.moment_body_am2)
            .collect();
        let damping = if inertial { damping_time_s } else { 0.0 };
        let strain = |joint, params, config| {
            let (p, c) = joint_frames(joint, params, config);
            joint_strain(&p, &c)
        };
        let springs = body
            .joints
            .iter()
            .zip(&mech.joints)
            .map(|(joint, params)| {
                let (theta_n, gap_n) = strain(joint, params, &state.config);
                let (theta_n, gap_n) = match before {
                    Some((b, weights)) => {
                        let a = weights.extrapolation;
                        let (theta_0, gap_0) = strain(joint, params, &b.config);
                        (
                            theta_n + a * (theta_n - theta_0),
                            gap_n + a * (gap_n - gap_0),
                        )
                    }
                    None => (theta_n, gap_n),
                };
                JointSpring::with_damping(params, damping, h_s, theta_n, gap_n)
            })
            .collect();
        StepFrame {
            h_s,
            start,
            predicted,
            inertia,
            start_moment_am2,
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
        dynamics: Dynamics,
        derivatives: bool,
    ) -> f64 {
        if derivatives {
            self.tree.clear_coupling();
            self.pairs.clear();
        }
        let mut merit = 0.0;
        let inertial = dynamics == Dynamics::Inertial;
        let dt_s = frame.h_s;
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
                &frame.start_moment_am2[i],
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
                let inertia = &frame.inertia[i];
                let m_dx = inertia.mass * dx * inv_dt2;
                merit += 0.5 * dx.dot(&m_dx);
                g.fixed_rows_mut::<3>(0).add_assign(&m_dx);
                h.fixed_view_mut::<3, 3>(0, 0)
                    .add_assign(&inertia.mass_hessian);
                let psi = log(&(q * frame.predicted.orientation[i].inverse()));
                add_rotation_term(
                    &mut merit,
                    &mut g,
                    &mut h,
                    &psi,
                    quadratic(&inertia.rotational_hessian, &psi),
                    derivatives,
                );
                if let (Some(ff), Some(fluid)) = (&frame.fluid, loads.fluid) {
                    let r0 = &ff.start_rotation[i];
                    let drag = &fluid.pieces[i].drag;
                    let (value, grad, hess) = dissipation(
                        r0,
                        &dx0,
                        dt_s,
                        &drag.linear_n_s_per_m,
                        &drag.quadratic_n_s2_per_m2,
                        derivatives,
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
                        derivatives,
                    );
                    add_rotation_term(&mut merit, &mut g, &mut h, &chi, term, derivatives);
                }
            }
            if derivatives {
                // The piece's own terms come first, as sums and differences started from
                // +0 (hence never −0): setting them equals adding them to zeros, to the bit.
                self.grad[i] = g;
                self.tree.diag[i] = h;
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
                    let a = point.piece;
                    self.grad[a] += term.grad_a;
                    match point.partner_piece() {
                        None => self.tree.diag[a] += term.hess_a,
                        Some(b) => {
                            self.grad[b] += term.grad_b;
                            self.tree.diag[a] += 2.0 * term.hess_a;
                            self.tree.diag[b] += 2.0 * term.hess_b;
                            self.pairs.push(PairCoupling {
                                a,
                                b,
                                h_aa: term.hess_a,
                                h_bb: term.hess_b,
                                h_ab: term.hess_ab,
                            });
                        }
                    }
                }
            }
        }
        merit
    }

    /// Step length α along `direction` from `config` (Φ = `merit`, dΦ/dα = `slope` < 0
    /// there), with `trial` left at config ⊕ α·direction. The full step is taken when it
    /// decreases Φ enough (Armijo, 1e-4). Otherwise Φ has its minimum along the line
    /// inside the step, typically where a contact's slip crosses the narrow stick zone
    /// of its friction (the Huber kink), along which Newton's model has no curvature in
    /// the sliding branch. The search brackets the root of dΦ/dα = ∇Φ·p (exact: the
    /// orientations move along one-parameter rotations) by regula falsi (Illinois)
    /// until |dΦ/dα| ≤ ½|slope| with Armijo's decrease (strong Wolfe), which puts the
    /// iterate near that zone instead of far short of it or past it, where halving left
    /// Newton zigzagging across the kink for tens of iterations. Halving stands in where
    /// no bracket forms. Before the regula falsi, the search tries the kinks themselves
    /// ([`friction_kinks`]), where the root most often is. Trials are assembled with
    /// derivatives; an accepted step carries Φ at α when `self.grad`/`self.tree` hold its
    /// derivatives.
    #[allow(clippy::too_many_arguments)]
    fn line_search(
        &mut self,
        body: &Body,
        mech: &Mechanics,
        frame: &StepFrame,
        loads: &Loads,
        dynamics: Dynamics,
        config: &Configuration,
        direction: &[Vector6<f64>],
        merit: f64,
        slope: f64,
        trial: &mut Configuration,
    ) -> LineStep {
        let evaluate = |this: &mut Self, alpha: f64, trial: &mut Configuration| {
            apply(config, direction, alpha, trial);
            let value = this.assemble(body, mech, frame, trial, loads, dynamics, true);
            let derivative: f64 = this.grad.iter().zip(direction).map(|(g, p)| g.dot(p)).sum();
            (value, derivative)
        };
        let armijo = |alpha: f64, value: f64| value <= merit + 1e-4 * alpha * slope;
        let (value, derivative) = evaluate(self, 1.0, trial);
        let accepted = |alpha: f64, merit: f64| LineStep::Accepted {
            alpha,
            merit: Some(merit),
        };
        if armijo(1.0, value) {
            return accepted(1.0, value);
        }
        // Bracket [lo, hi] of the root of dΦ/dα: negative at lo, positive at hi.
        let (mut lo, mut d_lo) = (0.0, slope);
        let (mut hi, mut d_hi) = (1.0, derivative);
        // Whether the last trial replaced hi (Some(true)) or lo (Some(false)).
        let mut moved_hi = None;
        if d_hi > 0.0 && value.is_finite() {
            // The kink is where a contact's slip passes its stick zone: try those first.
            for alpha in friction_kinks(loads, &frame.start, config, trial) {
                if alpha <= lo || alpha >= hi {
                    continue;
                }
                let (value, derivative) = evaluate(self, alpha, trial);
                let decreased = armijo(alpha, value);
                if decreased && derivative.abs() <= 0.5 * slope.abs() {
                    return accepted(alpha, value);
                }
                if derivative > 0.0 || !decreased {
                    (hi, d_hi) = (alpha, derivative.max(f64::MIN_POSITIVE));
                    break;
                }
                (lo, d_lo) = (alpha, derivative);
            }
            for _ in 0..20 {
                let width = hi - lo;
                let secant = lo - d_lo * width / (d_hi - d_lo);
                let alpha = secant.clamp(lo + 0.01 * width, hi - 0.01 * width);
                let (value, derivative) = evaluate(self, alpha, trial);
                let decreased = armijo(alpha, value);
                if decreased && derivative.abs() <= 0.5 * slope.abs() {
                    return accepted(alpha, value);
                }
                // Illinois: the end kept twice running has its derivative halved, so the
                // secant does not stall against it (dΦ/dα is kinked inside the bracket).
                let replace_hi = derivative > 0.0 || !decreased;
                if replace_hi {
                    (hi, d_hi) = (alpha, derivative.max(f64::MIN_POSITIVE));
                } else {
                    (lo, d_lo) = (alpha, derivative);
                }
                match (moved_hi, replace_hi) {
                    (Some(true), true) => d_lo *= 0.5,
                    (Some(false), false) => d_hi *= 0.5,
                    _ => {}
                }
                moved_hi = Some(replace_hi);
            }
            if lo > 0.0 {
                let (value, _) = evaluate(self, lo, trial);
                return accepted(lo, value);
            }
        }
        let mut alpha = 0.5;
        loop {
            apply(config, direction, alpha, trial);
            let value = self.assemble(body, mech, frame, trial, loads, dynamics, false);
            if armijo(alpha, value) {
                return LineStep::Accepted { alpha, merit: None };
            }
            if alpha < 1e-10 {
                return LineStep::Stalled { alpha };
            }
            alpha *= 0.5;
        }
    }

    /// The Newton direction p of H p = −∇Φ, and whether H needed a shift. Without
    /// piece–piece contacts H is the tree matrix, solved directly. With them, conjugate
    /// gradients on the exact H, preconditioned by the tree bound P ≽ H: P − H is a sum of
    /// one rank-3 term per contact, so CG ends in at most 3·contacts + 1 iterations (in exact
    /// arithmetic). The bound alone (the first CG iterate) would move two pieces held
    /// together by a stiff contact by only m/(m + 2k) of their common Newton step, which
    /// stalls Newton on a curled, self-touching sheet. If H is not positive along a CG
    /// direction (an indefinite step) the last iterate is kept, a descent direction.
    /// p is written to `direction`; `None` when no shift makes P positive definite.
    fn newton_direction(&mut self, direction: &mut [Vector6<f64>]) -> Option<bool> {
        let shifted = self.factorize_regularised()?;
        direction
            .iter_mut()
            .zip(&self.grad)
            .for_each(|(p, g)| *p = -g);
        self.tree.solve_factored(direction);
        if self.pairs.is_empty() {
            return Some(shifted);
        }
        let dot = |u: &[Vector6<f64>], v: &[Vector6<f64>]| -> f64 {
            u.iter().zip(v).map(|(a, b)| a.dot(b)).sum()
        };
        // The bound's step stays in `direction` unless CG takes a step.
        let mut z = direction.to_vec();
        let mut x = vec![Vector6::zeros(); z.len()];
        let mut accepted = 0;
        let mut r: Vec<Vector6<f64>> = self.grad.iter().map(|g| -g).collect();
        let mut d = z.clone();
        let mut rz = dot(&r, &z);
        let rz0 = rz;
        let mut hd = vec![Vector6::zeros(); x.len()];
        for _ in 0..=3 * self.pairs.len() {
            self.multiply_exact(&d, &mut hd);
            let curvature = dot(&d, &hd);
            // Not positive (or NaN): H is not positive definite along d.
            if curvature.is_nan() || curvature <= 0.0 {
                break;
            }
            let step = rz / curvature;
            accepted += 1;
            x.iter_mut().zip(&d).for_each(|(x, d)| *x += step * d);
            r.iter_mut().zip(&hd).for_each(|(r, hd)| *r -= step * hd);
            z.copy_from_slice(&r);
            // The factorisation of P above (with its shift) serves every iteration.
            self.tree.solve_factored(&mut z);
            let rz_next = dot(&r, &z);
            // Residual 1e-12 of the first in the P⁻¹ norm (1e-6 in norm): far below the
            // Newton tolerance on the update, so Newton keeps its quadratic rate.
            if rz_next <= 1e-12 * rz0 {
                break;
            }
            let beta = rz_next / rz;
            d.iter_mut().zip(&z).for_each(|(d, z)| *d = z + beta * *d);
            rz = rz_next;
        }
        // H not positive along the very first direction: keep the bound's step.
        if accepted > 0 {
            direction.copy_from_slice(&x);
        }
        Some(shifted)
    }

    /// y = H x for the exact Newton matrix: the tree P less the pair contacts' doubling
    /// plus their coupling blocks.
    fn multiply_exact(&self, x: &[Vector6<f64>], y: &mut [Vector6<f64>]) {
        self.tree.multiply(x, y);
        for p in &self.pairs {
            y[p.a] += p.h_ab * x[p.b] - p.h_aa * x[p.a];
            y[p.b] += p.h_ab.transpose() * x[p.a] - p.h_bb * x[p.b];
        }
    }

    /// Factorise H for [`BlockTree::solve_factored`], shifting the diagonal until H is
    /// positive definite. Returns whether a shift was needed, or `None` when no shift up
    /// to 1e12 times the mean diagonal makes H positive definite (only a non-finite H
    /// does that).
    fn factorize_regularised(&mut self) -> Option<bool> {
        if self.tree.factorize().is_ok() {
            return Some(false);
        }
        // Shift scale per DOF kind: the mean diagonal of translations and of rotations.
        let n = self.tree.diag.len() as f64;
        let mut scale = [0.0; 6];
        for block in &self.tree.diag {
            for (k, s) in scale.iter_mut().enumerate() {
                *s += block[(k, k)].abs() / n;
            }
        }
        // The shifts accumulate: after k tries the diagonal has grown by ≈ 1.1·10^(k−9)
        // times its mean, so a finite H is positive definite long before 1e12.
        let mut factor = 1e-8;
        while factor <= 1e12 {
            let shift: [f64; 6] = std::array::from_fn(|k| factor * scale[k].max(f64::MIN_POSITIVE));
            self.tree.add_diagonal(&shift);
            if self.tree.factorize().is_ok() {
                return Some(true);
            }
            factor *= 10.0;
        }
        None
    }
}

/// Outcome of a line search.
enum LineStep {
    /// Φ decreased enough at α; `merit` is Φ there when the assembly holds its
    /// derivatives.
    Accepted { alpha: f64, merit: Option<f64> },
    /// No α down to 1e-10 decreased Φ (the direction is not one of descent to rounding).
    Stalled { alpha: f64 },
}

/// A term of Φ in ψ = log(R R_refᵀ): (value, gradient in ψ, Hessian in ψ).
type RotationTerm = (f64, Vector3<f64>, Matrix3<f64>);

/// ½ ψᵀ K ψ.
fn quadratic(k: &Matrix3<f64>, psi: &Vector3<f64>) -> RotationTerm {
    let k_psi = k * psi;
    (0.5 * psi.dot(&k_psi), k_psi, *k)
}

/// Add a term of ψ = log(R R_refᵀ) to Φ and, with `derivatives`, its exact gradient
/// J_l⁻ᵀ(ψ) ∂ψ and the Gauss–Newton Hessian J_l⁻ᵀ ∂²ψ J_l⁻¹ in the world rotation
/// increment.
fn add_rotation_term(
    merit: &mut f64,
    g: &mut Vector6<f64>,
    h: &mut Matrix6<f64>,
    psi: &Vector3<f64>,
    (value, grad, hess): RotationTerm,
    derivatives: bool,
) {
    *merit += value;
    if !derivatives {
        return;
    }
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
/// (the step's mean velocity in the frozen piece frame), with (if `derivatives`, else
/// zeros) its exact gradient R₀ (c u + q |u| u) and Hessian R₀ diag((c + 2 q |u|)/dt) R₀ᵀ
/// in d.
fn dissipation(
    r0: &Matrix3<f64>,
    d: &Vector3<f64>,
    dt_s: f64,
    c: &Vector3<f64>,
    q: &Vector3<f64>,
    derivatives: bool,
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let u = r0.transpose() * d / dt_s;
    let value = (0..3)
        .map(|k| dt_s * (0.5 * c[k] + q[k] * u[k].abs() / 3.0) * u[k] * u[k])
        .sum();
    if !derivatives {
        return (value, Vector3::zeros(), Matrix3::zeros());
    }
    let mut force = Vector3::zeros();
    let mut stiffness = Vector3::zeros();
    for k in 0..3 {
        let a = u[k].abs();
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

/// Step lengths α in (0, 1), ascending, at which a contact's friction is kinked along
/// the line from `config` (α = 0) to `full` (α = 1): where its slip, taken as linear in
/// α between the two, comes closest to zero. Past that point the Huber friction turns
/// from resisting the slip to resisting its reverse within ε = v_slip·dt, so dΦ/dα
/// jumps there by up to 2μN|Δu| and its root, which the line search is after, is most
/// often at one of these points.
fn friction_kinks(
    loads: &Loads,
    start: &Configuration,
    config: &Configuration,
    full: &Configuration,
) -> Vec<f64> {
    let Some(contact) = &loads.contact else {
        return Vec::new();
    };
    let mut kinks: Vec<f64> = contact
        .points
        .iter()
        .filter(|point| point.friction_bound_n() > 0.0)
        .filter_map(|point| {
            let u0 = point.slip_m(config, start);
            let change = point.slip_m(full, start) - u0;
            let closest = -u0.dot(&change) / change.norm_squared();
            (closest > 0.0 && closest < 1.0).then_some(closest)
        })
        .collect();
    kinks.sort_by(f64::total_cmp);
    kinks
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

    /// A 10 × 5 × 0.5 mm sp1 strip of two pieces, flat and at rest.
    fn flat_two_piece_strip() -> (Body, Mechanics, BodyState) {
        use crate::model::body::Sheet;
        use crate::model::material::Material;
        let sheet = Sheet {
            thickness_m: 5e-4,
            wire_angle_rad: 0.0,
        };
        let body = Body::strip(&Material::sp1(), sheet, 0.01, 0.005, 2, false);
        let rest = vec![RestShapeState::flat(); 2];
        let mech = Mechanics::new(&body, &rest);
        let p = body.rest_placement(&rest);
        let state = BodyState::at_rest(Configuration {
            position_m: p.position_m,
            orientation: p.orientation,
        });
        (body, mech, state)
    }

    #[test]
    fn energy_of_a_moving_bent_strip() {
        let (body, mech, mut state) = flat_two_piece_strip();
        let (v, w) = (Vector3::new(0.1, 0.0, -0.2), Vector3::new(0.0, 3.0, 0.0));
        state.velocity_m_per_s = vec![v; 2];
        state.angular_velocity_rad_per_s = vec![w; 2];
        let (g, b) = (Vector3::new(0.0, 0.0, -9.8), Vector3::new(0.0, 0.01, 0.0));
        let loads = Loads {
            field_t: b,
            gravity_m_per_s2: g,
            fluid: None,
            contact: None,
        };
        let flat = energy(&body, &mech, &state, &loads);
        let (s, i) = (&body.segments[0], mech.inertia_body[0]);
        // Axis-aligned pieces: ωᵀIω = I_yy ω_y².
        let kinetic = 2.0 * 0.5 * (s.mass_kg * v.norm_squared() + i.y * w.y * w.y);
        assert!((flat.kinetic_j / kinetic - 1.0).abs() < 1e-12);
        assert!(
            flat.elastic_j.abs() < 1e-30,
            "flat rest shape stores nothing"
        );
        let weight: f64 = body
            .segments
            .iter()
            .zip(&state.config.position_m)
            .map(|(s, x)| s.mass_kg * g.dot(x))
            .sum();
        let magnetic: f64 = body
            .segments
            .iter()
            .map(|s| b.dot(&s.moment_body_am2))
            .sum();
        assert!((flat.potential_j + weight + magnetic).abs() < 1e-18);
        // Turning the second piece by θ about y around the joint stores ½ k θ² there.
        let theta = 0.1;
        let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, theta, 0.0));
        let half = Vector3::new(0.5 * mech.length_m[0], 0.0, 0.0);
        let joint_point = state.config.position_m[0] + half;
        state.config.orientation[1] = q;
        state.config.position_m[1] = joint_point + q * half;
        let bent = energy(&body, &mech, &state, &loads);
        let joint = mech
            .joints
            .iter()
            .zip(&body.joints)
            .find(|(_, j)| j.parent_body().is_some())
            .unwrap()
            .0;
        let bending = 0.5 * joint.rotational_stiffness.y * theta * theta;
        assert!(
            (bent.elastic_j / bending - 1.0).abs() < 1e-9,
            "{} vs {bending}",
            bent.elastic_j
        );
    }

    /// Along a direction on which Φ rises (here the gradient itself, passed with the
    /// slope of its opposite), no step length decreases Φ: the search reports a stall
    /// (which ends the Newton step unconverged) instead of accepting a tiny α.
    #[test]
    fn a_line_search_without_descent_stalls() {
        let (body, mech, state) = flat_two_piece_strip();
        let loads = Loads {
            field_t: Vector3::new(0.0, 0.01, 0.0),
            gravity_m_per_s2: Vector3::new(0.0, 0.0, -9.8),
            fluid: None,
            contact: None,
        };
        let mut stepper = Stepper::new(&body, Scheme::BackwardEuler);
        let (dt, dynamics) = (1e-3, Dynamics::Inertial);
        let frame = stepper.step_frame(&body, &mech, 0.0, &state, None, &loads, dt, dynamics);
        let config = frame.predicted.clone();
        let merit = stepper.assemble(&body, &mech, &frame, &config, &loads, dynamics, true);
        let uphill = stepper.grad.clone();
        let slope = -uphill.iter().map(|g| g.norm_squared()).sum::<f64>();
        assert!(slope < 0.0, "gravity and field load the pieces");
        let mut trial = config.clone();
        let outcome = stepper.line_search(
            &body, &mech, &frame, &loads, dynamics, &config, &uphill, merit, slope, &mut trial,
        );
        assert!(
            matches!(outcome, LineStep::Stalled { alpha } if alpha < 1e-10),
            "a rising Φ must not be accepted"
        );
    }

    /// A sliding piece whose Newton step would reverse its slip has its friction kink
    /// where the slip passes zero; one that keeps sliding the same way, or has no
    /// friction, has none.
    #[test]
    fn friction_kink_is_where_the_slip_passes_zero() {
        use crate::model::contact::{ContactLaw, ContactPoint, Partner};
        let at = |x_um: f64| Configuration {
            position_m: vec![Vector3::new(x_um * 1e-6, 0.0, 0.0)],
            orientation: vec![UnitQuaternion::identity()],
        };
        let mut point = ContactPoint {
            piece: 0,
            local_m: Vector3::new(0.0, 0.0, -2.5e-4),
            partner: Partner::Fixed(Vector3::new(0.0, 0.0, -2.5e-4)),
            normal: Vector3::z(),
            friction: 5.0,
            stiffness_n_per_m: 100.0,
            lagged_normal_force_n: 1e-7,
            squeeze_n_s_per_m: 0.0,
            film_shear_n_s_per_m: 0.0,
            film_inflow_m_per_s: 0.0,
        };
        let kinks = |point: &ContactPoint, config: f64, full: f64| {
            let points = [*point];
            let loads = Loads {
                field_t: Vector3::zeros(),
                gravity_m_per_s2: Vector3::zeros(),
                fluid: None,
                contact: Some(ContactLoads {
                    points: &points,
                    law: ContactLaw {
                        stiffness_n_per_m: 100.0,
                        stiffness_n_per_m3: 6.4e8,
                        slip_speed_m_per_s: 1e-5,
                        film_viscosity_pa_s: None,
                    },
                }),
            };
            friction_kinks(&loads, &at(0.0), &at(config), &at(full))
        };
        // Slip +3 µm now, −1 µm after the full step: zero at α = 3/4.
        let found = kinks(&point, 3.0, -1.0);
        assert_eq!(found.len(), 1);
        assert!((found[0] - 0.75).abs() < 1e-12, "{found:?}");
        assert!(kinks(&point, 3.0, 1.0).is_empty());
        point.lagged_normal_force_n = 0.0;
        assert!(kinks(&point, 3.0, -1.0).is_empty());
    }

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
        let (_, grad, hess) = dissipation(&r0, &d, dt, &c, &q, true);
        let eps = 1e-8;
        for k in 0..3 {
            let e = Vector3::ith(k, eps);
            let (fp, gp, _) = dissipation(&r0, &(d + e), dt, &c, &q, true);
            let (fm, gm, _) = dissipation(&r0, &(d - e), dt, &c, &q, true);
            // Central differences: O(eps²) truncation against values of order 1e-3.
            assert!(((fp - fm) / (2.0 * eps) - grad[k]).abs() < 1e-9 * grad.norm());
            // Without derivatives the value is the same and nothing else is formed.
            let (value, g0, h0) = dissipation(&r0, &(d + e), dt, &c, &q, false);
            assert!(value == fp && g0 == Vector3::zeros() && h0 == Matrix3::zeros());
            let column = (gp - gm) / (2.0 * eps);
            assert!((column - hess.column(k)).norm() < 1e-7 * hess.norm());
        }
    }
}
