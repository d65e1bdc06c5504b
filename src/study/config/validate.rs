//! Range and consistency checks of a parsed study or case file. Every error names the key
//! (`surface[1].dimension`) and its line (through [`Locator`]).

use super::locate::{at, child, item, key, KeyPart, Locator};
use super::schema::{DynamicsSpec, MaterialSpec, StaticSpec, SurfaceDefaults, SurfaceSpec};
use super::StudyConfig;
use crate::error::{Error, Result};
use crate::fit::FitOptions;
use std::collections::HashSet;

/// A missing value required by the kind, at the table it belongs in.
fn missing_here(e: Error, loc: &Locator, here: &[KeyPart]) -> Error {
    match e {
        e @ Error::MissingValue { .. } => loc.error(here, &e.to_string()),
        e => e,
    }
}

/// The values the surface's kind requires and their ranges, at `here` (`surface[i]`).
/// A measured surface (read by [`super::measured::load`]) has only its grid to check here.
pub fn surface(s: &SurfaceSpec, d: &SurfaceDefaults, here: &[KeyPart], loc: &Locator) -> Result<()> {
    let grid = s.grid(d);
    if grid < 2 {
        return Err(loc.error(&child(here, "grid"), &format!("{grid}: need >= 2 points per side")));
    }
    if s.measured.is_some() {
        return Ok(());
    }
    let kind = s.kind(d, 0).map_err(|e| missing_here(e, loc, here))?;
    if s.ridge_start.is_some_and(|r| r > 1) {
        return Err(loc.error(&child(here, "ridge_start"), "must be 0 or 1"));
    }
    kind.validate().map_err(|e| loc.relay(e, here, &SurfaceSpec::file_key))
}

/// The values the material's kind requires and their ranges, at `here` (`material[i]`).
pub fn material(m: &MaterialSpec, here: &[KeyPart], loc: &Locator) -> Result<()> {
    let mat = m.material().map_err(|e| missing_here(e, loc, here))?;
    mat.validate().map_err(|e| loc.relay(e, here, &|f| f.to_string()))
}

/// `[static]`: enough steps for a fit, δ_max > 0, the mesh settings.
pub fn statics(s: &StaticSpec, loc: &Locator) -> Result<()> {
    if s.steps < 3 {
        return Err(loc.error(&key(&["static", "steps"]), &format!("{}: need >= 3 steps for a fit", s.steps)));
    }
    if !(s.delta_max.is_finite() && s.delta_max > 0.0) {
        return Err(loc.error(&key(&["static", "delta_max"]), &format!("{}: must be > 0 (m)", s.delta_max)));
    }
    let m = &s.mesh;
    for (f, ok, v) in [
        ("refinement", m.refinement >= 1, m.refinement.to_string()),
        ("layers", m.layers >= 1, m.layers.to_string()),
        ("grading", m.grading >= 1.0, m.grading.to_string()),
        ("order", m.order == 1 || m.order == 2, m.order.to_string()),
    ] {
        if !ok {
            return Err(loc.error(
                &key(&["static", "mesh", f]),
                &format!("{v}: out of range (refinement, layers >= 1; grading >= 1; order 1 or 2)"),
            ));
        }
    }
    Ok(())
}

/// `[fit]` (the window was checked when parsed).
pub fn fit(f: &FitOptions, loc: &Locator) -> Result<()> {
    if f.tolerance.is_nan() || f.tolerance <= 0.0 {
        return Err(loc.error(&key(&["fit", "tolerance"]), &format!("{}: must be > 0", f.tolerance)));
    }
    if f.smoothing < 1 || f.segments < 2 {
        return Err(loc.error(
            &key(&["fit", if f.smoothing < 1 { "smoothing" } else { "segments" }]),
            "smoothing >= 1, segments >= 2",
        ));
    }
    Ok(())
}

/// A name that becomes part of a file name: letters, digits, '-', '_', '.', not starting
/// with '.' (so never `..` or a path), at most 100 characters.
pub fn file_name_ok(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name.chars().all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch))
}

/// Unique, non-empty names of `table`'s entries.
fn names<'a>(table: &str, what: &str, names: impl Iterator<Item = &'a String>, loc: &Locator) -> Result<()> {
    let mut seen = HashSet::new();
    for (i, name) in names.enumerate() {
        if !seen.insert(name) {
            return Err(loc.error(&at(table, i, "name"), &format!("duplicate {what} name '{name}'")));
        }
        if name.is_empty() {
            return Err(loc.error(&item(table, i), "missing value `name`"));
        }
        if !file_name_ok(name) {
            return Err(loc.error(
                &at(table, i, "name"),
                &format!("'{name}': use letters, digits, '-', '_', '.' only, not starting with '.' (it names files)"),
            ));
        }
    }
    Ok(())
}

