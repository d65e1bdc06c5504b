//! `roughcontact static`: the force-displacement curve P(δ) of the rough block pressed by a
//! rigid flat, its power-law fit P* = k (δ*)^n over a stated window, force.csv and a log-log
//! plot with the fit.

use super::{OutputArgs, SurfaceArgs};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::fe::{ContactCase, Material, MeshSpec, Mesher, Space};
use roughcontact::plot::{LinePlot, Style};
use roughcontact::surface::HeightMap;
use serde_json::json;
use std::path::PathBuf;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpaceArg {
    /// Plane strain in the x-z plane (forces for the full depth L).
    #[value(name = "2d")]
    TwoD,
    /// Full 3D block.
    #[value(name = "3d")]
    ThreeD,
    /// 2D when the surface varies in x only, else 3D.
    Auto,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum MaterialArg {
    Elastic,
    /// Von Mises with bilinear isotropic hardening (--yield, --tangent).
    Bilinear,
}

/// Which contact solver runs the case.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverArg {
    /// The built-in FE solver (no external program).
    Builtin,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum MesherArg {
    Builtin,
    Gmsh,
}

#[derive(Args, Debug)]
pub struct StaticCmd {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    /// Read the height map from a CSV file (columns x,y,z) instead of generating it.
    #[arg(long = "surface", value_name = "FILE.csv")]
    pub surface_file: Option<PathBuf>,
    /// Model space; auto picks plane strain when the surface varies in x only.
    #[arg(long, value_enum, default_value_t = SpaceArg::Auto)]
    pub space: SpaceArg,
    #[arg(long, value_enum, default_value_t = MaterialArg::Elastic)]
    pub material: MaterialArg,
    /// Young's modulus E (Pa).
    #[arg(long, default_value_t = 200e9, allow_negative_numbers = true)]
    pub young: f64,
    /// Poisson's ratio ν.
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    pub poisson: f64,
    /// Yield strength Y (Pa), bilinear material.
    #[arg(long = "yield", default_value_t = 250e6, allow_negative_numbers = true)]
    pub yield_strength: f64,
    /// Tangent modulus E_t (Pa), bilinear material; 0 = perfectly plastic.
    #[arg(long = "tangent", default_value_t = 10e9, allow_negative_numbers = true)]
    pub tangent_modulus: f64,
    /// Final interference δ_max of the flat (m).
    #[arg(long, allow_negative_numbers = true)]
    pub delta_max: f64,
    /// Number of equal displacement steps.
    #[arg(long, default_value_t = 20)]
    pub steps: usize,
    #[arg(long, value_enum, default_value_t = SolverArg::Builtin)]
    pub solver: SolverArg,
    /// Subdivisions of each surface-grid cell in x and y.
    #[arg(long, default_value_t = 1)]
    pub refine: usize,
    /// Element layers through the depth.
    #[arg(long, default_value_t = 12)]
    pub layers: usize,
    /// Thickness ratio of the bottom layer to the top layer (≥ 1).
    #[arg(long, default_value_t = 8.0)]
    pub grading: f64,
    #[arg(long, value_enum, default_value_t = MesherArg::Builtin)]
    pub mesher: MesherArg,
    /// Fit window: lowest δ as a fraction of δ_max.
    #[arg(long, default_value_t = 0.1)]
    pub fit_from: f64,
    /// Fit window: highest δ as a fraction of δ_max.
    #[arg(long, default_value_t = 1.0)]
    pub fit_to: f64,
    #[command(flatten)]
    pub out: OutputArgs,
}

pub fn run(a: StaticCmd) -> Result<()> {
    a.out.check()?;
    if !(a.fit_from >= 0.0 && a.fit_from < a.fit_to && a.fit_to <= 1.0) {
        bail!("invalid fit window --fit-from {} --fit-to {}: need 0 <= from < to <= 1", a.fit_from, a.fit_to);
    }
    let map = match &a.surface_file {
        Some(p) => HeightMap::read_csv(p).with_context(|| format!("reading --surface {}", p.display()))?,
        None => a.surface.height_map()?,
    };
    let (space, space_note) = match a.space {
        SpaceArg::TwoD => (Space::TwoD, "plane strain (2D, --space 2d)".to_string()),
        SpaceArg::ThreeD => (Space::ThreeD, "3D (--space 3d)".to_string()),
        SpaceArg::Auto if map.is_extruded_in_y() => {
            (Space::TwoD, "the surface varies in x only: plane strain (2D), forces for the full depth L".to_string())
        }
        SpaceArg::Auto => (Space::ThreeD, "the surface varies in x and y: 3D".to_string()),
    };
    let material = match a.material {
        MaterialArg::Elastic => Material::Elastic { young: a.young, poisson: a.poisson },
        MaterialArg::Bilinear => Material::Bilinear {
            young: a.young,
            poisson: a.poisson,
            yield_strength: a.yield_strength,
            tangent_modulus: a.tangent_modulus,
        },
    };
    let mesher = match a.mesher {
        MesherArg::Builtin => Mesher::Builtin,
        MesherArg::Gmsh => Mesher::Gmsh,
    };
    let case = ContactCase {
        surface: map,
        space,
        mesh: MeshSpec { mesher, refinement: a.refine, layers: a.layers, grading: a.grading, order: 1 },
        material,
        delta_max: a.delta_max,
        steps: a.steps,
    };
    case.validate()?;
    let curve = match a.solver {
        SolverArg::Builtin => {
            let mesh = roughcontact::fe::solver::case_mesh(&case)?;
            let bar = a.out.progress(case.steps as u64, "static");
            let c = roughcontact::fe::solve_on_mesh(&mesh, &case, &mut |_| bar.inc(1))?;
            bar.finish_and_clear();
            c
        }
    };
    let norm = curve.normalized();
    let (lo, hi) = (a.fit_from * a.delta_max, a.fit_to * a.delta_max);
    let window: Vec<(f64, f64)> = curve
        .points
        .iter()
        .zip(&norm)
        .filter(|(p, _)| p.delta >= lo * (1.0 - 1e-12) && p.delta <= hi * (1.0 + 1e-12))
        .map(|(_, n)| *n)
        .collect();
    let fit = roughcontact::fit::power_law(&window);
    let dir = a.out.create()?;
    let rows: Vec<Vec<f64>> = curve
        .points
        .iter()
        .zip(&norm)
        .map(|(p, n)| vec![p.delta, p.force, n.0, n.1, p.contact_nodes.unwrap_or(0) as f64, p.contact_area.unwrap_or(0.0)])
        .collect();
    let csv = dir.write_csv("force.csv", &["delta", "force", "delta_star", "force_star", "contact_nodes", "contact_area"], &rows)?;
    let positive: Vec<(f64, f64)> = norm.iter().cloned().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
    let mut plot = LinePlot::new(&format!("P*(δ*), {} solver", curve.solver), "δ* = δ / L", "P* = P / (A₀ E')").log_log();
    plot.add("FE", positive, Style::Points, 0);
    if let Some(f) = &fit {
        let fitted: Vec<(f64, f64)> = window.iter().map(|p| (p.0, f.eval(p.0))).collect();
        plot.add(&format!("fit k = {:.4}, n = {:.4}", f.k, f.n), fitted, Style::Solid, 1);
    }
    let svg = dir.file("force.svg");
    plot.save(&svg)?;
    let curve_json: Vec<serde_json::Value> = curve
        .points
        .iter()
        .zip(&norm)
        .map(|(p, n)| json!({"delta": p.delta, "force": p.force, "delta_star": n.0, "force_star": n.1, "contact_nodes": p.contact_nodes, "contact_area": p.contact_area}))
        .collect();
    let fit_json = fit.map(|f| json!({"k": f.k, "n": f.n, "r2": f.r2, "k_ci": f.k_ci, "n_ci": f.n_ci, "points": f.points}));
    let files = [csv.display().to_string(), svg.display().to_string()];
    let v = json!({
        "curve": curve_json,
        "fit": fit_json,
        "fit_window": {"delta_from": lo, "delta_to": hi},
        "dofs": curve.dofs,
        "seconds": curve.seconds,
        "solver": curve.solver,
        "space": if space == Space::TwoD { "2d" } else { "3d" },
        "space_note": space_note,
        "peak_memory_bytes": curve.peak_memory_bytes,
        "files": files,
    });
    let last = curve.points.last().expect("at least one step");
    let fit_text = match fit {
        Some(f) => format!("P* = {:.6} (δ*)^{:.6}  (R² = {:.6}, n 95% CI [{:.4}, {:.4}], {} points)", f.k, f.n, f.r2, f.n_ci[0], f.n_ci[1], f.points),
        None => "no fit: fewer than 2 points with P > 0 in the window".to_string(),
    };
    let human = format!(
        "static: {space_note}\nsolver {}, {} DOFs, {} steps in {:.2} s\nδ_max = {:e} m: P = {:e} N, {} nodes in contact, area {:e} m²\nfit over δ in [{lo:e}, {hi:e}] m: {fit_text}\nwrote {}\n",
        curve.solver,
        curve.dofs,
        curve.points.len(),
        curve.seconds,
        last.delta,
        last.force,
        last.contact_nodes.unwrap_or(0),
        last.contact_area.unwrap_or(0.0),
        files.join(", "),
    );
    a.out.emit(&v, &human);
    Ok(())
}
