//! Preconditioned conjugate gradients for A x = b, A symmetric positive definite (stored as
//! its lower triangle, [`LowerCsc`]), preconditioned by the sparse Cholesky factorisation M of
//! a nearby matrix (`fe::sparse`): the Newton tangents of one load step differ little from the
//! last factorised one (the yielding cells and a few contact nodes), so a few CG iterations
//! replace a refactorisation.
//!
//! Method: the preconditioned CG iteration (Saad 2003, *Iterative Methods for Sparse Linear
//! Systems*, Algorithm 9.1), started from x₀ = M⁻¹ b, stopped at ‖b - A x‖ ≤ tol ‖b‖.

use super::sparse::{Cholesky, LowerCsc};

/// Conjugate gradients on the SPD `a` preconditioned by the factorisation `m` of a nearby
/// matrix, from x₀ = M⁻¹ b: Some((x, iterations)) once ‖b - A x‖ ≤ `tolerance` ‖b‖ within
/// `max_iterations`, else None (also when A is found not positive definite).
pub fn preconditioned_cg(
    a: &LowerCsc,
    m: &Cholesky,
    b: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Option<(Vec<f64>, usize)> {
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let goal = tolerance * dot(b, b).sqrt();
    let mut x = b.to_vec();
    m.solve(&mut x);
    let ax = a.sym_matvec(&x);
    let mut r: Vec<f64> = b.iter().zip(&ax).map(|(p, q)| p - q).collect();
    if dot(&r, &r).sqrt() <= goal {
        return Some((x, 0));
    }
    let mut z = r.clone();
    m.solve(&mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    for k in 1..=max_iterations {
        // Interrupted (`runctl`): give up like a breakdown; the Newton loop then stops.
        if k % 16 == 0 && crate::runctl::interrupted().is_some() {
            return None;
        }
        let q = a.sym_matvec(&p);
        let pq = dot(&p, &q);
        if pq.is_nan() || pq <= 0.0 {
            return None;
        }
        let alpha = rz / pq;
        for i in 0..x.len() {
            x[i] += alpha * p[i];
            r[i] -= alpha * q[i];
        }
        if dot(&r, &r).sqrt() <= goal {
            return Some((x, k));
        }
        z.copy_from_slice(&r);
        m.solve(&mut z);
        let rz_next = dot(&r, &z);
        let beta = rz_next / rz;
        rz = rz_next;
        for i in 0..p.len() {
            p[i] = z[i] + beta * p[i];
        }
    }
    None
}
