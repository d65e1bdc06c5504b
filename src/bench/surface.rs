//! Surface generation cost: time to sample the WM surface on N × N grids (M = 10, f_max = 10),
//! with the error of the separable evaluation against direct summation at sampled points.

use super::{time_it, BenchRow};
use crate::surface::{HeightMap, SurfaceKind, WmParams, WmSurface};

/// The benchmark surface: thesis L and γ, M = 10, L_s = L/60 so f_max = 10.
pub fn bench_params() -> WmParams {
    WmParams { ridges: 10, cutoff: 1e-6 / 60.0, ..Default::default() }
}

pub fn surface_generation(quick: bool) -> Vec<BenchRow> {
    let p = bench_params();
    let sizes: &[usize] = if quick { &[128, 512] } else { &[128, 256, 512, 1024] };
    let reps = if quick { 2 } else { 5 };
    let direct = WmSurface::new(&p).expect("valid benchmark parameters");
    sizes
        .iter()
        .map(|&n| {
            let (med, spread, map) = time_it(reps, || HeightMap::generate(&SurfaceKind::Wm(p.clone()), n).unwrap());
            let xs = map.coords();
            let scale = map.stats().z_max - map.stats().z_min;
            let step = (n / 16).max(1);
            let mut err: f64 = 0.0;
            for i in (0..n).step_by(step) {
                for j in (0..n).step_by(step) {
                    err = err.max((map.at(i, j) - direct.height(xs[i], xs[j])).abs() / scale);
                }
            }
            BenchRow {
                case: format!(
                    "WM surface M=10 f_max={} (error: max abs(separable - direct) / height range)",
                    p.f_max()
                ),
                method: "separable plane waves".into(),
                parameter: format!("grid={n}"),
                error: err,
                seconds: med,
                seconds_spread: spread,
                evaluations: Some((p.ridges * (p.f_max() + 1) * n * n) as u64),
                peak_memory_bytes: None,
            }
        })
        .collect()
}
