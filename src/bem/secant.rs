//! The secant predictor of a warm start along a branch of solutions x(δ) of a load sweep:
//!
//!   x(δ) ≈ max(0, x_k + θ (x_k - x_{k-1})),   θ = (δ - δ_k) / (δ_k - δ_{k-1}),
//!
//! from the last two states (δ_{k-1}, x_{k-1}) and (δ_k, x_k), applied for a step in the same
//! direction as the last one and at most [`MAX_RATIO`] times as long (0 < θ ≤ 2); a reversal,
//! a longer jump or the first state keeps x_k. The clamp keeps a pressure-like unknown ≥ 0
//! (an upper bound, such as the pressure cap, is the solver's to apply).
//!
//! It only moves the starting point of a solve whose answer does not depend on it (a convex
//! subproblem): the elastic and capped constrained CG ([`super::cg`]) and the adhesive
//! iteration's inner solves ([`super::adhesive`]). On the bench's W-M D = 2.6 periodic 1024²
//! sweep it took the step to 44.6 % contact from 105 CG iterations to 58 (docs/solvers.md).

use rayon::prelude::*;

/// The largest ratio of the new δ step to the last one that is extrapolated.
pub const MAX_RATIO: f64 = 2.0;

/// The state before the last one: its δ and x.
#[derive(Debug, Clone, Default)]
pub struct Secant {
    before: Option<(f64, Vec<f64>)>,
}

impl Secant {
    pub fn new() -> Secant {
        Secant::default()
    }

    /// Bytes held for n unknowns.
    pub fn bytes(n: usize) -> u64 {
        8 * n as u64
    }

    /// Predicts x at `target` in place from the current state x at `now` and the one before;
    /// whether it extrapolated. Either way the current state becomes the one before.
    pub fn predict(&mut self, now: f64, target: f64, x: &mut [f64]) -> bool {
        let theta = match &self.before {
            Some((then, _)) => (target - now) / (now - then),
            None => f64::NAN,
        };
        let applies = theta > 0.0 && theta <= MAX_RATIO;
        let (then, old) = self.before.get_or_insert_with(|| (now, vec![0.0; x.len()]));
        if old.len() != x.len() {
            *old = vec![0.0; x.len()];
        }
        *then = now;
        x.par_iter_mut().zip(old.par_iter_mut()).for_each(|(x, old)| {
            let current = *x;
            if applies {
                *x = (current + theta * (current - *old)).max(0.0);
            }
            *old = current;
        });
        applies
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_branch_is_predicted_exactly_and_a_reversal_is_not_extrapolated() {
        // x(δ) = 2δ - 1 on two unknowns (the second clamped at 0 when it would go negative).
        let branch = |d: f64| vec![2.0 * d - 1.0, 1.0 - 2.0 * d];
        let mut s = Secant::new();
        let mut x = branch(1.0);
        assert!(!s.predict(1.0, 1.5, &mut x), "the first state has no secant");
        assert_eq!(x, branch(1.0));
        let mut x = branch(1.5);
        assert!(s.predict(1.5, 2.25, &mut x));
        assert_eq!(x, vec![3.5, 0.0]);
        // A step back (θ < 0) and one more than twice as long keep x.
        let mut x = branch(2.25);
        assert!(!s.predict(2.25, 2.0, &mut x));
        assert_eq!(x, branch(2.25));
        let mut x = branch(2.0);
        assert!(!s.predict(2.0, 2.0 + 2.01 * 0.25, &mut x));
        assert_eq!(x, branch(2.0));
    }
}
