//! Elastic joint energy of the rod network with its gradient and Hessian.
//!
//! A joint between a parent frame F (at attachment point p_p) and a child segment
//! (orientation R_c, root end p_c) stores energy
//! E = ½ (θ − θ_r)ᵀ K_θ (θ − θ_r) + ½ (d − d_r)ᵀ K_d (d − d_r),
//! θ = log(Fᵀ R_c) (twist, bend y, bend z) and d = Fᵀ(p_c − p_p) (axial, shear, shear),
//! both in the joint frame. Kelvin–Voigt damping over a backward-Euler step of length dt
//! adds ½ (τ_d/dt)|·−·ₙ|²_K, which is folded into an effective stiffness and rest point
//! (see [`JointSpring::with_damping`]). Degrees of freedom are world translations δx and
//! world rotation increments δφ (R ← exp(δφ) R), ordered [δx, δφ] in 6-vectors.

use super::body::JointParams;
use super::so3::{left_jacobian_inverse, log, rotated_vector_hessian, skew};
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// A joint's spring for one step: stiffness and rest point in the joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSpring {
    /// Rest relative rotation, rad.
    pub rest_rotation: Vector3<f64>,
    /// Rest gap, m.
    pub rest_gap_m: Vector3<f64>,
    /// Rotational stiffness, N·m/rad.
    pub rotational_stiffness: Vector3<f64>,
    /// Gap stiffness, N/m.
    pub gap_stiffness: Vector3<f64>,
}

impl JointSpring {
    /// Spring of `params`, plus Kelvin–Voigt damping of time `damping_time_s` over a step
    /// `dt_s` that starts from relative rotation `theta_n` and gap `gap_n`: the sum of the
    /// two quadratics K(x − x₀) and (τ/dt)K(x − xₙ) is one spring of stiffness
    /// K(1 + τ/dt) with rest point (x₀ + (τ/dt) xₙ)/(1 + τ/dt).
    pub fn with_damping(
        params: &JointParams,
        damping_time_s: f64,
        dt_s: f64,
        theta_n: Vector3<f64>,
        gap_n: Vector3<f64>,
    ) -> Self {
        let w = damping_time_s / dt_s;
        JointSpring {
            rest_rotation: (params.rest_rotation + w * theta_n) / (1.0 + w),
            rest_gap_m: (w * gap_n) / (1.0 + w),
            rotational_stiffness: params.rotational_stiffness * (1.0 + w),
            gap_stiffness: params.gap_stiffness * (1.0 + w),
        }
    }
}

/// Pose of the parent side of a joint.
#[derive(Debug, Clone, Copy)]
pub struct ParentFrame {
    /// Attachment point, m.
    pub point_m: Vector3<f64>,
    /// Joint frame F in the world.
    pub frame: UnitQuaternion<f64>,
    /// Lever arm from the parent centre to the point (world), m; zero for the world.
    pub arm_m: Vector3<f64>,
}

/// Pose of the child side of a joint.
#[derive(Debug, Clone, Copy)]
pub struct ChildFrame {
    /// Root-end point, m.
    pub point_m: Vector3<f64>,
    /// Child orientation R_c.
    pub orientation: UnitQuaternion<f64>,
    /// Lever arm from the child centre to its root end (world), m.
    pub arm_m: Vector3<f64>,
}

/// Relative rotation (rad) and gap (m) of a joint in its frame.
pub fn joint_strain(parent: &ParentFrame, child: &ChildFrame) -> (Vector3<f64>, Vector3<f64>) {
    let theta = log(&(parent.frame.inverse() * child.orientation));
    let gap = parent.frame.inverse() * (child.point_m - parent.point_m);
    (theta, gap)
}

/// Energy, gradient and Gauss–Newton Hessian (plus lever-arm geometric stiffness) of a joint.
#[derive(Debug, Clone)]
pub struct JointEval {
    /// Stored energy, J.
    pub energy_j: f64,
    /// ∂E/∂(δx, δφ) of the parent, N and N·m.
    pub grad_parent: Vector6<f64>,
    /// ∂E/∂(δx, δφ) of the child.
    pub grad_child: Vector6<f64>,
    /// Parent–parent Hessian block.
    pub h_pp: Matrix6<f64>,
    /// Child–child Hessian block.
    pub h_cc: Matrix6<f64>,
    /// Child-row, parent-column Hessian block.
    pub h_cp: Matrix6<f64>,
}

