//! The condensed elastic engine of the built-in FE contact solver (linear elasticity only).
//!
//! For a linear elastic block the frictionless contact problem of `fe::contact` reduces to the
//! top nodes' vertical DOFs: with the compliance G = (K⁻¹)_zz (the vertical displacement of
//! every top node under a unit upward force at one of them), the reactions λ on the active set
//! A solve G_AA λ_A = δ - g_A, and u_z = -G λ elsewhere. Given the mesh, the material and the
//! δ schedule, it computes λ and the contact set per step. Method: one factorisation of K with
//! the supports imposed (`fe::constraints`), the columns of G for the nodes that touch computed
//! on demand by batched solves (at least 48 columns each, filled with the nodes
//! nearest to the flat), a dense Cholesky of G_AA, and the primal-dual active-set update
//! (Hintermüller, Ito & Kunisch 2002) until the set is unchanged.

use super::assembly::Assembler;
use super::case::Material;
use super::constraints::{fixed_dofs, zero_constrained};
use super::contact::{ContactState, RigidFlat};
use super::ordering::nested_dissection;
use super::sparse::Cholesky;
use super::work::StepInfo;
use crate::error::Result;
use crate::mesh::Mesh;

/// Compliance columns computed per batched solve, at least: two chunks of
/// [`super::sparse::SOLVE_CHUNK`], one per core. Thesis case (40 k DOFs, 166 nodes that ever
/// enter the active set): 5 solves of 240 columns, against 7 of 224 with 32 and 19 of 166 with
/// 1 (docs/solvers.md, built-in solver).
const COLUMN_BLOCK: usize = 2 * super::sparse::SOLVE_CHUNK;

/// Linear elastic block condensed on the top nodes' vertical DOFs.
pub struct Condensed {
    pub contact: ContactState,
    chol: Cholesky,
    pub dofs: usize,
    /// The vertical DOF of each top node.
    top_dof: Vec<usize>,
    /// Column t of the compliance G: vertical displacement of every top node under a unit
    /// upward force at top node t.
    columns: Vec<Option<Vec<f64>>>,
}

impl Condensed {
    pub fn new(mesh: &Mesh, material: &Material, depth: f64, delta_max: f64) -> Result<Condensed> {
        let (asm, order) = rayon::join(
            || -> Result<Assembler> {
                let mut asm = Assembler::new(mesh)?;
                asm.stiffness(material);
                Ok(asm)
            },
            || nested_dissection(mesh),
        );
        let asm = asm?;
        let dofs = asm.dofs;
        let mut k = asm.matrix;
        zero_constrained(&mut k, &fixed_dofs(mesh));
        let mut chol = Cholesky::analyse_best(&k, &order)?;
        chol.factorize(&k)?;
        let flat = RigidFlat::new(mesh, depth)?;
        let top_dof = flat.nodes.iter().map(|&n| n * mesh.dim + mesh.dim - 1).collect();
        let ntop = flat.nodes.len();
        Ok(Condensed { contact: ContactState::new(flat, delta_max), chol, dofs, top_dof, columns: vec![None; ntop] })
    }

    /// Compute the compliance columns of `ts` that are missing, in one batched solve of at
    /// least [`COLUMN_BLOCK`] columns: the batch is filled with the nodes without a column that
    /// are nearest to the flat (smallest clearance g - δ - u at the current iterate `u`), the
    /// ones likely to touch next. One solve sweeps the whole factor, so a few wide batches cost
    /// far less than many narrow ones (docs/solvers.md, built-in solver).
    fn ensure_columns(&mut self, ts: &[usize], delta: f64, u: &[f64]) {
        let mut batch: Vec<usize> = ts.iter().cloned().filter(|&t| self.columns[t].is_none()).collect();
        if batch.is_empty() {
            return;
        }
        if batch.len() < COLUMN_BLOCK {
            let gap = &self.contact.flat.gap;
            let mut more: Vec<(f64, usize)> = (0..self.top_dof.len())
                .filter(|&t| self.columns[t].is_none() && !batch.contains(&t))
                .map(|t| (gap[t] - delta - u[t], t))
                .collect();
            more.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            batch.extend(more.iter().take(COLUMN_BLOCK - batch.len()).map(|&(_, t)| t));
        }
        let n = self.dofs;
        let dofs: Vec<usize> = batch.iter().map(|&t| self.top_dof[t]).collect();
        let rhs = self.chol.solve_unit_columns(&dofs, n);
        for (c, &t) in batch.iter().enumerate() {
            self.columns[t] = Some(self.top_dof.iter().map(|&d| rhs[c * n + d]).collect());
        }
    }

