//! The Maugis-Dugdale sphere on one grid against its closed form (issue 30, docs/solvers.md,
//! adhesion): the pull-off force and the load-approach curve of the approach-retract sweep in
//! displacement control, in Maugis's units (K = 4E*/3 = 1, w = 1/π, R = 1).
//!
//!   cargo run --release --example maugis_sphere -- LAMBDA CELLS HALF DELTA_MAX STEPS [rows]
//!
//! CELLS × CELLS cells on [-HALF, HALF]², δ from out of reach up to DELTA_MAX in STEPS steps and
//! back. Prints one line: λ, cells, cell size h, the pull-off force P̄ against the closed form's
//! minimum over the same δ samples and its exact minimum, the largest curve error over
//! |P̄_pull-off| (approach and retract), the contact radius and the cohesive zone c - a of the
//! closed form at the pull-off sample in cells, states, outer and CG iterations, seconds.
//! With `rows`, every retract state too.

use roughcontact::bem::adhesive::AdhesiveSettings;
use roughcontact::bem::adhesive_sweep::sweep;
use roughcontact::bem::{AdhesionLaw, Boundary, Branch, CgSettings, Problem};
use roughcontact::reference::maugis::MaugisSphere;
use std::f64::consts::PI;
use std::time::Instant;

const E_STAR: f64 = 0.75;
const R: f64 = 1.0;
const W: f64 = 1.0 / PI;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| -> f64 { a.get(i).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("argument {i}")) };
    let (lambda, cells, half, delta_max, steps) = (arg(0), arg(1) as usize, arg(2), arg(3), arg(4) as usize);
    let rows = a.get(5).is_some_and(|v| v == "rows");
    let md = MaugisSphere::with_lambda(E_STAR, R, W, lambda);
    let law = AdhesionLaw::Maugis { work: W, stress: md.stress };
    let h = 2.0 * half / cells as f64;
    let mut z = Vec::with_capacity(cells * cells);
    for i in 0..cells {
        for j in 0..cells {
            let (x, y) = ((i as f64 + 0.5) * h - half, (j as f64 + 0.5) * h - half);
            z.push(-(x * x + y * y) / (2.0 * R));
        }
    }
    // The separation is z_max - z: δ from the apex is the solver's δ less z_max (< 0).
    let top = z.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let mut problem = Problem::new(&z, cells, cells, (h, h), Boundary::Free, E_STAR, 1.0).unwrap();
    let set = AdhesiveSettings {
        cg: CgSettings { tolerance: 1e-10, max_iterations: 20_000, hardness: f64::INFINITY },
        tolerance: 1e-10,
        max_outer: 5000,
    };
    let t0 = Instant::now();
    let s = sweep(&mut problem, &law, delta_max, steps, true, &set).unwrap();
    let secs = t0.elapsed().as_secs_f64();
    let exact = md.pull_off_force();
    let (mut worst_a, mut worst_r, mut sampled) = (0.0f64, 0.0f64, 0.0f64);
    let (mut at_pull, mut outer, mut iters) = (None, 0, 0);
    for st in &s.steps {
        outer += st.report.outer;
        iters += st.report.iterations;
        if st.report.contact_points == 0 {
            continue;
        }
        let Some(m) = md.force_at(st.report.delta - top) else { continue };
        let e = (st.report.force - m.force).abs() / exact.abs();
        if st.branch == Branch::Retract {
            worst_r = worst_r.max(e);
            if m.force < sampled {
                sampled = m.force;
                at_pull = Some(m);
            }
            if rows {
                println!(
                    "  δ {:+.4} P {:+.5} MD {:+.5} err {:+.4} a/h {:.1} (MD {:.1}) c-a {:.2} cells, outer {}",
                    st.report.delta - top,
                    st.report.force,
                    m.force,
                    (st.report.force - m.force) / exact.abs(),
                    (st.contact_area / PI).sqrt() / h,
                    m.a / h,
                    (m.c - m.a) / h,
                    st.report.outer
                );
            }
        } else {
            worst_a = worst_a.max(e);
        }
    }
    let pull = s.pull_off_force.unwrap();
    let m = at_pull.unwrap();
    println!(
        "lambda {lambda} cells {cells} h {h:.4} dstep {:.4} pull {pull:.5} sampled {sampled:.5} exact {exact:.5} pull_err {:.4} curve_approach {worst_a:.4} curve_retract {worst_r:.4} a_cells {:.1} c-a_cells {:.2} states {} outer {outer} cg {iters} s {secs:.1}",
        delta_max / steps as f64,
        (pull / sampled - 1.0).abs(),
        m.a / h,
        (m.c - m.a) / h,
        s.steps.len()
    );
}
