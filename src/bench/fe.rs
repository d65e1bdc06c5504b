//! Work against error of the built-in FE contact solver.
//!
//! - Hertz (the sample of `fe::samples`, the tests' problem): DOFs, time and the largest
//!   deviation from P = (4/3) E' R^(1/2) δ^(3/2) over the curve, per mesh refinement.
//! - Plane strain (2D, exact for a surface that varies in x only): the thesis's WM surface with
//!   M = 1, refined in plan and depth together, against the finest mesh: the 2D rows show what
//!   modelling only what the scene needs costs.
//! - The thesis-sized rough case (docs/theory.md §2 static contact: WM D = 2.4, G = 1.36e-11 m, L = 1 µm, 50 × 50
//!   grid, 3D, 20 steps), elastic and bilinear (Y = 250 MPa, E_t = 10 GPa): DOFs, time per
//!   step, Newton iterations, factorisations, peak memory, and the error of the final force
//!   against the same case on a mesh refined twice in plan (same layers). `quick` shrinks the
//!   case to an 8 × 8 grid and 5 steps, Hertz and 2D to two meshes.
//!
//! The full run takes tens of minutes: the bilinear reference alone has 4 × the DOFs.

use super::{peak_rss_bytes, reset_peak_rss, time_it, BenchRow};
use crate::error::Result;
use crate::fe::samples::HertzSample;
use crate::fe::solver::{case_mesh, solve_detailed, solve_on_mesh, Work};
use crate::fe::{ContactCase, ForceCurve, Material, MeshSpec, Space};
use crate::surface::{HeightMap, SurfaceKind, WmParams};
use std::time::Instant;

pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let mut rows = hertz(quick)?;
    rows.extend(plane_strain(quick)?);
    rows.extend(thesis(quick)?);
    Ok(rows)
}

fn hertz(quick: bool) -> Result<Vec<BenchRow>> {
    let s = HertzSample::default();
    let case = s.elastic_case()?;
    let fines: &[usize] = if quick { &[6, 8] } else { &[6, 8, 12, 16] };
    let mut rows = Vec::new();
    for &fine in fines {
        let mesh = s.mesh(fine)?;
        reset_peak_rss();
        let (t, spread, curve) = time_it(1, || solve_on_mesh(&mesh, &case, &mut |_| {}));
        let mut curve = curve?;
        HertzSample::full_block(&mut curve);
        rows.push(BenchRow {
            case: format!("Hertz quarter block a_max = {} L, max |P/P_Hertz - 1| over the curve", s.contact_fraction),
            method: "builtin-3d-hex8".into(),
            parameter: format!("fine={fine}"),
            error: s.max_error(&curve),
            seconds: t,
            seconds_spread: spread,
            evaluations: Some(curve.dofs as u64),
            peak_memory_bytes: peak_rss_bytes(),
        });
    }
    Ok(rows)
}

/// The thesis's WM surface with one ridge (varies in x only), in plane strain.
pub fn profile_case(grid: usize, steps: usize, refinement: usize, material: Material) -> Result<ContactCase> {
    let kind = SurfaceKind::Wm(WmParams { ridges: 1, seed: 1, ..WmParams::default() });
    let surface = HeightMap::generate(&kind, grid)?;
    let base = MeshSpec::default();
    let mesh = MeshSpec { refinement, layers: base.layers * refinement, ..base };
    Ok(ContactCase { surface, space: Space::TwoD, mesh, material, delta_max: 1e-8, steps })
}

fn plane_strain(quick: bool) -> Result<Vec<BenchRow>> {
    let (levels, finest): (&[usize], usize) = if quick { (&[1, 2], 4) } else { (&[1, 2, 4], 8) };
    let (grid, steps) = (50, if quick { 5 } else { 20 });
    let materials = [("elastic", steel()), ("bilinear", steel_bilinear())];
    let mut rows = Vec::new();
    for (name, material) in materials {
        let reference = final_force(&solve_case(&profile_case(grid, steps, finest, material)?)?);
        for &r in levels {
            let case = profile_case(grid, steps, r, material)?;
            reset_peak_rss();
            let (t, spread, curve) = time_it(1, || solve_case(&case));
            let curve = curve?;
            rows.push(BenchRow {
                case: format!("thesis WM M=1 profile {grid} points, 2D plane strain, {steps} steps {name}: |P/P_ref - 1| at δ_max, reference refine={finest}"),
                method: "builtin-2d-quad4".into(),
                parameter: format!("refine={r} layers={}", case.mesh.layers),
                error: relative(final_force(&curve), reference),
                seconds: t,
                seconds_spread: spread,
                evaluations: Some(curve.dofs as u64),
                peak_memory_bytes: peak_rss_bytes(),
            });
        }
    }
    Ok(rows)
}

