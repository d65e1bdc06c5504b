//! The `static --solver bem` flags and run: boundary, CG tolerance, load control, pressure cap,
//! and the maps of the last step: pressure, gap (PNG, and SVG with axes in µm, a labelled colour
//! bar and the load in the title) and the contact mask (PNG, SVG).

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::bem::{BemOptions, BemResult, BemSolver, Boundary, HARDNESS_FACTOR};
use roughcontact::fe::{ContactCase, Material};
use roughcontact::plot::png_map::heat_map_png;
use roughcontact::report::OutputDir;
use serde_json::json;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryArg {
    /// The surface is one period of an infinite surface.
    Periodic,
    /// An isolated patch on an infinite half-space (DC-FFT): compare with the FE and Hertz.
    Free,
}

/// Flags of the half-space BEM solver (`--solver bem`).
#[derive(Args, Debug, Clone)]
pub struct BemArgs {
    /// BEM: what lies beyond the grid.
    #[arg(long, value_enum, default_value_t = BoundaryArg::Periodic)]
    pub boundary: BoundaryArg,
    /// BEM: relative residual of the constrained CG.
    #[arg(long, default_value_t = BemOptions::default().tolerance)]
    pub tolerance: f64,
    /// BEM: load control, total forces P1,P2,... (N) instead of the δ schedule (--delta-max and
    /// --steps are then not used for the steps).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub load: Option<Vec<f64>>,
    /// BEM: pressure cap H (Pa); default ∞ for --material elastic, 2.8 Y for bilinear.
    #[arg(long, allow_negative_numbers = true)]
    pub hardness: Option<f64>,
}

/// Solve with the BEM; writes the maps of the last step (3D) into `dir`: pressure and gap as
/// PNG and SVG, the contact mask (p > 0) as contact.png and contact.svg. Returns the result,
/// the map files and a note on the plastic model.
pub fn solve(a: &BemArgs, case: &ContactCase, dir: &OutputDir) -> Result<(BemResult, Vec<String>, String)> {
    let boundary = match a.boundary {
        BoundaryArg::Periodic => Boundary::Periodic,
        BoundaryArg::Free => Boundary::Free,
    };
    let options = BemOptions { boundary, tolerance: a.tolerance, hardness: a.hardness, ..BemOptions::default() };
    let solver = BemSolver::new(options);
    let result = solver.solve_detailed(case, a.load.as_deref())?;
    let note = match (a.hardness, case.material) {
        (Some(h), _) => format!("pressure cap H = {h:e} Pa (given)"),
        (None, Material::Elastic { .. }) => "elastic (no pressure cap)".to_string(),
        (None, Material::Bilinear { yield_strength, .. }) => format!(
            "pressure cap H = {HARDNESS_FACTOR} Y = {:e} Pa (Tabor); the tangent modulus E_t is not in this model: use the FE for hardening",
            HARDNESS_FACTOR * yield_strength
        ),
    };
    let files = if result.rows > 1 { write_maps(&result, case, dir)? } else { Vec::new() };
    Ok((result, files, note))
}

/// The per-step BEM extras for the JSON curve.
pub fn step_json(result: &BemResult, i: usize) -> serde_json::Value {
    let s = &result.steps[i];
    json!({"contact_fraction": s.contact_fraction, "cg_iterations": s.iterations, "plastic_points": s.plastic_points})
}

/// The maps of the last step: pressure and gap (PNG, SVG) and the contact mask (PNG, SVG),
/// each SVG rendered before any file is written.
fn write_maps(result: &BemResult, case: &ContactCase, dir: &OutputDir) -> Result<Vec<String>> {
    use roughcontact::plot::field_map::{field_map_svg, mask_png, mask_svg, FieldMap};
    let (rows, cols, h) = (result.rows, result.cols, case.surface.spacing());
    let last = result.curve.points.last().context("no step to map")?;
    let at = format!("δ = {:.4e} m, P = {:.4e} N", last.delta, last.force);
    let mask: Vec<bool> = result.pressure.iter().map(|p| *p > 0.0).collect();
    let in_contact = mask.iter().filter(|m| **m).count();
    let titles = [
        format!("pressure at {at}"),
        format!("gap at {at}"),
        format!("contact at {at}: {in_contact} of {} points", mask.len()),
    ];
    let field = |title, values, label, factor| FieldMap { title, values, rows, cols, spacing: h, label, factor };
    let svgs = [
        field_map_svg(&field(titles[0].as_str(), result.pressure.as_slice(), "p (Pa)", 1.0))?,
        field_map_svg(&field(titles[1].as_str(), result.gap.as_slice(), "gap (nm)", 1e9))?,
        mask_svg(&titles[2], &mask, rows, cols, h)?,
    ];
    let mut files = Vec::new();
    for (name, values, title, unit) in [
        ("pressure.png", &result.pressure, "pressure at the last step", "Pa"),
        ("gap.png", &result.gap, "gap at the last step", "m"),
    ] {
        let path = dir.file(name);
        heat_map_png(&path, rows, cols, values, title, unit).with_context(|| format!("writing {name}"))?;
        files.push(path.display().to_string());
    }
    let path = dir.file("contact.png");
    mask_png(&path, &titles[2], &mask, rows, cols).context("writing contact.png")?;
    files.push(path.display().to_string());
    for (name, svg) in ["pressure.svg", "gap.svg", "contact.svg"].into_iter().zip(&svgs) {
        files.push(dir.write(name, svg.as_bytes())?.display().to_string());
    }
    Ok(files)
}
