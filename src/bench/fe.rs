//! Work against error of the built-in FE contact solver.
//!
//! - Hertz (the sample of `fe::samples`, the tests' problem): DOFs, time and the largest
//!   deviation from P = (4/3) E' R^(1/2) δ^(3/2) over the curve, per mesh refinement.
//! - The thesis-sized rough case (SPEC.md §2: WM D = 2.4, G = 1.36e-11 m, L = 1 µm, 50 × 50
//!   grid, 3D, 20 steps), elastic and bilinear (Y = 250 MPa, E_t = 10 GPa): DOFs, time per
//!   step, peak memory, and the error of the final force against a reference on a mesh refined
//!   twice in plan (same layers). `quick` shrinks the case to an 8 × 8 grid and 5 steps, and Hertz to two meshes.
//!   The bilinear reference runs Newton on four times the DOFs: slow at full size.

use super::{peak_rss_bytes, time_it, BenchRow};
use crate::error::Result;
use crate::fe::samples::HertzSample;
use crate::fe::solver::{case_mesh, solve_on_mesh};
use crate::fe::{ContactCase, ForceCurve, Material, MeshSpec, Space};
use crate::surface::{HeightMap, SurfaceKind, WmParams};

pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let mut rows = hertz(quick)?;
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

/// The thesis-sized rough case with `grid` points per side and `steps` steps (thesis: 50, 20).
pub fn thesis_case(grid: usize, steps: usize, material: Material) -> Result<ContactCase> {
    let kind = SurfaceKind::Wm(WmParams { ridges: 10, seed: 1, ..WmParams::default() /* thesis D, G, L, L_s, γ */ });
    let surface = HeightMap::generate(&kind, grid)?;
    Ok(ContactCase { surface, space: Space::ThreeD, mesh: MeshSpec::default(), material, delta_max: 1e-8, steps })
}

fn thesis(quick: bool) -> Result<Vec<BenchRow>> {
    let (grid, steps) = if quick { (8, 5) } else { (50, 20) };
    let materials = [
        ("elastic", Material::Elastic { young: 200e9, poisson: 0.3 }),
        ("bilinear", Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 250e6, tangent_modulus: 10e9 }),
    ];
    let mut rows = Vec::new();
    for (name, material) in materials {
        let case = thesis_case(grid, steps, material)?;
        let refined = ContactCase { mesh: MeshSpec { refinement: 2, ..case.mesh.clone() }, ..case.clone() };
        let solve = |c: &ContactCase| -> Result<ForceCurve> { solve_on_mesh(&case_mesh(c)?, c, &mut |_| {}) };
        let (t, spread, curve) = time_it(0, || solve(&case));
        let curve = curve?;
        let reference = solve(&refined)?;
        let p = curve.points.last().map(|p| p.force).unwrap_or(0.0);
        let p_ref = reference.points.last().map(|p| p.force).unwrap_or(0.0);
        rows.push(BenchRow {
            case: format!("thesis WM D=2.4 {grid}x{grid} 3D {steps} steps {name}: |P/P_ref - 1| at δ_max, reference refine=2; seconds per step = seconds/{steps}"),
            method: "builtin-3d-hex8".into(),
            parameter: format!("grid={grid} refine=1 layers={}", case.mesh.layers),
            error: (p - p_ref).abs() / p_ref.max(f64::MIN_POSITIVE),
            seconds: t,
            seconds_spread: spread,
            evaluations: Some(curve.dofs as u64),
            peak_memory_bytes: peak_rss_bytes(),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    /// The quick benchmark runs and reports finite errors for every row.
    #[test]
    fn quick_bench_runs() {
        let rows = super::run(true).unwrap();
        assert_eq!(rows.len(), 4);
        assert!(rows.iter().all(|r| r.error.is_finite() && r.evaluations.unwrap() > 0));
        // Hertz rows: within 5 % (the tests' tolerance).
        assert!(rows[..2].iter().all(|r| r.error < 0.05), "{rows:?}");
    }
}