/// The thesis-sized rough case with `grid` points per side and `steps` steps (thesis: 50, 20).
pub fn thesis_case(grid: usize, steps: usize, material: Material) -> Result<ContactCase> {
    let kind =
        SurfaceKind::Wm(WmParams { ridges: 10, seed: 1, ..WmParams::default() /* thesis D, G, L, L_s, γ */ });
    let surface = HeightMap::generate(&kind, grid)?;
    Ok(ContactCase { surface, space: Space::ThreeD, mesh: MeshSpec::default(), material, delta_max: 1e-8, steps })
}

fn thesis(quick: bool) -> Result<Vec<BenchRow>> {
    let (grid, steps) = if quick { (8, 5) } else { (50, 20) };
    let mut rows = Vec::new();
    for (name, material) in [("elastic", steel()), ("bilinear", steel_bilinear())] {
        let case = thesis_case(grid, steps, material)?;
        let mesh = case_mesh(&case)?;
        reset_peak_rss();
        let start = Instant::now();
        let (curve, infos) = solve_detailed(&mesh, &case, &mut |_| {})?;
        let seconds = start.elapsed().as_secs_f64();
        let peak = peak_rss_bytes();
        drop(mesh);
        eprintln!(
            "bench fe: thesis {name} {grid}x{grid}: {} DOFs, {seconds:.1} s; reference refine=2 next",
            curve.dofs
        );
        let refined = ContactCase { mesh: MeshSpec { refinement: 2, ..case.mesh.clone() }, ..case.clone() };
        let reference = solve_case(&refined)?;
        let work = Work::total(curve.dofs, &infos);
        rows.push(BenchRow {
            case: format!("thesis WM D=2.4 {grid}x{grid} 3D {steps} steps {name}: |P/P_ref - 1| at δ_max, reference refine=2 ({} DOFs)", reference.dofs),
            method: "builtin-3d-hex8".into(),
            parameter: format!(
                "grid={grid} refine=1 layers={} s/step={:.2} newton={} factorisations={} cg={}",
                case.mesh.layers,
                seconds / steps as f64,
                work.newton_iterations, work.factorizations, work.cg_iterations,
            ),
            error: relative(final_force(&curve), final_force(&reference)),
            seconds,
            seconds_spread: 0.0,
            evaluations: Some(curve.dofs as u64),
            peak_memory_bytes: peak,
        });
    }
    Ok(rows)
}

fn steel() -> Material {
    Material::Elastic { young: 200e9, poisson: 0.3 }
}

fn steel_bilinear() -> Material {
    Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 250e6, tangent_modulus: 10e9 }
}

fn solve_case(case: &ContactCase) -> Result<ForceCurve> {
    solve_on_mesh(&case_mesh(case)?, case, &mut |_| {})
}

fn final_force(curve: &ForceCurve) -> f64 {
    curve.points.last().map(|p| p.force).unwrap_or(0.0)
}

fn relative(value: f64, reference: f64) -> f64 {
    (value - reference).abs() / reference.abs().max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    /// The quick benchmark runs, reports finite errors for every row, and the 2D error falls
    /// with refinement.
    #[test]
    fn quick_bench_runs() {
        let rows = super::run(true).unwrap();
        assert_eq!(rows.len(), 8);
        assert!(rows.iter().all(|r| r.error.is_finite() && r.evaluations.unwrap() > 0));
        // Hertz rows: within 5 % (the tests' tolerance).
        assert!(rows[..2].iter().all(|r| r.error < 0.05), "{rows:?}");
        for pair in rows[2..6].chunks(2) {
            assert!(pair[1].error < pair[0].error, "2D refinement: {pair:?}");
        }
    }
}
