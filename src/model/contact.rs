//! Contact response inside the implicit step: a stiff normal penalty and lagged,
//! regularised Coulomb friction, both written as potentials of the step so that Newton
//! treats them implicitly (stable for stiff gels at large steps).
//!
//! The contact geometry (which points touch, along which normal) is detected at the start
//! of the step ([`super::collision`]) and frozen over it; the gap and slip are then exact
//! functions of the piece poses. Per contact, with x_a the contact point on the piece,
//! x_b its partner (a point on another piece, or fixed on an obstacle), n the normal
//! pointing from b to a:
//! - gap g = n·(x_a − x_b); normal energy ½ k min(g, 0)² (restitution 0: backward Euler
//!   removes the approach velocity), with k at least a floor per point and at least a
//!   corner's share of a stiffness per face area ([`ContactLaw::point_stiffness_n_per_m`]);
//! - slip u = Pₜ[(x_a − x_a⁰) − (x_b − x_b⁰)] over the step, Pₜ = I − n nᵀ; friction
//!   dissipation μ N⁰ h_ε(|u|) with N⁰ the normal force at the step start (lagged, as in
//!   incremental-potential contact) and h_ε the Huber function with ε = v_slip·dt: a
//!   sticking point creeps at most at v_slip·|fₜ|/(μN), so the thesis's no-slip legs
//!   (§4.5.1) are approached as v_slip → 0;
//! - in a liquid, the squeeze film's dissipation ½ c (Δg − q dt)²/dt with c from
//!   [`super::squeeze_film`] frozen at the step start and q the water the gel faces pour
//!   into the film ([`super::expelled_water`]), and its shear ½ c_t |u|²/dt of the slip.

use super::expelled_water::PerFace;
use super::so3::skew;
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// Penalty and friction constants shared by every contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Least normal penalty stiffness of a contact point, N/m.
    pub stiffness_n_per_m: f64,
    /// Least normal penalty stiffness under a face per unit of its area, N/m³ (Pa of
    /// contact pressure per m of penetration).
    pub stiffness_n_per_m3: f64,
    /// Slip speed below which friction acts as a stiff viscous stick, m/s.
    pub slip_speed_m_per_s: f64,
    /// Viscosity of the liquid film between gel and solid, Pa·s; `None` when dry.
    pub film_viscosity_pa_s: Option<f64>,
}

impl ContactLaw {
    /// Penalty stiffness of one of the `points` points of a contact manifold whose
    /// smaller face is `face_area_m2`, N/m: the larger of the per-point floor and a
    /// corner's share of the face's stiffness per area, k_A·A/4 (points beyond a face's
    /// four corners share all of k_A·A). Each bound keeps the penetration small on its
    /// own scale: the per-point one under a tip or an edge, whose force does not grow
    /// with the piece, the per-area one under a face lying flat, whose weight does. With
    /// the per-point bound alone, cutting a sheet into half as many pieces halved the
    /// floor's stiffness under it.
    pub fn point_stiffness_n_per_m(&self, face_area_m2: f64, points: usize) -> f64 {
        let corner_share = self.stiffness_n_per_m3 * face_area_m2 / points.max(4) as f64;
        self.stiffness_n_per_m.max(corner_share)
    }
}

/// Where the partner point of a contact lives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Partner {
    /// A fixed point on a static obstacle, world frame, m.
    Fixed(Vector3<f64>),
    /// A point on another piece, in that piece's frame, m.
    Piece {
        /// Piece index.
        index: usize,
        /// Point in the piece frame, m.
        local_m: Vector3<f64>,
    },
}

