//! O(N) solve of a symmetric block system whose sparsity is a tree (a forest).
//!
//! The rod network couples each body only with the bodies it is jointed to, so the
//! Newton matrix has 6×6 blocks on the diagonal and one off-diagonal block per joint.
//! Eliminating leaves first (children before parents) gives a block LDLᵀ with no fill-in:
//! cost linear in the number of bodies for chains (strips) and hub trees (walkers) alike.

use nalgebra::{Cholesky, Matrix6, Vector6};

/// Block-tree matrix: `diag[i]` = H[i][i]; `coupling[i]` = H[i][parent(i)] for non-roots.
#[derive(Debug, Clone)]
pub struct BlockTree {
    parent: Vec<Option<usize>>,
    /// Elimination order: every node comes after all of its children.
    order: Vec<usize>,
    pub diag: Vec<Matrix6<f64>>,
    pub coupling: Vec<Matrix6<f64>>,
}

/// The matrix was not positive definite (a pivot block failed its Cholesky factorisation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NotPositiveDefinite {
    /// Node whose pivot failed.
    pub node: usize,
}

impl BlockTree {
    /// A zero matrix over the forest given by `parent` (must be acyclic).
    pub fn new(parent: Vec<Option<usize>>) -> Self {
        let n = parent.len();
        let order = children_first_order(&parent);
        BlockTree {
            parent,
            order,
            diag: vec![Matrix6::zeros(); n],
            coupling: vec![Matrix6::zeros(); n],
        }
    }

    /// Set all blocks to zero, keeping the structure.
    pub fn clear(&mut self) {
        self.diag.iter_mut().for_each(|b| *b = Matrix6::zeros());
        self.coupling.iter_mut().for_each(|b| *b = Matrix6::zeros());
    }

    /// Add `shift` to every diagonal entry (Levenberg–Marquardt regularisation).
    pub fn add_diagonal(&mut self, shift: &[f64; 6]) {
        for block in &mut self.diag {
            for (k, s) in shift.iter().enumerate() {
                block[(k, k)] += s;
            }
        }
    }

    /// y = H x.
    pub fn multiply(&self, x: &[Vector6<f64>], y: &mut [Vector6<f64>]) {
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.diag[i] * x[i];
        }
        for (i, p) in self.parent.iter().enumerate() {
            if let Some(p) = *p {
                y[i] += self.coupling[i] * x[p];
                y[p] += self.coupling[i].transpose() * x[i];
            }
        }
    }

    /// Solve H x = rhs in place of `rhs`. Leaves `self` unchanged.
    pub fn solve(&self, rhs: &mut [Vector6<f64>]) -> Result<(), NotPositiveDefinite> {
        let n = self.diag.len();
        let mut pivot = self.diag.clone();
        let mut factors: Vec<Option<Cholesky<f64, nalgebra::U6>>> = vec![None; n];
        // Forward elimination, leaves first.
        for &i in &self.order {
            let chol = Cholesky::new(pivot[i]).ok_or(NotPositiveDefinite { node: i })?;
            if let Some(p) = self.parent[i] {
                let b = &self.coupling[i];
                let dinv_b = chol.solve(b);
                let dinv_r = chol.solve(&rhs[i]);
                pivot[p] -= b.transpose() * dinv_b;
                let update = b.transpose() * dinv_r;
                rhs[p] -= update;
            }
            factors[i] = Some(chol);
        }
        // Back substitution, roots first.
        for &i in self.order.iter().rev() {
            let mut r = rhs[i];
            if let Some(p) = self.parent[i] {
                r -= self.coupling[i] * rhs[p];
            }
            rhs[i] = factors[i].as_ref().expect("factored above").solve(&r);
        }
        Ok(())
    }
}

/// Post-order of a forest: each node after all its children.
fn children_first_order(parent: &[Option<usize>]) -> Vec<usize> {
    let n = parent.len();
    let mut children = vec![Vec::new(); n];
    let mut roots = Vec::new();
    for (i, p) in parent.iter().enumerate() {
        match p {
            Some(p) => children[*p].push(i),
            None => roots.push(i),
        }
    }
    let mut order = Vec::with_capacity(n);
    let mut stack: Vec<(usize, bool)> = roots.into_iter().rev().map(|r| (r, false)).collect();
    while let Some((node, expanded)) = stack.pop() {
        if expanded {
            order.push(node);
        } else {
            stack.push((node, true));
            for &c in children[node].iter().rev() {
                stack.push((c, false));
            }
        }
    }
    assert_eq!(order.len(), n, "parent array must describe a forest");
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A random SPD block-tree matrix solved both ways.
    #[test]
    fn matches_dense_solve_on_a_hub_tree() {
        // Hub 0 with two chains: 1→2→3 and 4→5, plus a separate root 6 with child 7.
        let parent = vec![
            None,
            Some(0),
            Some(1),
            Some(2),
            Some(0),
            Some(4),
            None,
            Some(6),
        ];
        let n = parent.len();
        let mut tree = BlockTree::new(parent.clone());
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for (i, p) in parent.iter().enumerate() {
            let a = Matrix6::from_fn(|_, _| rnd());
            tree.diag[i] = a * a.transpose() + Matrix6::identity() * 8.0;
            if p.is_some() {
                tree.coupling[i] = Matrix6::from_fn(|_, _| rnd());
            }
        }
        let mut dense = DMatrix::zeros(6 * n, 6 * n);
        for (i, parent_of_i) in parent.iter().enumerate() {
            dense
                .view_mut((6 * i, 6 * i), (6, 6))
                .copy_from(&tree.diag[i]);
            if let Some(p) = *parent_of_i {
                dense
                    .view_mut((6 * i, 6 * p), (6, 6))
                    .copy_from(&tree.coupling[i]);
                dense
                    .view_mut((6 * p, 6 * i), (6, 6))
                    .copy_from(&tree.coupling[i].transpose());
            }
        }
        let rhs: Vec<Vector6<f64>> = (0..n).map(|_| Vector6::from_fn(|_, _| rnd())).collect();
        let mut x = rhs.clone();
        tree.solve(&mut x).unwrap();
        let flat =
            nalgebra::DVector::from_iterator(6 * n, rhs.iter().flat_map(|v| v.iter().copied()));
        let reference = dense.lu().solve(&flat).unwrap();
        for i in 0..n {
            for k in 0..6 {
                // Both are direct solves of a well-conditioned system: agreement to rounding.
                assert!((x[i][k] - reference[6 * i + k]).abs() < 1e-10);
            }
        }
        // And multiply is the dense product: H x gives back the right-hand side.
        let mut back = vec![Vector6::zeros(); n];
        tree.multiply(&x, &mut back);
        for (b, r) in back.iter().zip(&rhs) {
            assert!((b - r).amax() < 1e-10);
        }
    }

    #[test]
    fn reports_an_indefinite_pivot() {
        let mut tree = BlockTree::new(vec![None]);
        tree.diag[0] = -Matrix6::identity();
        let mut rhs = vec![Vector6::zeros()];
        assert_eq!(tree.solve(&mut rhs), Err(NotPositiveDefinite { node: 0 }));
    }
}
