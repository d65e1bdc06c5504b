//! The one facade over faer's sparse Cholesky: solve K x = b for a symmetric positive definite
//! K stored as its lower triangle in compressed sparse columns.
//!
//! The symbolic analysis (AMD fill-reducing ordering and elimination structure) runs once per
//! sparsity pattern ([`Cholesky::analyse`]); each Newton step only refactorises the numbers
//! ([`Cholesky::factorize`], supernodal LLᵀ). The pattern stays fixed when constraints change:
//! constrained unknowns are imposed by editing values, never the pattern.

use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{get_global_parallelism, Conj, MatMut, Par, Side};

/// Lower triangle (row ≥ column) of a symmetric matrix, compressed sparse columns, sorted rows.
#[derive(Debug, Clone)]
pub struct LowerCsc {
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
    pub values: Vec<f64>,
}

impl LowerCsc {
    /// The pattern from each column's rows (any order, duplicates allowed; rows < column dropped).
    pub fn from_columns(n: usize, columns: Vec<Vec<usize>>) -> LowerCsc {
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for (j, mut rows) in columns.into_iter().enumerate() {
            rows.retain(|&r| r >= j);
            rows.push(j);
            rows.sort_unstable();
            rows.dedup();
            row_idx.extend_from_slice(&rows);
            col_ptr.push(row_idx.len());
        }
        let nnz = row_idx.len();
        LowerCsc { n, col_ptr, row_idx, values: vec![0.0; nnz] }
    }

    /// Storage position of entry (row, col) with row ≥ col.
    pub fn position(&self, row: usize, col: usize) -> Option<usize> {
        let (s, e) = (self.col_ptr[col], self.col_ptr[col + 1]);
        self.row_idx[s..e].binary_search(&row).ok().map(|k| s + k)
    }

    /// y = K x using both triangles.
    pub fn sym_matvec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        for j in 0..self.n {
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = self.row_idx[p];
                let v = self.values[p];
                y[i] += v * x[j];
                if i != j {
                    y[j] += v * x[i];
                }
            }
        }
        y
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    fn faer(&self) -> SparseColMatRef<'_, usize, f64> {
        let sym = SymbolicSparseColMatRef::new_checked(self.n, self.n, &self.col_ptr, None, &self.row_idx);
        SparseColMatRef::new(sym, &self.values)
    }
}

/// A sparse LLᵀ factorisation whose symbolic part is computed once.
pub struct Cholesky {
    symbolic: SymbolicCholesky<usize>,
    /// Supernodal factors: the supernode of each (permuted) unknown and each supernode's
    /// parent in the elimination tree (`usize::MAX` at a root).
    tree: Option<(Vec<usize>, Vec<usize>)>,
    /// Values of L (empty until [`Cholesky::factorize`]).
    factor: Vec<f64>,
}

impl Cholesky {
    /// Symbolic analysis of the pattern of `a` with faer's approximate minimum degree order.
    pub fn analyse(a: &LowerCsc) -> Result<Cholesky> {
        Self::analyse_with(a, SymmetricOrdering::Amd)
    }

    /// Symbolic analysis with a given fill-reducing order, `perm[new] = old` (e.g.
    /// `fe::ordering::nested_dissection`).
    pub fn analyse_ordered(a: &LowerCsc, perm: &[usize]) -> Result<Cholesky> {
        let n = a.n;
        if perm.len() != n {
            return Err(Error::Numerical {
                context: "sparse Cholesky analysis".into(),
                detail: format!("ordering of length {} for {n} unknowns", perm.len()),
            });
        }
        let mut inverse = vec![usize::MAX; n];
        for (new, &old) in perm.iter().enumerate() {
            if old >= n || inverse[old] != usize::MAX {
                return Err(Error::Numerical {
                    context: "sparse Cholesky analysis".into(),
                    detail: "the ordering is not a permutation".into(),
                });
            }
            inverse[old] = new;
        }
        let perm = PermRef::new_checked(perm, &inverse, n);
        Self::analyse_with(a, SymmetricOrdering::Custom(perm))
    }