/// One contact point, frozen over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// Piece that carries point a.
    pub piece: usize,
    /// Point a in the piece frame, m.
    pub local_m: Vector3<f64>,
    /// Point b.
    pub partner: Partner,
    /// Unit normal from b to a, world frame.
    pub normal: Vector3<f64>,
    /// Coulomb friction coefficient μ.
    pub friction: f64,
    /// Normal penalty stiffness of this point, N/m
    /// ([`ContactLaw::point_stiffness_n_per_m`]).
    pub stiffness_n_per_m: f64,
    /// Normal force at the step start, N (≥ 0; lags the friction bound by one step).
    pub lagged_normal_force_n: f64,
    /// Squeeze-film damping of the normal gap rate at this point, N·s/m (0 when dry;
    /// frozen at the step start, [`super::squeeze_film`]).
    pub squeeze_n_s_per_m: f64,
    /// Shear damping of that film against the slip at this point, N·s/m (0 when dry;
    /// frozen at the step start, [`super::squeeze_film::FilmShare::shear_n_s_per_m`]).
    pub film_shear_n_s_per_m: f64,
    /// Water the gel faces on either side pour into that film, m/s (negative while they
    /// take it up, [`super::expelled_water`]): the film resists the gap opening faster or
    /// slower than this, −c (ġ − inflow), not ġ itself.
    pub film_inflow_m_per_s: f64,
}

/// Energy and per-piece derivatives of one contact at a trial pose.
#[derive(Debug, Clone, Copy)]
pub struct ContactTerm {
    /// Contact energy, J.
    pub energy_j: f64,
    /// Gradient with respect to (translation, world rotation) of the piece.
    pub grad_a: Vector6<f64>,
    /// Gauss–Newton Hessian block of the piece.
    pub hess_a: Matrix6<f64>,
    /// The same for the partner piece (zero for an obstacle).
    pub grad_b: Vector6<f64>,
    /// Partner Hessian block.
    pub hess_b: Matrix6<f64>,
    /// Coupling block, piece row and partner column (zero for an obstacle).
    pub hess_ab: Matrix6<f64>,
}

/// World position of a point fixed in a piece frame, and its lever arm from the centre.
fn world_point(
    position_m: &[Vector3<f64>],
    orientation: &[UnitQuaternion<f64>],
    piece: usize,
    local_m: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let arm = orientation[piece] * local_m;
    (position_m[piece] + arm, arm)
}

/// Jacobian of a body point with respect to (δx, δφ): [I, −[r]×].
fn point_jacobian(arm: &Vector3<f64>) -> nalgebra::Matrix3x6<f64> {
    let mut j = nalgebra::Matrix3x6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(arm)));
    j
}

impl ContactPoint {
    /// World position of the partner point in `config`, m.
    pub fn partner_world_m(&self, config: &super::integrator::Configuration) -> Vector3<f64> {
        match self.partner {
            Partner::Fixed(p) => p,
            Partner::Piece { index, local_m } => {
                world_point(&config.position_m, &config.orientation, index, &local_m).0
            }
        }
    }

    /// Water poured into the film at this contact, m/s, given each piece's rate
    /// `water_rate_m_per_s` per face: that of piece a's face looking toward the partner
    /// (the normal points from the partner to a), plus for a piece partner that of its
    /// face looking back at a.
    pub fn film_inflow_m_per_s(
        &self,
        orientation: &[UnitQuaternion<f64>],
        water_rate_m_per_s: &[PerFace],
    ) -> f64 {
        let top_along_normal =
            |piece: usize| (orientation[piece] * Vector3::z()).dot(&self.normal) > 0.0;
        let rate = &water_rate_m_per_s[self.piece];
        // a's top looks away from the partner: its bottom faces it.
        let own = if top_along_normal(self.piece) {
            rate.bottom
        } else {
            rate.top
        };
        let partner = match self.partner {
            Partner::Fixed(_) => 0.0,
            Partner::Piece { index, .. } => {
                let rate = &water_rate_m_per_s[index];
                if top_along_normal(index) {
                    rate.top
                } else {
                    rate.bottom
                }
            }
        };
        own + partner
    }

    /// Point a less point b at a pose, world frame, m.
    fn separation_m(
        &self,
        position_m: &[Vector3<f64>],
        orientation: &[UnitQuaternion<f64>],
    ) -> Vector3<f64> {
        let (a, _) = world_point(position_m, orientation, self.piece, &self.local_m);
        match self.partner {
            Partner::Fixed(b) => a - b,
            Partner::Piece { index, local_m } => {
                a - world_point(position_m, orientation, index, &local_m).0
            }
        }
    }

    /// Normal gap at a pose, m (negative when interpenetrating).
    pub fn gap_m(&self, position_m: &[Vector3<f64>], orientation: &[UnitQuaternion<f64>]) -> f64 {
        self.normal.dot(&self.separation_m(position_m, orientation))
    }

