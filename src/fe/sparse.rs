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
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{get_global_parallelism, Conj, MatMut, Side};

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
        let ordered = Self::analyse_ordered(a, perm)?;
        let amd = Self::analyse(a)?;
        Ok(if amd.factor_entries() < ordered.factor_entries() { amd } else { ordered })
    }

    fn analyse_with(a: &LowerCsc, ordering: SymmetricOrdering<'_, usize>) -> Result<Cholesky> {
        let symbolic = factorize_symbolic_cholesky(a.faer().symbolic(), Side::Lower, ordering, Default::default())
            .map_err(|e| Error::Numerical { context: "sparse Cholesky analysis".into(), detail: format!("{e:?}") })?;
        Ok(Cholesky { symbolic, factor: Vec::new() })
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

    /// Solve K X = B in place for `ncols` right-hand sides stored column after column.
    pub fn solve_many(&self, b: &mut [f64], n: usize, ncols: usize) {
        assert!(!self.factor.is_empty(), "Cholesky::solve before a successful factorize");
        let par = get_global_parallelism();
        let mut scratch = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(ncols, par));
        LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, ncols),
            par,
            MemStack::new(&mut scratch),
        );
    }
}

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
}