    /// The analysis with the smaller factor of faer's AMD and the given order (`perm[new] =
    /// old`); nested dissection wins on 3D meshes, AMD can win on small or thin ones.
    pub fn analyse_best(a: &LowerCsc, perm: &[usize]) -> Result<Cholesky> {
        let (ordered, amd) = rayon::join(|| Self::analyse_ordered(a, perm), || Self::analyse(a));
        let (ordered, amd) = (ordered?, amd?);
        Ok(if amd.factor_entries() < ordered.factor_entries() { amd } else { ordered })
    }

    fn analyse_with(a: &LowerCsc, ordering: SymmetricOrdering<'_, usize>) -> Result<Cholesky> {
        let symbolic = factorize_symbolic_cholesky(a.faer().symbolic(), Side::Lower, ordering, Default::default())
            .map_err(|e| Error::Numerical { context: "sparse Cholesky analysis".into(), detail: format!("{e:?}") })?;
        let tree = match symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(sn) => {
                let (begin, end) = (sn.supernode_begin(), sn.supernode_end());
                let mut supernode = vec![0; a.n];
                for s in 0..sn.n_supernodes() {
                    supernode[begin[s]..end[s]].iter_mut().for_each(|x| *x = s);
                }
                let parent = (0..sn.n_supernodes())
                    .map(|s| sn.supernode(s).pattern().first().map_or(usize::MAX, |&r| supernode[r]))
                    .collect();
                Some((supernode, parent))
            }
            SymbolicCholeskyRaw::Simplicial(_) => None,
        };
        Ok(Cholesky { symbolic, tree, factor: Vec::new() })
    }

    /// Stored entries of the factor L.
    pub fn factor_entries(&self) -> usize {
        self.symbolic.len_val()
    }

    /// Numeric factorisation of `a` (same pattern as analysed), on all cores.
    pub fn factorize(&mut self, a: &LowerCsc) -> Result<()> {
        let par = get_global_parallelism();
        self.factor.clear();
        self.factor.resize(self.symbolic.len_val(), 0.0);
        let mut scratch = MemBuffer::new(self.symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()));
        let outcome = self.symbolic.factorize_numeric_llt(
            &mut self.factor,
            a.faer(),
            Side::Lower,
            Default::default(),
            par,
            MemStack::new(&mut scratch),
            Default::default(),
        );
        if let Err(e) = outcome {
            self.factor.clear();
            return Err(Error::Numerical {
                context: "sparse Cholesky factorisation".into(),
                detail: format!(
                    "{e:?} (the stiffness matrix is not positive definite: a rigid-body mode or a degenerate element)"
                ),
            });
        }
        Ok(())
    }

    /// Solve K x = b in place (after `factorize`).
    pub fn solve(&self, b: &mut [f64]) {
        let n = b.len();
        self.solve_many(b, n, 1);
    }

    /// Solve K X = B in place for `ncols` right-hand sides stored column after column. More
    /// than [`SOLVE_CHUNK`] columns are split into chunks of that many, solved side by side on
    /// all cores, each chunk on one thread (faer's own parallel solve gains nothing at these
    /// sizes: every sweep of the factor is one core's work). The rounding of a column can depend
    /// on the width of its chunk; the chunks are fixed, so the result is the same at any thread
    /// count.
    pub fn solve_many(&self, b: &mut [f64], n: usize, ncols: usize) {
        assert!(!self.factor.is_empty(), "Cholesky::solve before a successful factorize");
        assert_eq!(b.len(), n * ncols, "Cholesky::solve_many: right-hand sides of the wrong size");
        if ncols <= SOLVE_CHUNK {
            self.solve_chunk(b, n, ncols, get_global_parallelism());
            return;
        }
        use rayon::prelude::*;
        b.par_chunks_mut(n * SOLVE_CHUNK).for_each(|c| self.solve_chunk(c, n, c.len() / n, Par::Seq));
    }

    /// The columns K⁻¹ e_d of the unknowns `dofs`, column after column (`n` rows each). Like
    /// [`Cholesky::solve_many`] (chunks of [`SOLVE_CHUNK`] side by side, the same result at any
    /// thread count), but the forward sweep L y = P e_d visits only the supernodes on the path
    /// from d's supernode to the root of the elimination tree, where y is not zero (thesis Gmsh
    /// mesh: 19 % of a full sweep for a top node's vertical unknown); the backward sweep is
    /// faer's.
    pub fn solve_unit_columns(&self, dofs: &[usize], n: usize) -> Vec<f64> {
        assert!(!self.factor.is_empty(), "Cholesky::solve before a successful factorize");
        let mut x = vec![0.0; n * dofs.len()];
        let (Some((supernode, parent)), SymbolicCholeskyRaw::Supernodal(sn)) = (&self.tree, self.symbolic.raw()) else {
            for (c, &d) in dofs.iter().enumerate() {
                x[c * n + d] = 1.0;
            }
            self.solve_many(&mut x, n, dofs.len());
            return x;
        };
        use faer::reborrow::{Reborrow, ReborrowMut};
        use rayon::prelude::*;
        x.par_chunks_mut(n * SOLVE_CHUNK).zip(dofs.par_chunks(SOLVE_CHUNK)).for_each(|(x, dofs)| {
            let k = dofs.len();
            let perm = self.symbolic.perm().map(|p| p.arrays());
            let position = |d: usize| perm.map_or(d, |(_, inv)| inv[d]);
            // The columns whose path passes through each supernode, in increasing order.
            let mut on_path: Vec<Vec<usize>> = vec![Vec::new(); sn.n_supernodes()];
            let mut y = vec![0.0; n * k];
            for (c, &d) in dofs.iter().enumerate() {
                let p = position(d);
                y[c * n + p] = 1.0;
                let mut s = supernode[p];
                while s != usize::MAX {
                    on_path[s].push(c);
                    s = parent[s];
                }
            }
            let l = faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef::new(sn, &self.factor);
            let mut top = Vec::new();
            let mut below = Vec::new();
            for (s, cols) in on_path.iter().enumerate().filter(|(_, c)| !c.is_empty()) {
                let node = l.supernode(s);
                let (start, pattern, ls) = (node.start(), node.pattern(), node.val());
                let size = ls.ncols();
                let (ls_top, ls_bot) = ls.split_at_row(size);
                top.clear();
                for &c in cols {
                    top.extend_from_slice(&y[c * n + start..c * n + start + size]);
                }
                let mut t = MatMut::from_column_major_slice_mut(&mut top, size, cols.len());
                faer::linalg::triangular_solve::solve_lower_triangular_in_place(ls_top, t.rb_mut(), Par::Seq);
                below.clear();
                below.resize(pattern.len() * cols.len(), 0.0);
                let mut b = MatMut::from_column_major_slice_mut(&mut below, pattern.len(), cols.len());
                faer::linalg::matmul::matmul(b.rb_mut(), faer::Accum::Replace, ls_bot, t.rb(), 1.0, Par::Seq);
                for (j, &c) in cols.iter().enumerate() {
                    y[c * n + start..c * n + start + size].copy_from_slice(&top[j * size..(j + 1) * size]);
                    for (i, &r) in pattern.iter().enumerate() {
                        y[c * n + r] -= below[j * pattern.len() + i];
                    }
                }
            }
            let mut scratch = MemBuffer::new(sn.solve_in_place_scratch::<f64>(k, Par::Seq));
            l.l_transpose_solve_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut y, n, k),
                Par::Seq,
                MemStack::new(&mut scratch),
            );
            for c in 0..k {
                for i in 0..n {
                    x[c * n + i] = y[c * n + position(i)];
                }
            }
        });
        x
    }

    fn solve_chunk(&self, b: &mut [f64], n: usize, ncols: usize, par: Par) {
        let mut scratch = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(ncols, par));
        LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, ncols),
            par,
            MemStack::new(&mut scratch),
        );
    }
}