/// Evaluate one joint. With `derivatives` false only the energy is filled in.
pub fn evaluate_joint(
    spring: &JointSpring,
    parent: &ParentFrame,
    child: &ChildFrame,
    derivatives: bool,
) -> JointEval {
    let (theta, gap) = joint_strain(parent, child);
    let e_theta = theta - spring.rest_rotation;
    let e_gap = gap - spring.rest_gap_m;
    let k_theta = Matrix3::from_diagonal(&spring.rotational_stiffness);
    let k_gap = Matrix3::from_diagonal(&spring.gap_stiffness);
    let energy_j = 0.5 * e_theta.dot(&(k_theta * e_theta)) + 0.5 * e_gap.dot(&(k_gap * e_gap));
    let mut eval = JointEval {
        energy_j,
        grad_parent: Vector6::zeros(),
        grad_child: Vector6::zeros(),
        h_pp: Matrix6::zeros(),
        h_cc: Matrix6::zeros(),
        h_cp: Matrix6::zeros(),
    };
    if !derivatives {
        return eval;
    }
    // The Jacobians of (θ, d) with respect to [δx, δφ] of each side are
    //   θ: child [0, A], parent [0, −A] with A = J_l⁻¹(θ) Fᵀ;
    //   d: child Fᵀ[I, −[a_c]×], parent −Fᵀ[I, −[b]×] with b = a_p + (p_c − p_p).
    // Their products with K are formed block by block (the zero and identity blocks
    // make the dense 6×3·3×3·3×6 products mostly multiplications by zero): with the
    // world gap stiffness S = F K_d Fᵀ, T = Aᵀ K_θ A and [a]×ᵀ = −[a]×,
    //   H_cc = [[S, −S[a_c]], [[a_c]S, T − [a_c]S[a_c]]],
    //   H_pp = [[S, −S[b]], [[b]S, T − [b]S[b]]],
    //   H_cp = [[−S, S[b]], [−[a_c]S, [a_c]S[b] − T]].
    let f = parent.frame.to_rotation_matrix().into_inner();
    let a = left_jacobian_inverse(&theta) * f.transpose();
    let moment = k_theta * e_theta;
    let force = k_gap * e_gap;
    let f_world = f * force;
    let b = parent.arm_m + (child.point_m - parent.point_m);
    let torque = a.transpose() * moment;
    eval.grad_child = stack(&f_world, &(torque + child.arm_m.cross(&f_world)));
    eval.grad_parent = stack(&-f_world, &(-torque - b.cross(&f_world)));
    let s_world = f * k_gap * f.transpose();
    let t = a.transpose() * k_theta * a;
    let (skew_c, skew_b) = (skew(&child.arm_m), skew(&b));
    let (c_s, b_s) = (skew_c * s_world, skew_b * s_world);
    let (s_c, s_b) = (c_s.transpose(), b_s.transpose());
    eval.h_cc = blocks(&s_world, &s_c, &c_s, &(t - c_s * skew_c));
    eval.h_pp = blocks(&s_world, &s_b, &b_s, &(t - b_s * skew_b));
    eval.h_cp = blocks(&-s_world, &-s_b, &-c_s, &(c_s * skew_b - t));
    // Geometric stiffness of the lever arms under the joint force f (world): the gap
    // contains +R_c a_c and −R_p a_p, so E gains f·(exp(δφ) r) terms at second order.
    let f_world = parent.frame * force;
    let arm_c = rotated_vector_hessian(&f_world, &child.arm_m);
    let arm_p = rotated_vector_hessian(&f_world, &parent.arm_m);
    let add_rot = |h: &mut Matrix6<f64>, m: Matrix3<f64>| {
        let mut block = h.fixed_view_mut::<3, 3>(3, 3);
        block += m;
    };
    add_rot(&mut eval.h_cc, arm_c);
    add_rot(&mut eval.h_pp, -arm_p);
    eval
}

/// [translation; rotation] 6-vector.
fn stack(top: &Vector3<f64>, bottom: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(top.x, top.y, top.z, bottom.x, bottom.y, bottom.z)
}

