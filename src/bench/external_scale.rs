//! Same-mesh timings of every FE solver on the thesis-sized 3D case (WM D = 2.4, M = 10,
//! 50 × 50 grid, 20 steps to δ_max = 10 nm; the Gmsh mesh all solvers share), elastic and
//! bilinear (Y = 250 MPa, E_t = 10 GPa): built-in, CalculiX, FreeFEM, FEniCSx at 1 and 2 MPI
//! ranks; and the scale-out rows: a larger case (100 × 100) with FEniCSx at 1 and 2 ranks beside
//! the built-in solver on the same mesh. Seconds include the Gmsh run; peak memory is the
//! summed resident set of the solver's process tree (built-in: this process's peak resident
//! set, reset before its run). The error column is the largest relative force difference from
//! the built-in solver on that mesh. A solver that fails or hits its time limit
//! ([`BENCH_TIMEOUT`] in the full bench) gets a row "not finished: why" with the seconds until
//! it stopped and no error (NaN); a built-in failure leaves the whole case out. `quick`: 9 × 9
//! and 13 × 13 grids, 4 steps. Each run happens once (minutes each at full size).

use super::BenchRow;
use crate::external::{CalculiX, FenicsX, FreeFem};
use crate::fe::case::{ContactCase, ContactSolver, ForceCurve, Material, MeshSpec, Mesher, Space, WorkDir};
use crate::solvers::BuiltinOnGmsh;
use crate::surface::{HeightMap, SurfaceKind, WmParams};
use std::time::{Duration, Instant};

fn case(grid: usize, steps: usize, material: Material) -> Option<ContactCase> {
    let kind = SurfaceKind::Wm(WmParams { ridges: 10, seed: 1, ..WmParams::default() });
    let surface = HeightMap::generate(&kind, grid).ok()?;
    Some(ContactCase {
        surface,
        space: Space::ThreeD,
        mesh: MeshSpec { mesher: Mesher::Gmsh, refinement: 1, layers: 1, grading: 8.0, order: 1 },
        material,
        delta_max: 1e-8,
        steps,
    })
}

/// One case of the table: its label, the case and the built-in reference on its mesh.
struct Group {
    label: String,
    case: ContactCase,
    reference: ForceCurve,
}

/// A row of the table for `group`.
fn row(group: &Group, method: &str, parameter: String, error: f64, seconds: f64, dofs: Option<u64>) -> BenchRow {
    BenchRow {
        case: format!("{}, error vs builtin-gmsh", group.label),
        method: method.to_string(),
        parameter,
        error,
        seconds,
        seconds_spread: 0.0,
        evaluations: dofs,
        peak_memory_bytes: None,
    }
}

/// One row: the solver's curve against the reference, or "not finished" with the seconds until
/// it stopped (its timeout or failure) and why.
fn measure(group: &Group, s: &dyn ContactSolver) -> BenchRow {
    let label = &group.label;
    let start = Instant::now();
    match WorkDir::temporary().and_then(|w| s.solve(&group.case, &w)) {
        Ok(c) => {
            let error = c
                .points
                .iter()
                .zip(&group.reference.points)
                .filter(|(_, q)| q.force > 0.0)
                .map(|(p, q)| ((p.force - q.force) / q.force).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "bench external: {label} {}: {} DOFs, {:.1} s, peak {:?} B, error {error:.2e}",
                c.solver, c.dofs, c.seconds, c.peak_memory_bytes
            );
            let dofs = Some(c.dofs as u64);
            BenchRow {
                peak_memory_bytes: c.peak_memory_bytes,
                ..row(group, &c.solver, format!("dofs={}", c.dofs), error, c.seconds, dofs)
            }
        }
        Err(e) => {
            let seconds = start.elapsed().as_secs_f64();
            eprintln!("bench external: {label} {}: not finished after {seconds:.1} s: {e}", s.name());
            let why: String = e.to_string().chars().take(120).collect();
            row(group, s.name(), format!("not finished: {why}"), f64::NAN, seconds, None)
        }
    }
}

/// The built-in reference on the case's Gmsh mesh and its row, with its peak memory (this
/// process's peak resident set, reset before the run where Linux allows). None when it fails
/// (the case is then left out).
fn group(label: String, case: ContactCase) -> Option<(Group, BenchRow)> {
    let reset = super::reset_peak_rss();
    let reference = match WorkDir::temporary().and_then(|w| BuiltinOnGmsh::default().solve(&case, &w)) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("bench external: builtin-gmsh on {label}: {e}");
            return None;
        }
    };
    let peak = reference.peak_memory_bytes.or(if reset { super::peak_rss_bytes() } else { None });
    eprintln!(
        "bench external: {label} {}: {} DOFs, {:.1} s, peak {peak:?} B",
        reference.solver, reference.dofs, reference.seconds
    );
    let g = Group { label, case, reference };
    let (dofs, seconds) = (g.reference.dofs, g.reference.seconds);
    let r = BenchRow {
        peak_memory_bytes: peak,
        ..row(&g, &g.reference.solver, format!("dofs={dofs}"), 0.0, seconds, Some(dofs as u64))
    };
    Some((g, r))
}

/// Each external program's time limit in the full bench: a run that needs longer is a row
/// "not finished" (2 cores shared with other work: minutes per solve at 40 k DOFs).
pub const BENCH_TIMEOUT: Duration = Duration::from_secs(900);

/// The thesis-sized rows (every solver, elastic and bilinear) and the scale-out rows. The
/// quick solvers run first on every case (built-in, CalculiX, FreeFEM), FEniCSx at 1 and 2
/// ranks last, so that a bench stopped early still has the quick rows.
pub fn scale_out(quick: bool) -> Vec<BenchRow> {
    let (grid, large, steps) = if quick { (9, 13, 4) } else { (50, 100, 20) };
    let timeout = if quick { crate::external::DEFAULT_TIMEOUT } else { BENCH_TIMEOUT };
    let elastic = Material::Elastic { young: 200e9, poisson: 0.3 };
    let bilinear = Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 250e6, tangent_modulus: 10e9 };
    let calculix = CalculiX { timeout, ..CalculiX::default() };
    let freefem = FreeFem { timeout, ..FreeFem::default() };
    let fenicsx = FenicsX { timeout, ..FenicsX::default() };
    let fenicsx2 = FenicsX { timeout, ..FenicsX::parallel(2) };
    let cases = [
        (format!("thesis WM M=10 {grid}x{grid} 3D {steps} steps elastic, same Gmsh mesh"), grid, elastic, true),
        (format!("thesis WM M=10 {grid}x{grid} 3D {steps} steps bilinear, same Gmsh mesh"), grid, bilinear, true),
        (format!("scale-out WM M=10 {large}x{large} 3D {steps} steps elastic, same Gmsh mesh"), large, elastic, false),
    ];
    let mut table: Vec<(Group, Vec<BenchRow>)> = Vec::new();
    for (label, n, material, every) in cases {
        let Some(c) = case(n, steps, material) else { continue };
        let Some((g, reference_row)) = group(label, c) else { continue };
        let mut rows = vec![reference_row];
        if every {
            rows.push(measure(&g, &calculix));
            rows.push(measure(&g, &freefem));
        }
        table.push((g, rows));
    }
    for (g, rows) in &mut table {
        rows.push(measure(g, &fenicsx));
        rows.push(measure(g, &fenicsx2));
    }
    table.into_iter().flat_map(|(_, rows)| rows).collect()
}
