//! The checks of a study file that span sections or guard the later stages: `[quick]`, the
//! surface defaults, the model space and δ_max against each surface, the dynamics point
//! counts and exponents. A value that passes here runs through every stage; each error names
//! the key and its line (through [`Locator`]).

use super::locate::{child, item, key, KeyPart, Locator};
use super::schema::{SpaceName, SurfaceKindName};
use super::StudyConfig;
use crate::error::Result;

/// Everything [`super::validate::study`] does not check itself.
pub fn study(cfg: &StudyConfig, loc: &Locator) -> Result<()> {
    quick(cfg, loc)?;
    let d = &cfg.surface_defaults;
    if d.ridge_start > 1 {
        return Err(
            loc.error(&key(&["surface_defaults", "ridge_start"]), &format!("{}: must be 0 or 1", d.ridge_start))
        );
    }
    if d.grid < 2 {
        return Err(loc.error(&key(&["surface_defaults", "grid"]), &format!("{}: need >= 2 points per side", d.grid)));
    }
    space_and_depth(cfg, loc)?;
    dynamics(cfg, loc)
}

/// `[quick]`: every reduced resolution still runs its stage.
fn quick(cfg: &StudyConfig, loc: &Locator) -> Result<()> {
    let q = &cfg.quick;
    for (field, value, min) in [
        ("grid", q.grid, 2),
        ("steps", q.steps, 3),
        ("layers", q.layers, 1),
        ("u0_points", q.u0_points, 3),
        ("omega_points", q.omega_points, 2),
    ] {
        if value < min {
            return Err(loc.error(&key(&["quick", field]), &format!("{value}: need >= {min}")));
        }
    }
    Ok(())
}

/// Plane strain only on surfaces that vary in x only; δ_max below every block edge L.
fn space_and_depth(cfg: &StudyConfig, loc: &Locator) -> Result<()> {
    for (i, s) in cfg.surface.iter().enumerate() {
        let used = cfg.case.iter().any(|c| c.surface == s.name);
        if !used {
            continue;
        }
        let ridges = s.ridges.unwrap_or(cfg.surface_defaults.ridges);
        let varies_in_y = match &s.measured {
            Some(_) => match cfg.measured_map(i, false, &cfg.statics.solver) {
                Some(Ok((map, _))) => !map.is_extruded_in_y(),
                Some(Err(e)) => return Err(loc.error(&item("surface", i), &e.to_string())),
                None => true,
            },
            None => s.kind == SurfaceKindName::Paraboloid || (s.kind == SurfaceKindName::Wm && ridges > 1),
        };
        if cfg.statics.space == SpaceName::TwoD && varies_in_y {
            return Err(loc.error(
                &key(&["static", "space"]),
                &format!(
                    "\"2d\" but [[surface]] '{}' (surface[{i}]) varies in y: plane strain would model only its \
                     section y = 0; use \"3d\" or ridges = 1",
                    s.name
                ),
            ));
        }
        let length = s.measured.as_ref().map_or(s.length.unwrap_or(cfg.surface_defaults.length), |m| m.length());
        if !(cfg.statics.delta_max < length) {
            return Err(loc.error(
                &key(&["static", "delta_max"]),
                &format!(
                    "{:e}: must be < the block edge L = {length:e} m of [[surface]] '{}' (the flat would pass through the block)",
                    cfg.statics.delta_max, s.name
                ),
            ));
        }
    }
    Ok(())
}

/// `[dynamics]`: point counts that give a curve, finite positive exponents, finite u₀.
fn dynamics(cfg: &StudyConfig, loc: &Locator) -> Result<()> {
    let Some(d) = &cfg.dynamics else { return Ok(()) };
    let exponent_ok = |n: &f64| n.is_finite() && *n > 0.0;
    if let Some(m1) = &d.model1 {
        if m1.points < 2 {
            return Err(loc.error(&key(&["dynamics", "model1", "points"]), &format!("{}: need >= 2", m1.points)));
        }
    }
    if let Some(m2) = &d.model2 {
        if m2.points < 2 {
            return Err(loc.error(&key(&["dynamics", "model2", "points"]), &format!("{}: need >= 2", m2.points)));
        }
        for (i, r) in m2.run.iter().enumerate() {
            let mut run = key(&["dynamics", "model2", "run"]);
            run.push(KeyPart::Index(i));
            if let Some(n) = r.exponents.iter().find(|n| !exponent_ok(n)) {
                return Err(loc.error(&child(&run, "exponents"), &format!("{n}: an exponent must be finite and > 0")));
            }
        }
    }
    if let Some(p) = &d.phase {
        if let Some(n) = p.exponents.iter().find(|n| !exponent_ok(n)) {
            return Err(loc.error(
                &key(&["dynamics", "phase", "exponents"]),
                &format!("{n}: an exponent must be finite and > 0"),
            ));
        }
        if let Some(u) = p.u0.iter().find(|u| !u.is_finite()) {
            return Err(loc.error(&key(&["dynamics", "phase", "u0"]), &format!("{u}: u0 must be finite")));
        }
    }
    Ok(())
}
