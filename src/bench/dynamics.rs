//! Work against error of the dynamics core, on the sample problems of
//! `dynamics::samples` (the same ones the tests check):
//! - Ω₀(u₀) by quadrature at 1000 values of u₀ (n = 1: exact answer 1; n = 1.5372: against the
//!   integrator's period at rtol 1e-12 on a subset);
//! - Dormand-Prince 5(4) over a range of rtol: RHS evaluations and time against the achieved
//!   error, on the damped forced linear oscillator (closed form) and on a free orbit with
//!   contact loss for n = 0.6914 (period against the quadrature).

use crate::bench::{time_it, BenchRow};
use crate::dynamics::free::{natural_frequency, orbit, period_by_integration};
use crate::dynamics::ode::{Dopri5, Options};
use crate::dynamics::samples::linear_forced;
use crate::reference::oscillator::u_max;

/// All dynamics benchmarks.
pub fn run(quick: bool) -> Vec<BenchRow> {
    let mut rows = free_frequency(quick);
    rows.extend(integrator_work_precision(quick));
    rows
}

fn row(
    case: &str,
    method: &str,
    parameter: String,
    error: f64,
    seconds: f64,
    spread: f64,
    evaluations: Option<u64>,
) -> BenchRow {
    BenchRow {
        case: case.into(),
        method: method.into(),
        parameter,
        error,
        seconds,
        seconds_spread: spread,
        evaluations,
        peak_memory_bytes: None,
    }
}

/// Ω₀ at 1000 u₀ spread over (-1, u_max).
pub fn free_frequency(quick: bool) -> Vec<BenchRow> {
    let reps = if quick { 1 } else { 5 };
    let mut rows = Vec::new();
    for n in [1.0, 1.5372] {
        let um = u_max(n);
        let u0s: Vec<f64> = (0..1000).map(|i| -1.0 + (um + 1.0) * (i as f64 + 0.5) / 1000.0).collect();
        let (sec, spread, omegas) =
            time_it(reps, || u0s.iter().map(|&u| natural_frequency(n, u).unwrap_or(f64::NAN)).collect::<Vec<f64>>());
        let error = if n == 1.0 {
            omegas.iter().map(|w| (w - 1.0).abs()).fold(0.0, f64::max)
        } else {
            let check = if quick { 3 } else { 10 };
            (0..check)
                .map(|k| k * 999 / (check - 1).max(1))
                .map(|i| {
                    let t = period_by_integration(n, u0s[i], 1e-12).map(|r| r.0).unwrap_or(f64::NAN);
                    (2.0 * std::f64::consts::PI / omegas[i] / t - 1.0).abs()
                })
                .fold(0.0, f64::max)
        };
        let case = if n == 1.0 {
            "Ω₀ at 1000 u₀, n = 1 (exact: 1)"
        } else {
            "Ω₀ at 1000 u₀, n = 1.5372 (vs integrator period, rtol 1e-12)"
        };
        rows.push(row(case, "Gauss-Kronrod 7/15, sine substitution", "tol=1e-13".into(), error, sec, spread, None));
    }
    rows
}

/// RHS evaluations and time against achieved error for a range of rtol.
pub fn integrator_work_precision(quick: bool) -> Vec<BenchRow> {
    let reps = if quick { 1 } else { 5 };
    let rtols: Vec<f64> = if quick { vec![1e-4, 1e-8, 1e-12] } else { (2..=6).map(|k| 10f64.powi(-2 * k)).collect() };
    let mut rows = Vec::new();
    let s = linear_forced();
    let l = s.oscillator;
    let osc = s.model();
    let (ue, ve) = l.solution(s.u0, s.v0, s.t_end);
    for &rtol in &rtols {
        let solver = Dopri5::new(Options { rtol, atol: rtol * 1e-2, ..Default::default() });
        let (sec, spread, sol) = time_it(reps, || solver.solve(&osc, 0.0, &[s.u0, s.v0], s.t_end));
        if let Ok(sol) = sol {
            let error = (sol.y[0] - ue).abs().max((sol.y[1] - ve).abs());
            rows.push(row(
                "damped forced linear, 10 periods (closed form)",
                "dopri5",
                format!("rtol={rtol:e}"),
                error,
                sec,
                spread,
                Some(sol.stats.rhs_evaluations),
            ));
        }
    }
    let (n, u0) = (0.6914, u_max(0.6914) + 0.3);
    if let Ok(exact) = orbit(n, u0) {
        for &rtol in &rtols {
            let (sec, spread, r) = time_it(reps, || period_by_integration(n, u0, rtol));
            if let Ok((t, evals)) = r {
                rows.push(row(
                    "free orbit with contact loss, n = 0.6914, u0 = u_max + 0.3 (period vs quadrature)",
                    "dopri5 + switching events",
                    format!("rtol={rtol:e}"),
                    (t / exact.period - 1.0).abs(),
                    sec,
                    spread,
                    Some(evals),
                ));
            }
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    #[test]
    fn quick_bench_rows_have_small_errors() {
        let rows = super::run(true);
        for r in &rows {
            eprintln!(
                "{} | {} | {} | err {:.2e} | {:.3e} s | evals {:?}",
                r.case, r.method, r.parameter, r.error, r.seconds, r.evaluations
            );
        }
        assert_eq!(rows.len(), 2 + 3 + 3);
        assert!(rows[0].error < 1e-12 && rows[1].error < 1e-9);
        // The tightest tolerance reaches 1e-9 on both integrator problems.
        assert!(rows[4].error < 1e-9 && rows[7].error < 1e-9, "{rows:?}");
    }
}