/// 6×6 matrix [[tt, tr], [rt, rr]] of 3×3 blocks.
fn blocks(
    tt: &Matrix3<f64>,
    tr: &Matrix3<f64>,
    rt: &Matrix3<f64>,
    rr: &Matrix3<f64>,
) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(tt);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(tr);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(rt);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(rr);
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::so3::exp;

    fn frames(x: &[f64; 12]) -> (ParentFrame, ChildFrame) {
        let a_p = Vector3::new(0.002, 0.0, 0.0);
        let a_c = Vector3::new(-0.0015, 0.0, 0.0);
        let xp = Vector3::new(x[0], x[1], x[2]);
        let rp = exp(&Vector3::new(x[3], x[4], x[5]));
        let xc = Vector3::new(x[6], x[7], x[8]);
        let rc = exp(&Vector3::new(x[9], x[10], x[11]));
        (
            ParentFrame {
                point_m: xp + rp * a_p,
                frame: rp,
                arm_m: rp * a_p,
            },
            ChildFrame {
                point_m: xc + rc * a_c,
                orientation: rc,
                arm_m: rc * a_c,
            },
        )
    }

    /// Energy after world perturbations of both sides.
    fn perturbed_energy(
        spring: &JointSpring,
        base: &[f64; 12],
        dp: &Vector6<f64>,
        dc: &Vector6<f64>,
    ) -> f64 {
        let (p, c) = frames(base);
        let rp = exp(&dp.fixed_rows::<3>(3).into_owned()) * p.frame;
        let rc = exp(&dc.fixed_rows::<3>(3).into_owned()) * c.orientation;
        let xp = (p.point_m - p.arm_m) + dp.fixed_rows::<3>(0);
        let xc = (c.point_m - c.arm_m) + dc.fixed_rows::<3>(0);
        let a_p = Vector3::new(0.002, 0.0, 0.0);
        let a_c = Vector3::new(-0.0015, 0.0, 0.0);
        let pf = ParentFrame {
            point_m: xp + rp * a_p,
            frame: rp,
            arm_m: rp * a_p,
        };
        let cf = ChildFrame {
            point_m: xc + rc * a_c,
            orientation: rc,
            arm_m: rc * a_c,
        };
        evaluate_joint(spring, &pf, &cf, false).energy_j
    }

    /// A joint with lever arms, bend, twist and a gap, and a pose of its two sides
    /// (parent translation and rotation vector, then the child's).
    fn bent_twisted_gapped_joint() -> (JointSpring, [f64; 12]) {
        let spring = JointSpring {
            rest_rotation: Vector3::new(0.01, -0.2, 0.03),
            rest_gap_m: Vector3::new(1e-5, 0.0, 0.0),
            rotational_stiffness: Vector3::new(2e-6, 1e-6, 5e-5),
            gap_stiffness: Vector3::new(3.0, 1.0, 1.0),
        };
        let base = [
            0.0, 0.0, 0.0, 0.1, -0.2, 0.05, 0.0035, 0.0002, -0.0003, 0.15, -0.5, 0.02,
        ];
        (spring, base)
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let (spring, base) = bent_twisted_gapped_joint();
        let (p, c) = frames(&base);
        let eval = evaluate_joint(&spring, &p, &c, true);
        let h = 1e-7;
        for k in 0..6 {
            let e = Vector6::ith(k, h);
            let z = Vector6::zeros();
            let fd_c = (perturbed_energy(&spring, &base, &z, &e)
                - perturbed_energy(&spring, &base, &z, &-e))
                / (2.0 * h);
            let fd_p = (perturbed_energy(&spring, &base, &e, &z)
                - perturbed_energy(&spring, &base, &-e, &z))
                / (2.0 * h);
            // Central differences: O(h²) truncation, relative to the gradient scale.
            let scale = eval.grad_child.norm().max(eval.grad_parent.norm());
            assert!(
                (fd_c - eval.grad_child[k]).abs() < 1e-6 * scale,
                "child {k}: {fd_c} vs {}",
                eval.grad_child[k]
            );
            assert!(
                (fd_p - eval.grad_parent[k]).abs() < 1e-6 * scale,
                "parent {k}: {fd_p} vs {}",
                eval.grad_parent[k]
            );
        }
        // The joint exerts no net force: translating both sides together changes nothing.
        let net = eval.grad_child.fixed_rows::<3>(0) + eval.grad_parent.fixed_rows::<3>(0);
        assert!(net.norm() < 1e-12 * eval.grad_child.norm());
    }

    #[test]
    fn damping_folds_into_one_spring() {
        let params = JointParams {
            rest_rotation: Vector3::new(0.0, -0.1, 0.0),
            rotational_stiffness: Vector3::new(1.0, 2.0, 3.0),
            gap_stiffness: Vector3::new(4.0, 5.0, 6.0),
            parent_offset_m: Vector3::zeros(),
            child_offset_m: Vector3::zeros(),
        };
        let theta_n = Vector3::new(0.0, 0.2, 0.0);
        let s = JointSpring::with_damping(&params, 0.5, 0.1, theta_n, Vector3::zeros());
        // Stationary point of 2(θ+0.1)² + 5·2(θ−0.2)² about y: θ = (−0.1 + 5·0.2)/6.
        assert!((s.rest_rotation.y - (-0.1 + 1.0) / 6.0).abs() < 1e-15);
        assert!((s.rotational_stiffness.y - 12.0).abs() < 1e-12);
    }

    #[test]
    fn hessian_blocks_are_the_gauss_newton_products() {
        // Jᵀ K J from the dense Jacobians of θ and d (see evaluate_joint), at a pose with
        // lever arms, bend, twist and a gap.
        let (spring, base) = bent_twisted_gapped_joint();
        let (p, c) = frames(&base);
        let eval = evaluate_joint(&spring, &p, &c, true);
        let (theta, _) = joint_strain(&p, &c);
        let ft = p.frame.inverse().to_rotation_matrix().into_inner();
        let jacobian = |tt: Matrix3<f64>, tr: Matrix3<f64>| {
            let mut j = nalgebra::Matrix3x6::zeros();
            j.fixed_view_mut::<3, 3>(0, 0).copy_from(&tt);
            j.fixed_view_mut::<3, 3>(0, 3).copy_from(&tr);
            j
        };
        let a = left_jacobian_inverse(&theta) * ft;
        let j_theta_c = jacobian(Matrix3::zeros(), a);
        let j_theta_p = -j_theta_c;
        let j_gap_c = jacobian(ft, -ft * skew(&c.arm_m));
        let j_gap_p = jacobian(-ft, ft * skew(&(p.arm_m + c.point_m - p.point_m)));
        let k_theta = Matrix3::from_diagonal(&spring.rotational_stiffness);
        let k_gap = Matrix3::from_diagonal(&spring.gap_stiffness);
        let product = |ta: &nalgebra::Matrix3x6<f64>,
                       tb: &nalgebra::Matrix3x6<f64>,
                       da: &nalgebra::Matrix3x6<f64>,
                       db: &nalgebra::Matrix3x6<f64>| {
            ta.transpose() * k_theta * tb + da.transpose() * k_gap * db
        };
        let f_world = p.frame * (k_gap * (joint_strain(&p, &c).1 - spring.rest_gap_m));
        let mut h_cc = product(&j_theta_c, &j_theta_c, &j_gap_c, &j_gap_c);
        let mut h_pp = product(&j_theta_p, &j_theta_p, &j_gap_p, &j_gap_p);
        let h_cp = product(&j_theta_c, &j_theta_p, &j_gap_c, &j_gap_p);
        let mut rr = h_cc.fixed_view_mut::<3, 3>(3, 3);
        rr += rotated_vector_hessian(&f_world, &c.arm_m);
        let mut rr = h_pp.fixed_view_mut::<3, 3>(3, 3);
        rr -= rotated_vector_hessian(&f_world, &p.arm_m);
        for (name, block, dense) in [
            ("cc", eval.h_cc, h_cc),
            ("pp", eval.h_pp, h_pp),
            ("cp", eval.h_cp, h_cp),
        ] {
            // Same sums in another order: rounding of the largest entry only.
            let scale = dense.amax();
            assert!(
                (block - dense).amax() < 1e-12 * scale,
                "{name}: {block} vs {dense}"
            );
        }
    }
}
