//! The half-space CG's displacement sweeps of `bench --section bem` with and without the secant
//! predictor of the warm start ([`roughcontact::bem::secant`]): iterations per step against
//! the contact fraction, both in one process (docs/solvers.md, issue 29). Prints one Markdown
//! table row: case, A_c/A_0 (%) per step, the counts without and with the predictor (sum and
//! wall seconds) and the largest |P_with/P_without - 1| over the steps.
//!
//!   cargo run --release --example bem_predictor -- 1024 1 periodic   # grid, 0 spectral | 1 W-M, boundary

use roughcontact::bem::solver::surface_problem;
use roughcontact::bem::{Boundary, CgSettings, CgState, Control};
use roughcontact::bench::bem_sweep::{schedule, surfaces};
use roughcontact::surface::{HeightMap, SurfaceKind};
use std::time::Instant;

fn run(g: usize, surface: usize, boundary: Boundary) -> roughcontact::error::Result<String> {
    let (name, kind) = surfaces(g).swap_remove(surface.min(1));
    // g × g cells, as the bench: the first g of a closed W-M map of g + 1 nodes when periodic.
    let closed = matches!(kind, SurfaceKind::Wm(_));
    let n = if boundary == Boundary::Periodic && closed { g + 1 } else { g };
    let map = HeightMap::generate(&kind, n)?;
    let mut problem = surface_problem(&map, boundary, 2.2e11)?;
    let set = CgSettings { tolerance: 1e-10, max_iterations: 100_000, hardness: f64::INFINITY };
    let deltas = schedule(&problem.separation, boundary);
    let mut runs = Vec::new();
    for follow in [false, true] {
        let mut state = CgState::new(problem.cells());
        if follow {
            state.follow_branch();
        }
        let start = Instant::now();
        let mut steps = Vec::new();
        for &d in &deltas {
            steps.push(problem.step(Control::Approach(d), &set, &mut state)?);
        }
        runs.push((steps, start.elapsed().as_secs_f64()));
    }
    let counts = |k: usize| runs[k].0.iter().map(|s| s.iterations.to_string()).collect::<Vec<_>>().join(" ");
    let total = |k: usize| runs[k].0.iter().map(|s| s.iterations).sum::<usize>();
    let area = runs[1].0.iter().map(|s| format!("{:.3}", 100.0 * s.contact_fraction)).collect::<Vec<_>>().join(" ");
    let change = runs[0].0.iter().zip(&runs[1].0).map(|(a, b)| (b.force / a.force - 1.0).abs()).fold(0.0, f64::max);
    Ok(format!(
        "| {name}, {boundary:?}, {g}² | {area} | {} (Σ {}, {:.1} s) | {} (Σ {}, {:.1} s) | {change:.1e} |",
        counts(0),
        total(0),
        runs[0].1,
        counts(1),
        total(1),
        runs[1].1
    ))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let g = args.first().and_then(|v| v.parse().ok()).unwrap_or(512);
    let surface = args.get(1).and_then(|v| v.parse().ok()).unwrap_or(1);
    let boundary = match args.get(2).map(String::as_str).unwrap_or("periodic").parse::<Boundary>() {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    match run(g, surface, boundary) {
        Ok(row) => println!("{row}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
