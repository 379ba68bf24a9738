//! O(N) solve of a symmetric block system whose sparsity is a tree (a forest).
//!
//! The rod network couples each body only with the bodies it is jointed to, so the
//! Newton matrix has 6×6 blocks on the diagonal and one off-diagonal block per joint.
//! Eliminating leaves first (children before parents) gives a block LDLᵀ with no fill-in:
//! cost linear in the number of bodies for chains (strips) and hub trees (walkers) alike.

use nalgebra::{Matrix, Matrix6, RawStorageMut, U1, U6, Vector6};

/// Block-tree matrix: `diag[i]` = H[i][i]; `coupling[i]` = H[i][parent(i)] for non-roots.
#[derive(Debug, Clone)]
pub struct BlockTree {
    parent: Vec<Option<usize>>,
    /// Elimination order: every node comes after all of its children.
    order: Vec<usize>,
    pub diag: Vec<Matrix6<f64>>,
    pub coupling: Vec<Matrix6<f64>>,
    /// Factorisation workspace, reused by every solve: the pivot blocks (Schur
    /// complements), overwritten by their lower Cholesky factors L.
    factor: Vec<Matrix6<f64>>,
    /// L⁻¹ · coupling of every non-root (the parent's Schur update is its Gram matrix).
    reduced: Vec<Matrix6<f64>>,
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
            factor: vec![Matrix6::zeros(); n],
            reduced: vec![Matrix6::zeros(); n],
        }
    }

    /// Set the coupling blocks to zero, keeping the structure (an assembly that sets
    /// every diagonal block whole need not clear those).
    pub fn clear_coupling(&mut self) {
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

    /// Factorise the current matrix (block LDLᵀ, leaves first) into the workspace that
    /// [`BlockTree::solve_factored`] uses; the matrix itself is left unchanged. With
    /// D_i = L Lᵀ and Y = L⁻¹ B, the parent's pivot loses Bᵀ D_i⁻¹ B = YᵀY.
    pub fn factorize(&mut self) -> Result<(), NotPositiveDefinite> {
        self.factor.copy_from_slice(&self.diag);
        for &i in &self.order {
            let l =
                cholesky_in_place(&mut self.factor[i]).ok_or(NotPositiveDefinite { node: i })?;
            if let Some(p) = self.parent[i] {
                let y = &mut self.reduced[i];
                *y = self.coupling[i];
                for k in 0..6 {
                    forward_substitute(&l, &mut y.column_mut(k));
                }
                subtract_lower_gram(&mut self.factor[p], y);
            }
        }
        Ok(())
    }

    /// Solve with the last successful [`BlockTree::factorize`], in place of `rhs`: one
    /// factorisation serves many solves (the integrator's conjugate gradients apply it
    /// at every iteration).
    pub fn solve_factored(&self, rhs: &mut [Vector6<f64>]) {
        // Forward, leaves first: z = L⁻¹ r, and the parent's right-hand side loses Yᵀz.
        for &i in &self.order {
            forward_substitute(&self.factor[i], &mut rhs[i]);
            if let Some(p) = self.parent[i] {
                let update = self.reduced[i].tr_mul(&rhs[i]);
                rhs[p] -= update;
            }
        }
        // Back substitution, roots first: x_i = L⁻ᵀ (z_i − Y x_parent).
        for &i in self.order.iter().rev() {
            if let Some(p) = self.parent[i] {
                let update = self.reduced[i] * rhs[p];
                rhs[i] -= update;
            }
            backward_substitute(&self.factor[i], &mut rhs[i]);
        }
    }
}

/// Overwrite the lower triangle of the symmetric block `a` with its Cholesky factor L
/// (A = L Lᵀ, upper triangle zeroed) and return it; `None` if A is not positive definite.
fn cholesky_in_place(a: &mut Matrix6<f64>) -> Option<Matrix6<f64>> {
    for j in 0..6 {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d <= 0.0 || d.is_nan() {
            return None;
        }
        let ljj = d.sqrt();
        a[(j, j)] = ljj;
        for i in j + 1..6 {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / ljj;
            a[(j, i)] = 0.0;
        }
    }
    Some(*a)
}

/// Solve L y = b in place (L lower triangular); `b` a vector or a column of a block.
fn forward_substitute<S: RawStorageMut<f64, U6>>(l: &Matrix6<f64>, b: &mut Matrix<f64, U6, U1, S>) {
    for i in 0..6 {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// a −= YᵀY on and below the diagonal only: [`cholesky_in_place`] reads no more of a
/// pivot block. Each entry is the dot product of two columns of Y summed from the first
/// row, as nalgebra's `tr_mul` sums it.
fn subtract_lower_gram(a: &mut Matrix6<f64>, y: &Matrix6<f64>) {
    for j in 0..6 {
        for i in j..6 {
            let mut dot = 0.0;
            for k in 0..6 {
                dot += y[(k, i)] * y[(k, j)];
            }
            a[(i, j)] -= dot;
        }
    }
}

/// Solve Lᵀ x = y in place (L lower triangular).
fn backward_substitute(l: &Matrix6<f64>, y: &mut Vector6<f64>) {
    for i in (0..6).rev() {
        let mut s = y[i];
        for k in i + 1..6 {
            s -= l[(k, i)] * y[k];
        }
        y[i] = s / l[(i, i)];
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
        tree.factorize().unwrap();
        tree.solve_factored(&mut x);
        // The factorisation leaves the matrix unchanged and its workspace is reused: a
        // second factorisation and solve give the same answer.
        let mut again = rhs.clone();
        tree.factorize().unwrap();
        tree.solve_factored(&mut again);
        assert_eq!(x, again);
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
        assert_eq!(tree.factorize(), Err(NotPositiveDefinite { node: 0 }));
    }
}
