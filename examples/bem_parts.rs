//! Parts of `roughcontact bench --section bem` run alone, for a machine where the whole section
//! does not fit in the time at hand (docs/solvers.md, issue 29). Each part prints its rows as
//! CSV (case, method, parameter, error, seconds, seconds_spread, evaluations) when it ends;
//! progress goes to stderr.
//!
//!   cargo run --release --example bem_parts -- sweep 512 1024   # iterations and Tamaas rows
//!   cargo run --release --example bem_parts -- case 1024 1 periodic 600 0,4,8,11  # one sweep
//!   cargo run --release --example bem_parts -- thesis 2         # D = 2.6, 513², alternating
//!   cargo run --release --example bem_parts -- step 8192 3      # spectral periodic N², 3 steps
//!
//! `step N K`: the bench's periodic spectral surface (H = 0.8, L = 0.1 mm, λ_r = L/4,
//! λ_s = L/64, Rq = 0.1 µm) on N × N cells, K displacement steps to δ = 1.5 Rq at relative
//! tolerance 1e-10: seconds and iterations per step, the peak resident memory (VmHWM) against
//! the solver's estimate (`bem::drivers::estimate_bytes`).

use roughcontact::bem::drivers::estimate_bytes;
use roughcontact::bem::solver::surface_problem;
use roughcontact::bem::{Boundary, CgSettings, CgState, Control};
use roughcontact::bench::{bem_sweep, peak_rss_bytes, BenchRow};
use roughcontact::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};
use std::time::Instant;

fn print(rows: &[BenchRow]) {
    for r in rows {
        println!(
            "\"{}\",{},{},{:e},{:.4},{:.4},{}",
            r.case,
            r.method,
            r.parameter,
            r.error,
            r.seconds,
            r.seconds_spread,
            r.evaluations.map(|e| e.to_string()).unwrap_or_default()
        );
    }
}

fn step(n: usize, k: usize) -> roughcontact::error::Result<()> {
    let rq = 1e-7;
    let params = SpectralParams {
        hurst: 0.8,
        length: 1e-4,
        rolloff: 0.25e-4,
        cutoff: 1e-4 / 64.0,
        amplitude: SpectralAmplitude::Rq(rq),
        seed: 1,
    };
    let start = Instant::now();
    let map = HeightMap::generate(&SurfaceKind::Spectral(params), n)?;
    let mut problem = surface_problem(&map, Boundary::Periodic, 2.2e11)?;
    drop(map);
    eprintln!("step {n}²: surface and problem {:.1} s", start.elapsed().as_secs_f64());
    let set = CgSettings { tolerance: 1e-10, max_iterations: 10_000, hardness: f64::INFINITY };
    let mut state = CgState::new(problem.cells());
    state.follow_branch();
    for j in 1..=k {
        let d = 1.5 * rq * j as f64 / k as f64;
        let t = Instant::now();
        let s = problem.step(Control::Approach(d), &set, &mut state)?;
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        println!(
            "step {n}² {j}/{k}: δ {d:e} A_c/A_0 {:.4} iterations {} seconds {:.2} load {}",
            s.contact_fraction,
            s.iterations,
            t.elapsed().as_secs_f64(),
            load.trim()
        );
    }
    println!(
        "step {n}²: peak RSS {:.3} GB, estimate {:.3} GB",
        peak_rss_bytes().unwrap_or(0) as f64 / 1e9,
        estimate_bytes(n, n, Boundary::Periodic) as f64 / 1e9
    );
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: usize| args.get(i).and_then(|v| v.parse().ok()).unwrap_or(d);
    let result = match args.first().map(String::as_str) {
        Some("sweep") => {
            let grids: Vec<usize> = args[1..].iter().filter_map(|v| v.parse().ok()).collect();
            grids.iter().try_for_each(|&g| bem_sweep::sweeps(&[g]).map(|r| print(&r)))
        }
        Some("case") => {
            // case G SURFACE(0 spectral, 1 W-M) periodic|free OLD_BUDGET_S [TAMAAS_STEPS: all|none|0,3,7]
            let boundary = match args.get(3).map(String::as_str) {
                Some("free") => Boundary::Free,
                _ => Boundary::Periodic,
            };
            let budget = args.get(4).and_then(|v| v.parse().ok()).unwrap_or(f64::INFINITY);
            let steps: Option<Vec<usize>> = match args.get(5).map(String::as_str) {
                None | Some("none") => None,
                Some("all") => Some(Vec::new()),
                Some(list) => Some(list.split(',').filter_map(|v| v.parse().ok()).collect()),
            };
            bem_sweep::sweep_case(num(1, 512), num(2, 0), boundary, budget, steps.as_deref()).map(|r| print(&r))
        }
        Some("thesis") => bem_sweep::thesis_case(513, num(1, 2)).map(|r| print(&r)),
        Some("step") => step(num(1, 4096), num(2, 3)),
        _ => {
            eprintln!("error: usage: bem_parts sweep G... | case G SURFACE periodic|free OLD_BUDGET_S [all|none|K,K..] | thesis REPEATS | step N STEPS");
            std::process::exit(2);
        }
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
