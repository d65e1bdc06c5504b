//! Dirichlet constraints u_i = ū_i on a symmetric system K u = f stored on a fixed sparsity
//! pattern (`fe::sparse`: the pattern never changes, so the symbolic factorisation is reused).
//!
//! Given K (lower triangle), the constrained-DOF mask and the imposed values ū, the system
//! solved is K̃ u = f̃ with the rows and columns of the constrained DOFs zeroed except the
//! diagonal, f̃_i = f_i - Σ_{j constrained} K_ij ū_j on the free DOFs (the constrained columns
//! moved to the right-hand side) and f̃_i = K_ii ū_i on the constrained ones, so that u_i = ū_i
//! exactly and the free equations are unchanged (symmetric elimination; Hughes 2000, *The
//! Finite Element Method*, §1.14).

use super::sparse::LowerCsc;
use crate::mesh::Mesh;

/// Constrained DOFs of the mesh's supports: every component on "bottom", one component on
/// "fixed_x", "fixed_y", "fixed_z" (rollers, symmetry planes; in 2D "fixed_y" is the vertical).
pub fn fixed_dofs(mesh: &Mesh) -> Vec<bool> {
    let dim = mesh.dim;
    let mut fixed = vec![false; mesh.nodes.len() * dim];
    for &n in mesh.node_set("bottom") {
        for d in 0..dim {
            fixed[n * dim + d] = true;
        }
    }
    for (d, name) in ["fixed_x", "fixed_y", "fixed_z"].iter().enumerate().take(dim) {
        for &n in mesh.node_set(name) {
            fixed[n * dim + d] = true;
        }
    }
    fixed
}

/// Impose u_i = `target[i]` on the `constrained` DOFs: writes K̃ into `system` (same pattern as
/// `k`) and turns `rhs` (f on entry) into f̃.
#[allow(clippy::needless_range_loop)] // p indexes the pattern (row_idx), k's values and system together
pub fn impose(k: &LowerCsc, constrained: &[bool], target: &[f64], system: &mut [f64], rhs: &mut [f64]) {
    for j in 0..k.n {
        for p in k.col_ptr[j]..k.col_ptr[j + 1] {
            let i = k.row_idx[p];
            let (ci, cj) = (constrained[i], constrained[j]);
            let v = k.values[p];
            system[p] = if i == j || !(ci || cj) { v } else { 0.0 };
            if i != j {
                if cj && !ci {
                    rhs[i] -= v * target[j];
                } else if ci && !cj {
                    rhs[j] -= v * target[i];
                }
            }
        }
    }
    for (i, r) in rhs.iter_mut().enumerate().take(k.n) {
        if constrained[i] {
            *r = system[k.col_ptr[i]] * target[i];
        }
    }
}

/// K̃ for homogeneous constraints (ū = 0): `k` with the off-diagonal entries of the
/// constrained rows and columns zeroed in place.
pub fn zero_constrained(k: &mut LowerCsc, constrained: &[bool]) {
    let mut values = k.values.clone();
    let (target, mut rhs) = (vec![0.0; k.n], vec![0.0; k.n]);
    impose(k, constrained, &target, &mut values, &mut rhs);
    k.values = values;
}