    /// Vertical displacements of all top nodes under reactions λ on `set`: u = -G λ.
    fn displacements(&self, set: &[usize], lambda: &[f64]) -> Vec<f64> {
        let mut u = vec![0.0; self.top_dof.len()];
        for (&t, &l) in set.iter().zip(lambda) {
            let col = self.columns[t].as_ref().expect("compliance column");
            for (ui, g) in u.iter_mut().zip(col) {
                *ui -= g * l;
            }
        }
        u
    }

    /// The reactions on `set` at interference `delta` (`u`: the current iterate, which picks the
    /// columns computed ahead): G_AA λ = δ - g_A (None if G_AA is not
    /// positive definite).
    fn reactions(&mut self, set: &[usize], delta: f64, u: &[f64]) -> Option<Vec<f64>> {
        self.ensure_columns(set, delta, u);
        let m = set.len();
        let g = nalgebra::DMatrix::from_fn(m, m, |i, j| {
            let (a, b) = (set[i], set[j]);
            0.5 * (self.columns[b].as_ref().unwrap()[a] + self.columns[a].as_ref().unwrap()[b])
        });
        let b = nalgebra::DVector::from_iterator(m, set.iter().map(|&t| delta - self.contact.flat.gap[t]));
        Some(g.cholesky()?.solve(&b).as_slice().to_vec())
    }

    /// Equilibrium at interference `delta` from the converged state; on failure the converged
    /// state is untouched and the largest penetration of the last iterate is returned.
    pub fn increment(
        &mut self,
        delta: f64,
        max_iterations: usize,
        info: &mut StepInfo,
    ) -> std::result::Result<(), f64> {
        let ntop = self.top_dof.len();
        let mut active = self.contact.active.clone();
        let prev: Vec<usize> = (0..ntop).filter(|&t| active[t]).collect();
        let prev_l: Vec<f64> = prev.iter().map(|&t| self.contact.reaction[t]).collect();
        let mut u = self.displacements(&prev, &prev_l);
        for t in 0..ntop {
            if u[t] > self.contact.flat.gap[t] - delta + self.contact.gap_tolerance {
                active[t] = true;
            }
        }
        let mut worst = f64::NAN;
        for _ in 0..max_iterations {
            // Interrupted (`runctl`): stop; the caller reports the interruption.
            if crate::runctl::interrupted().is_some() {
                return Err(worst);
            }
            info.iterations += 1;
            let set: Vec<usize> = (0..ntop).filter(|&t| active[t]).collect();
            let Some(lambda) = self.reactions(&set, delta, &u) else { return Err(worst) };
            u = self.displacements(&set, &lambda);
            let mut changed = false;
            let mut next = vec![false; ntop];
            for (k, &t) in set.iter().enumerate() {
                next[t] = lambda[k] > 0.0;
                changed |= !next[t];
            }
            worst = 0.0;
            for t in 0..ntop {
                let over = u[t] - (self.contact.flat.gap[t] - delta);
                if !active[t] && over > self.contact.gap_tolerance {
                    next[t] = true;
                    changed = true;
                    worst = f64::max(worst, over);
                }
            }
            if !changed {
                self.contact.reaction = vec![0.0; ntop];
                for (k, &t) in set.iter().enumerate() {
                    self.contact.reaction[t] = lambda[k];
                }
                self.contact.active = active;
                self.contact.mark_touching(delta, |t| u[t]);
                return Ok(());
            }
            active = next;
        }
        Err(worst)
    }
}
