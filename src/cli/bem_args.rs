//! The `static --solver bem` flags and run: boundary, CG tolerance, load control, pressure cap,
//! and the maps of the last step: pressure, gap (PNG, and SVG with axes in µm, a labelled colour
//! bar and the load in the title) and the contact mask (PNG, SVG).

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::bem::{AdhesionLaw, BemOptions, BemResult, BemSolver, Boundary, HARDNESS_FACTOR};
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
    /// BEM: adhesive interaction law (maugis: --work, --stress; exponential: --work, --range).
    #[arg(long, value_enum)]
    pub adhesion: Option<AdhesionArg>,
    /// BEM adhesion: work of adhesion w (J/m², >= 0).
    #[arg(long, allow_negative_numbers = true)]
    pub work: Option<f64>,
    /// BEM adhesion (maugis): cohesive stress σ₀ (Pa); the range is h₀ = w/σ₀.
    #[arg(long, allow_negative_numbers = true)]
    pub stress: Option<f64>,
    /// BEM adhesion (exponential): decay length ρ of the energy -w e^(-g/ρ) (m).
    #[arg(long, allow_negative_numbers = true)]
    pub range: Option<f64>,
    /// BEM: after the approach to --delta-max, go back down until the surfaces separate.
    #[arg(long)]
    pub retract: bool,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdhesionArg {
    /// Maugis-Dugdale: constant attraction σ₀ up to the gap h₀ = w/σ₀.
    Maugis,
    /// Exponential: energy -w e^(-g/ρ) (Tamaas's form).
    Exponential,
}

impl BemArgs {
    /// The adhesive law of the flags, or None; a one-line error for a missing or stray flag.
    pub fn law(&self) -> Result<Option<AdhesionLaw>> {
        let Some(kind) = self.adhesion else {
            for (flag, v) in [("--work", self.work), ("--stress", self.stress), ("--range", self.range)] {
                if v.is_some() {
                    bail!("{flag} is a parameter of --adhesion: give --adhesion maugis or exponential");
                }
            }
            return Ok(None);
        };
        let Some(work) = self.work else { bail!("--adhesion needs --work W (J/m²)") };
        let law = match kind {
            AdhesionArg::Maugis => {
                if self.range.is_some() {
                    bail!("--range is for --adhesion exponential; maugis takes --stress (h₀ = w/σ₀)");
                }
                let Some(stress) = self.stress else { bail!("--adhesion maugis needs --stress S0 (Pa)") };
                AdhesionLaw::Maugis { work, stress }
            }
            AdhesionArg::Exponential => {
                if self.stress.is_some() {
                    bail!("--stress is for --adhesion maugis; exponential takes --range RHO (m)");
                }
                let Some(range) = self.range else { bail!("--adhesion exponential needs --range RHO (m)") };
                AdhesionLaw::Exponential { work, range }
            }
        };
        law.validate()?;
        Ok(Some(law))
    }
}

/// Solve with the BEM; writes the maps of the last step (3D) into `dir`: pressure and gap as
/// PNG and SVG, the contact mask (p > 0) as contact.png and contact.svg. Returns the result,
/// the map files and a note on the plastic model.
pub fn solve(a: &BemArgs, case: &ContactCase, dir: &OutputDir) -> Result<(BemResult, Vec<String>, String)> {
    let boundary = match a.boundary {
        BoundaryArg::Periodic => Boundary::Periodic,
        BoundaryArg::Free => Boundary::Free,
    };
    let adhesion = a.law()?;
    let options = BemOptions {
        boundary,
        tolerance: a.tolerance,
        hardness: a.hardness,
        adhesion,
        retract: a.retract,
        ..BemOptions::default()
    };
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
    let mut files = if result.rows > 1 { write_maps(&result, case, dir)? } else { Vec::new() };
    if let (true, Some(p)) = (result.rows > 1, result.sweep.as_ref().and_then(|s| s.pressure_at_pull_off.as_ref())) {
        let path = dir.file("pressure_pull_off.png");
        heat_map_png(&path, result.rows, result.cols, p, "net pressure at the pull-off force (tension < 0)", "Pa")
            .context("writing pressure_pull_off.png")?;
        files.push(path.display().to_string());
    }
    Ok((result, files, note))
}

/// The per-step BEM extras for the JSON curve (with `branch` and `attractive_area` of an
/// adhesive or retract sweep).
pub fn step_json(result: &BemResult, i: usize) -> serde_json::Value {
    let s = &result.steps[i];
    let mut v = json!({"contact_fraction": s.contact_fraction, "cg_iterations": s.iterations, "plastic_points": s.plastic_points});
    if let (Some(sw), Some(o)) = (&result.sweep, v.as_object_mut()) {
        let st = &sw.steps[i];
        o.insert("branch".into(), json!(st.branch.name()));
        o.insert("attractive_area".into(), json!(st.attractive_area * result.depth));
        o.insert("adhesion_iterations".into(), json!(st.report.outer));
    }
    v
}

/// The sweep's top-level JSON keys: pull_off_force, jump_in, pull_off, hysteresis_energy
/// (forces and energies for the depth L on a profile).
pub fn sweep_json(result: &BemResult, law: Option<&AdhesionLaw>, e_star: f64) -> serde_json::Value {
    let Some(sw) = &result.sweep else { return json!({}) };
    let d = result.depth;
    let events = |ev: &[roughcontact::bem::adhesive_sweep::Event]| -> Vec<serde_json::Value> {
        ev.iter()
            .map(|e| json!({"delta": e.delta, "force": e.force * d, "force_before": e.force_before * d, "patches_before": e.patches_before, "patches_after": e.patches_after}))
            .collect()
    };
    json!({
        "pull_off_force": sw.pull_off_force.map(|f| f * d),
        "jump_in": events(&sw.jump_in),
        "pull_off": events(&sw.pull_off),
        "hysteresis_energy": sw.hysteresis_energy.map(|w| w * d),
        "loop_mismatch": sw.loop_mismatch.map(|w| w * d),
        "adhesion": law.map(|l| json!({"law": l.name(), "work": l.work(), "peak_stress": l.peak_stress(), "range": l.range(), "cohesive_length": l.cohesive_length(e_star)})),
    })
}

/// The maps of the last step: pressure and gap (PNG, SVG) and the contact mask (PNG, SVG),
/// each SVG rendered before any file is written.
fn write_maps(result: &BemResult, case: &ContactCase, dir: &OutputDir) -> Result<Vec<String>> {
    use roughcontact::plot::field_map::{field_map_svg, mask_png, mask_svg, FieldMap};
    let (rows, cols, h) = (result.rows, result.cols, case.surface.spacing());
    let last = result.curve.points.last().context("no step to map")?;
    let at = match &result.sweep {
        // An approach-retract sweep maps the state at δ_max (the net pressure, tension < 0).
        Some(_) => format!("δ_max = {:.4e} m (net pressure, tension < 0)", case.delta_max),
        None => format!("δ = {:.4e} m, P = {:.4e} N", last.delta, last.force),
    };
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
        // PNG text is Latin-1: plain titles here, the SVGs carry δ and P.
        (
            "pressure.png",
            &result.pressure,
            if result.sweep.is_some() {
                "net pressure at delta_max (tension < 0)"
            } else {
                "pressure at the last step"
            },
            "Pa",
        ),
        ("gap.png", &result.gap, if result.sweep.is_some() { "gap at delta_max" } else { "gap at the last step" }, "m"),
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