/// The whole study file.
pub fn study(cfg: &StudyConfig, loc: &Locator) -> Result<()> {
    if cfg.study.seeds < 1 {
        return Err(loc.error(&key(&["study", "seeds"]), "must be >= 1"));
    }
    names("surface", "surface", cfg.surface.iter().map(|s| &s.name), loc)?;
    for (i, s) in cfg.surface.iter().enumerate() {
        surface(s, &cfg.surface_defaults, &item("surface", i), loc)?;
    }
    names("material", "material", cfg.material.iter().map(|m| &m.name), loc)?;
    for (i, m) in cfg.material.iter().enumerate() {
        material(m, &item("material", i), loc)?;
    }
    cases(cfg, loc)?;
    statics(&cfg.statics, loc)?;
    super::validate_more::study(cfg, loc)?;
    fit(&cfg.fit, loc)?;
    let is_case = |c: &String| cfg.case.iter().any(|k| &k.name == c);
    if let Some(c) = cfg.quick.dynamics_cases.iter().flatten().find(|c| !is_case(c)) {
        return Err(loc.error(&key(&["quick", "dynamics_cases"]), &format!("no [[case]] named '{c}'")));
    }
    if let Some(d) = &cfg.dynamics {
        dynamics(d, &is_case, loc)?;
    }
    if let Some(m) = &cfg.map {
        crate::study::map::validate(m, cfg, loc)?;
    }
    match &cfg.adhesion {
        Some(a) => crate::study::adhesion::validate(a, cfg, loc),
        None => Ok(()),
    }
}

/// `[[case]]`: unique names usable in file names, existing surface and material.
fn cases(cfg: &StudyConfig, loc: &Locator) -> Result<()> {
    let mut seen = HashSet::new();
    for (i, c) in cfg.case.iter().enumerate() {
        if !seen.insert(&c.name) {
            return Err(loc.error(&at("case", i, "name"), &format!("duplicate case name '{}'", c.name)));
        }
        if !file_name_ok(&c.name) {
            return Err(loc.error(
                &at("case", i, "name"),
                &format!(
                    "'{}': use letters, digits, '-', '_', '.' only, not starting with '.' (it names files)",
                    c.name
                ),
            ));
        }
        if !cfg.surface.iter().any(|s| s.name == c.surface) {
            return Err(loc.error(&at("case", i, "surface"), &format!("no [[surface]] named '{}'", c.surface)));
        }
        if !cfg.material.iter().any(|m| m.name == c.material) {
            return Err(loc.error(&at("case", i, "material"), &format!("no [[material]] named '{}'", c.material)));
        }
    }
    Ok(())
}

/// `[dynamics]`: ζ ≥ 0, enough u₀ points, frequency ranges, forcing levels and Model II runs.
fn dynamics(d: &DynamicsSpec, is_case: &dyn Fn(&String) -> bool, loc: &Locator) -> Result<()> {
    if !(d.damping_ratio >= 0.0 && d.damping_ratio.is_finite()) {
        return Err(loc.error(&key(&["dynamics", "damping_ratio"]), &format!("{}: must be >= 0", d.damping_ratio)));
    }
    if d.u0_points < 3 {
        return Err(loc.error(&key(&["dynamics", "u0_points"]), "must be >= 3"));
    }
    let omega_ok = |o: [f64; 2]| o[0] > 0.0 && o[1] > o[0] && o[1].is_finite();
    if let Some(m1) = &d.model1 {
        if !omega_ok(m1.omega) {
            return Err(loc.error(&key(&["dynamics", "model1", "omega"]), "need 0 < omega[0] < omega[1], finite"));
        }
        if let Some(f) = m1.forcing.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
            return Err(loc.error(&key(&["dynamics", "model1", "forcing"]), &format!("{f}: F̂ must be finite and > 0")));
        }
    }
    if let Some(m2) = &d.model2 {
        if !omega_ok(m2.omega) {
            return Err(loc.error(&key(&["dynamics", "model2", "omega"]), "need 0 < omega[0] < omega[1], finite"));
        }
        for (i, r) in m2.run.iter().enumerate() {
            let mut run = key(&["dynamics", "model2", "run"]);
            run.push(KeyPart::Index(i));
            if !(r.z.is_finite() && r.z > 0.0) {
                return Err(loc.error(&child(&run, "z"), &format!("{}: Z must be finite and > 0", r.z)));
            }
            if let Some(c) = r.cases.iter().find(|c| !is_case(c)) {
                return Err(loc.error(&child(&run, "cases"), &format!("no [[case]] named '{c}'")));
            }
        }
    }
    Ok(())
}
