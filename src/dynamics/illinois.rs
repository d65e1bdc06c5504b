//! The Illinois variant of regula falsi: the root of a continuous scalar f(c) on a bracket
//! [lo, hi] with f(lo), f(hi) of opposite signs. Each step takes the secant root
//!
//! ```text
//! c = (lo f(hi) − hi f(lo)) / (f(hi) − f(lo))
//! ```
//!
//! (bisection where that falls outside the bracket) and, when the same end is kept twice in a
//! row, halves the stored value at the other end, which restores superlinear convergence
//! (Dowell & Jarratt 1971). Used where each evaluation is a corrector solve that also yields
//! a point worth keeping: the bifurcation location of [`crate::dynamics::continuation`] and
//! of the two-parameter tracer [`crate::dynamics::map::tracer`].

use crate::error::Result;

/// The root of `f` on [lo, hi] (f(lo) = `flo`, f(hi) = `fhi`) by the Illinois method, to
/// |f| < `ftol` or a bracket narrower than `xtol`, in at most 40 evaluations. `f` returns
/// the value and a by-product of the evaluation; the last one is returned (None when no
/// evaluation was made).
pub fn illinois<T>(
    mut f: impl FnMut(f64) -> Result<(f64, T)>,
    (mut lo, mut hi): (f64, f64),
    (mut flo, mut fhi): (f64, f64),
    ftol: f64,
    xtol: f64,
) -> Result<Option<T>> {
    let mut side = 0;
    let mut best = None;
    for _ in 0..40 {
        let c = (lo * fhi - hi * flo) / (fhi - flo);
        let c = if c.is_finite() && c > lo && c < hi { c } else { 0.5 * (lo + hi) };
        let (fc, item) = f(c)?;
        best = Some(item);
        if fc.abs() < ftol || (hi - lo) < xtol {
            break;
        }
        if fc.signum() == flo.signum() {
            lo = c;
            flo = fc;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = c;
            fhi = fc;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_root_of_a_convex_function_where_plain_regula_falsi_stalls() {
        // f(x) = x³ − 2 on [0, 2]: plain regula falsi keeps the right end forever.
        let mut evals = 0;
        let root = illinois(
            |x| {
                evals += 1;
                Ok((x * x * x - 2.0, x))
            },
            (0.0, 2.0),
            (-2.0, 6.0),
            1e-14,
            1e-15,
        )
        .unwrap()
        .unwrap();
        assert!((root - 2f64.cbrt()).abs() < 1e-13, "{root}");
        assert!(evals < 20, "{evals} evaluations");
    }
}