    /// Slip u of the friction term at `config` for a step that started at `start`, m:
    /// the tangential part of the motion of a against b since the start.
    pub fn slip_m(
        &self,
        config: &super::integrator::Configuration,
        start: &super::integrator::Configuration,
    ) -> Vector3<f64> {
        let moved = self.separation_m(&config.position_m, &config.orientation)
            - self.separation_m(&start.position_m, &start.orientation);
        moved - self.normal * self.normal.dot(&moved)
    }

    /// Coulomb bound of the friction force over the step, μ N⁰, N (0: no friction).
    pub fn friction_bound_n(&self) -> f64 {
        self.friction * self.lagged_normal_force_n
    }

    /// Energy and derivatives at the trial pose (`position_m`, `orientation`) for a step
    /// of `dt_s` that started at (`start_position_m`, `start_orientation`). For a
    /// piece–piece contact the Hessian is [[JaᵀHJa, −JaᵀHJb], [−JbᵀHJa, JbᵀHJb]]: the
    /// diagonal blocks and the coupling block [`ContactTerm::hess_ab`].
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate(
        &self,
        law: &ContactLaw,
        position_m: &[Vector3<f64>],
        orientation: &[UnitQuaternion<f64>],
        start_position_m: &[Vector3<f64>],
        start_orientation: &[UnitQuaternion<f64>],
        dt_s: f64,
        derivatives: bool,
    ) -> ContactTerm {
        let (a, arm_a) = world_point(position_m, orientation, self.piece, &self.local_m);
        let (a0, _) = world_point(
            start_position_m,
            start_orientation,
            self.piece,
            &self.local_m,
        );
        let (b, b0, arm_b) = match self.partner {
            Partner::Fixed(p) => (p, p, None),
            Partner::Piece { index, local_m } => {
                let (b, arm) = world_point(position_m, orientation, index, &local_m);
                let (b0, _) = world_point(start_position_m, start_orientation, index, &local_m);
                (b, b0, Some((index, arm)))
            }
        };
        let n = self.normal;
        let gap = n.dot(&(a - b));
        let mut energy = 0.0;
        // Gradient and Hessian with respect to the relative point position a − b.
        let mut force_grad = Vector3::zeros();
        let mut hess = Matrix3::zeros();
        if gap < 0.0 {
            let k = self.stiffness_n_per_m;
            energy += 0.5 * k * gap * gap;
            force_grad += k * gap * n;
            hess += k * n * n.transpose();
        }
        if self.squeeze_n_s_per_m > 0.0 {
            // Dissipation ½ c (Δg − q dt)²/dt of the gap change over the step beyond the
            // water poured in: the film force −c (ġ − q), implicit.
            let opening = n.dot(&((a - a0) - (b - b0))) - self.film_inflow_m_per_s * dt_s;
            let c = self.squeeze_n_s_per_m / dt_s;
            energy += 0.5 * c * opening * opening;
            force_grad += c * opening * n;
            hess += c * n * n.transpose();
        }
        let bound = self.friction_bound_n();
        let shears = self.film_shear_n_s_per_m > 0.0;
        let tangent = Matrix3::identity() - n * n.transpose();
        let slip = if shears || bound > 0.0 {
            tangent * ((a - a0) - (b - b0))
        } else {
            Vector3::zeros()
        };
        if shears {
            // Dissipation ½ c_t |u|²/dt of the slip over the step: the film's Couette
            // shear −c_t u̇, implicit.
            let c = self.film_shear_n_s_per_m / dt_s;
            energy += 0.5 * c * slip.norm_squared();
            force_grad += c * slip;
            hess += c * tangent;
        }
        if bound > 0.0 {
            let eps = law.slip_speed_m_per_s * dt_s;
            let s = slip.norm();
            if s <= eps {
                energy += bound * s * s / (2.0 * eps);
                force_grad += bound / eps * slip;
                hess += bound / eps * tangent;
            } else {
                let dir = slip / s;
                energy += bound * (s - 0.5 * eps);
                force_grad += bound * dir;
                hess += bound / s * (tangent - dir * dir.transpose());
            }
        }
        let mut term = ContactTerm {
            energy_j: energy,
            grad_a: Vector6::zeros(),
            hess_a: Matrix6::zeros(),
            grad_b: Vector6::zeros(),
            hess_b: Matrix6::zeros(),
            hess_ab: Matrix6::zeros(),
        };
        // A term can have zero energy and gradient but a Hessian (no slip yet, no opening
        // yet): only a contact with no active term contributes nothing.
        let active = gap < 0.0 || self.squeeze_n_s_per_m > 0.0 || shears || bound > 0.0;
        if !derivatives || !active {
            return term;
        }
        let ja = point_jacobian(&arm_a);
        term.grad_a = ja.transpose() * force_grad;
        term.hess_a = ja.transpose() * hess * ja;
        if let Some((_, arm)) = arm_b {
            let jb = point_jacobian(&arm);
            term.grad_b = -(jb.transpose() * force_grad);
            term.hess_b = jb.transpose() * hess * jb;
            term.hess_ab = -(ja.transpose() * hess * jb);
        }
        term
    }