/// Right-hand sides per chunk of [`Cholesky::solve_many`]. Thesis Gmsh mesh (40 k DOFs, 21 M
/// entries of L), one thread: a sweep costs about 0.08 s plus 0.003 s per column, so narrow
/// chunks waste sweeps; 24 balanced that against the columns computed ahead (docs/solvers.md).
pub const SOLVE_CHUNK: usize = 24;

#[cfg(test)]
mod tests {
    use super::*;

    /// 1D Laplacian tridiag(-1, 2, -1): K x = K·1-ish right-hand side recovered exactly.
    #[test]
    fn solves_tridiagonal() {
        let n = 50;
        let cols: Vec<Vec<usize>> = (0..n).map(|j| if j + 1 < n { vec![j, j + 1] } else { vec![j] }).collect();
        let mut a = LowerCsc::from_columns(n, cols);
        for j in 0..n {
            let p = a.position(j, j).unwrap();
            a.values[p] = 2.0;
            if j + 1 < n {
                let q = a.position(j + 1, j).unwrap();
                a.values[q] = -1.0;
            }
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut b = a.sym_matvec(&x);
        let mut c = Cholesky::analyse(&a).unwrap();
        c.factorize(&a).unwrap();
        c.solve(&mut b);
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-10);
        }
    }

    /// 3D 7-point Laplacian on an m³ grid plus a small shift (positive definite).
    fn laplacian_3d(m: usize) -> LowerCsc {
        let n = m * m * m;
        let id = |i: usize, j: usize, k: usize| (i * m + j) * m + k;
        let mut cols = vec![Vec::new(); n];
        for i in 0..m {
            for j in 0..m {
                for k in 0..m {
                    let c = id(i, j, k);
                    for (di, dj, dk) in [(1, 0, 0), (0, 1, 0), (0, 0, 1)] {
                        if i + di < m && j + dj < m && k + dk < m {
                            cols[c].push(id(i + di, j + dj, k + dk));
                        }
                    }
                }
            }
        }
        let mut a = LowerCsc::from_columns(n, cols);
        for j in 0..n {
            for p in a.col_ptr[j]..a.col_ptr[j + 1] {
                a.values[p] = if a.row_idx[p] == j { 6.01 } else { -1.0 };
            }
        }
        a
    }

    /// The unit-column solve (forward sweep along the elimination-tree paths only) equals the
    /// full solve of the same unit right-hand sides, on a supernodal factor (3D Laplacian,
    /// 18³ unknowns, 53 columns: two full chunks and a partial one) and on a simplicial one
    /// (the fallback); tolerance 1e-13 of the largest entry.
    #[test]
    fn unit_columns_match_full_solves() {
        for (a, supernodal) in [(laplacian_3d(18), true), (laplacian_3d(3), false)] {
            let n = a.n;
            let mut c = Cholesky::analyse(&a).unwrap();
            assert_eq!(c.tree.is_some(), supernodal, "factor kind for n = {n}");
            c.factorize(&a).unwrap();
            let dofs: Vec<usize> = (0..53).map(|i| (i * 7919 + 13) % n).collect();
            let fast = c.solve_unit_columns(&dofs, n);
            let mut full = vec![0.0; n * dofs.len()];
            for (k, &d) in dofs.iter().enumerate() {
                full[k * n + d] = 1.0;
            }
            c.solve_many(&mut full, n, dofs.len());
            let scale = full.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let worst = fast.iter().zip(&full).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(worst <= 1e-13 * scale, "n = {n}: largest difference {worst:e} of {scale:e}");
            // K x = e_d: the residual of the first column.
            let r = a.sym_matvec(&fast[..n]);
            for (i, v) in r.iter().enumerate() {
                let e = if i == dofs[0] { 1.0 } else { 0.0 };
                assert!((v - e).abs() < 1e-10, "residual at {i}: {v}");
            }
        }
    }
}