    /// Index of the partner piece, if any.
    pub fn partner_piece(&self) -> Option<usize> {
        match self.partner {
            Partner::Fixed(_) => None,
            Partner::Piece { index, .. } => Some(index),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn floor_contact(local: Vector3<f64>) -> ContactPoint {
        ContactPoint {
            piece: 0,
            local_m: local,
            partner: Partner::Fixed(Vector3::new(0.0, 0.0, 0.0)),
            normal: Vector3::z(),
            friction: 2.0,
            stiffness_n_per_m: 50.0,
            lagged_normal_force_n: 0.3,
            squeeze_n_s_per_m: 0.02,
            film_shear_n_s_per_m: 0.005,
            film_inflow_m_per_s: 0.0,
        }
    }

    /// Gradients match central differences of the energy (translations and rotations).
    #[test]
    fn gradient_matches_finite_differences() {
        let law = ContactLaw {
            stiffness_n_per_m: 50.0,
            stiffness_n_per_m3: 5e7,
            slip_speed_m_per_s: 1e-3,
            film_viscosity_pa_s: None,
        };
        let c = floor_contact(Vector3::new(0.002, -0.001, -0.0005));
        let start_x = vec![Vector3::new(0.0, 0.0, 0.0004)];
        let start_q = vec![UnitQuaternion::from_scaled_axis(Vector3::new(
            0.1, 0.0, 0.0,
        ))];
        let dt = 0.01;
        // Both friction branches: slip inside and outside the Huber zone ε = 1e-5 m.
        for shift in [
            Vector3::new(3e-6, 2e-6, -1e-4),
            Vector3::new(4e-5, -1e-5, -1e-4),
        ] {
            let x = vec![start_x[0] + shift];
            let q = vec![UnitQuaternion::from_scaled_axis(Vector3::new(
                0.12, -0.05, 0.02,
            ))];
            let t = c.evaluate(&law, &x, &q, &start_x, &start_q, dt, true);
            assert!(t.energy_j > 0.0);
            let h = 1e-8;
            for k in 0..6 {
                let energy_at = |sign: f64| {
                    let mut d = Vector6::zeros();
                    d[k] = sign * h;
                    let xp = vec![x[0] + d.fixed_rows::<3>(0)];
                    let qp = vec![
                        UnitQuaternion::from_scaled_axis(Vector3::from(d.fixed_rows::<3>(3)))
                            * q[0],
                    ];
                    c.evaluate(&law, &xp, &qp, &start_x, &start_q, dt, false)
                        .energy_j
                };
                let fd = (energy_at(1.0) - energy_at(-1.0)) / (2.0 * h);
                // Central differences: O(h²) truncation plus rounding ~1e-16·E/h.
                let scale = t.grad_a.norm();
                assert!(
                    (fd - t.grad_a[k]).abs() <= 1e-6 * scale,
                    "component {k}: fd {fd} vs {}",
                    t.grad_a[k]
                );
            }
        }
    }

    /// The film takes the water of the face that looks at the floor: the bottom face of
    /// a piece lying face up, the top face once it is upside down; for two pieces, both
    /// facing faces. At that inflow the film exerts no force on a gap opening as fast.
    #[test]
    fn film_takes_the_water_of_the_facing_faces() {
        let rates = [
            PerFace {
                top: 1e-7,
                bottom: 3e-7,
            },
            PerFace {
                top: 5e-7,
                bottom: 7e-7,
            },
        ];
        let up = UnitQuaternion::identity();
        let flipped =
            UnitQuaternion::from_scaled_axis(Vector3::new(std::f64::consts::PI, 0.0, 0.0));
        let floor = floor_contact(Vector3::zeros());
        assert_eq!(floor.film_inflow_m_per_s(&[up, up], &rates), 3e-7);
        assert_eq!(floor.film_inflow_m_per_s(&[flipped, up], &rates), 1e-7);
        // Piece 0 lies on piece 1 (normal from 1 to 0): 0's bottom and 1's top meet.
        let stacked = ContactPoint {
            partner: Partner::Piece {
                index: 1,
                local_m: Vector3::zeros(),
            },
            ..floor
        };
        assert_eq!(stacked.film_inflow_m_per_s(&[up, up], &rates), 3e-7 + 5e-7);
        assert_eq!(
            stacked.film_inflow_m_per_s(&[up, flipped], &rates),
            3e-7 + 7e-7
        );
        let law = ContactLaw {
            stiffness_n_per_m: 50.0,
            stiffness_n_per_m3: 5e7,
            slip_speed_m_per_s: 1e-3,
            film_viscosity_pa_s: Some(1e-3),
        };
        let dt = 0.01;
        let poured = ContactPoint {
            lagged_normal_force_n: 0.0,
            film_inflow_m_per_s: 2e-5,
            ..floor
        };
        let start = vec![Vector3::new(0.0, 0.0, 1e-4)];
        let risen = vec![start[0] + Vector3::new(0.0, 0.0, 2e-5 * dt)];
        let t = poured.evaluate(&law, &risen, &[up], &start, &[up], dt, true);
        // Rounding of the opening (1e-4 + 2e-7 − 1e-4) only.
        assert!(
            t.grad_a.norm() < 1e-12 * poured.squeeze_n_s_per_m,
            "{:?}",
            t.grad_a
        );
        let still = poured.evaluate(&law, &start, &[up], &start, &[up], dt, true);
        assert!(still.grad_a[2] < 0.0, "the poured film pushes the piece up");
    }

    /// A point takes the per-point floor under a small face and a corner's share k_A·A/4
    /// of a large one; points beyond a face's four corners share all of k_A·A.
    #[test]
    fn point_stiffness_is_the_larger_bound() {
        let law = ContactLaw {
            stiffness_n_per_m: 100.0,
            stiffness_n_per_m3: 6.4e8,
            slip_speed_m_per_s: 1e-3,
            film_viscosity_pa_s: None,
        };
        // 0.25 mm²: k_A·A/4 = 40 N/m, below the floor.
        assert_eq!(law.point_stiffness_n_per_m(2.5e-7, 4), 100.0);
        // 50 mm²: 8000 N/m per corner, as on one of two edge points.
        assert_eq!(law.point_stiffness_n_per_m(5e-5, 4), 8000.0);
        assert_eq!(law.point_stiffness_n_per_m(5e-5, 2), 8000.0);
        assert_eq!(law.point_stiffness_n_per_m(5e-5, 8), 4000.0);
    }

    /// A separated, unloaded contact contributes nothing.
    #[test]
    fn separated_contact_is_inert() {
        let law = ContactLaw {
            stiffness_n_per_m: 50.0,
            stiffness_n_per_m3: 5e7,
            slip_speed_m_per_s: 1e-3,
            film_viscosity_pa_s: None,
        };
        let mut c = floor_contact(Vector3::zeros());
        c.lagged_normal_force_n = 0.0;
        c.squeeze_n_s_per_m = 0.0;
        c.film_shear_n_s_per_m = 0.0;
        let x = vec![Vector3::new(0.1, 0.0, 1e-4)];
        let q = vec![UnitQuaternion::identity()];
        let t = c.evaluate(&law, &x, &q, &x, &q, 0.01, true);
        assert_eq!(t.energy_j, 0.0);
        assert_eq!(t.grad_a, Vector6::zeros());
    }
}
