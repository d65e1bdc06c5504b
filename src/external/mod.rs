//! External solvers (Gmsh, FEniCSx, FreeFEM, CalculiX): write a deck from a template in
//! `templates/`, run the program in a work dir, parse its reaction forces into a
//! [`ForceCurve`]. Every solver solves the same [`ContactCase`] as the built-in one (docs/theory.md §2 static contact:
//! block L × L × L, bottom fixed, rigid frictionless flat starting at the highest top node and
//! moving down by δ_i = i δ_max / steps; P(δ) = total normal reaction, positive in
//! compression) on the same Gmsh mesh (`gmsh::mesh`).
//!
//! Contact enforcement: FEniCSx and FreeFEM use a nodal primal-dual active set on the top
//! nodes (exact: gap = 0 on active nodes, reaction ≥ 0, gap ≥ 0 elsewhere); CalculiX uses its
//! unilateral gap elements (GAPUNI) from every top node to the flat, a penalty of stiffness
//! `calculix::PENALTY_FACTOR` · E · h per node (h = top mesh size), which reproduces the active
//! set to ~5e-5 relative. Any failure is an [`Error::External`]; no partial curve is returned.
//!
//! The registry of solvers by name, and the built-in solver on the Gmsh mesh, are in
//! `crate::solvers`.

pub mod calculix;
pub mod fenicsx;
pub mod freefem;
pub mod gmsh;
pub mod process;
pub mod provenance;
pub mod regression;
pub mod tamaas;
pub mod tamaas_adhesion;

use crate::error::{Error, Result};
use crate::fe::case::{ContactCase, ForceCurve, ForcePoint, Space};
use std::path::Path;
use std::time::Duration;

pub use calculix::CalculiX;
pub use fenicsx::FenicsX;
pub use freefem::FreeFem;
pub use gmsh::{Gmsh, MeshFormat};
pub use process::{Invocation, Program, RunOutcome};
pub use provenance::Provenance;
pub use tamaas::Tamaas;

/// Default wall-clock limit of one external run.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(1800);

/// The flat's starting height Z0: the highest point of the top (3D: the whole height map;
/// 2D: the section y = 0, i.e. `z(x_i, y_0)`).
pub fn flat_start(case: &ContactCase) -> f64 {
    top_heights(case).into_iter().fold(f64::NEG_INFINITY, f64::max)
}

/// The heights the mesh's top passes through: the grid (3D) or the row j = 0 (2D).
pub fn top_heights(case: &ContactCase) -> Vec<f64> {
    let hm = &case.surface;
    match case.space {
        Space::ThreeD => hm.z.clone(),
        Space::TwoD => (0..hm.n).map(|i| hm.at(i, 0)).collect(),
    }
}

/// Numbers as a comma-separated list, each exact to round trip.
pub fn number_list(values: &[f64]) -> String {
    values.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(", ")
}

/// Parse the CSV written by the FEniCSx and FreeFEM scripts
/// (`step,delta,force,contact_nodes,iterations,dofs`) into force points and the DOF count
/// (through the `csv` crate; errors name file and line), checking that every step of `case`
/// is there with its δ.
pub fn parse_curve_csv(
    path: &Path,
    case: &ContactCase,
    invocation: &Invocation,
    workdir: &Path,
) -> Result<(Vec<ForcePoint>, usize)> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| invocation.failure(workdir, &format!("output {} missing ({e})", path.display())))?;
    let bad = |line: usize, msg: &str| Error::Parse { path: path.to_path_buf(), line, message: msg.to_string() };
    let mut reader =
        csv::ReaderBuilder::new().has_headers(false).trim(csv::Trim::All).flexible(true).from_reader(text.as_bytes());
    let mut records = reader.records();
    let line_of = |r: &csv::StringRecord| r.position().map_or(1, |p| p.line() as usize);
    let csv_error = |e: csv::Error| bad(e.position().map_or(1, |p| p.line() as usize), &e.to_string());
    const HEADER: [&str; 6] = ["step", "delta", "force", "contact_nodes", "iterations", "dofs"];
    match records.next().transpose().map_err(csv_error)? {
        Some(h) if h.iter().eq(HEADER) => {}
        _ => return Err(bad(1, "expected the header step,delta,force,contact_nodes,iterations,dofs")),
    }
    let deltas = case.deltas();
    let mut points = Vec::new();
    let mut dofs = 0;
    for record in records {
        let f = record.map_err(csv_error)?;
        let i = line_of(&f) - 1;
        if f.iter().all(str::is_empty) {
            continue;
        }
        if f.len() != 6 {
            return Err(bad(i + 1, "expected 6 comma-separated fields"));
        }
        let num = |k: usize| f[k].parse::<f64>().ok().filter(|v| v.is_finite());
        let (Some(delta), Some(force)) = (num(1), num(2)) else {
            return Err(bad(i + 1, "delta or force is not a finite number"));
        };
        let (Ok(nc), Ok(n)) = (f[3].parse::<usize>(), f[5].parse::<usize>()) else {
            return Err(bad(i + 1, "contact_nodes or dofs is not an integer"));
        };
        let k = points.len();
        if k >= deltas.len() || (delta - deltas[k]).abs() > 1e-9 * case.delta_max {
            return Err(bad(
                i + 1,
                &format!(
                    "step {} has delta {delta:e}, expected {:e}",
                    k + 1,
                    deltas.get(k).copied().unwrap_or(f64::NAN)
                ),
            ));
        }
        dofs = n;
        points.push(ForcePoint { delta, force, contact_nodes: Some(nc), contact_area: None });
    }
    if points.len() != deltas.len() {
        return Err(bad(
            text.lines().count(),
            &format!("{} steps in the output, expected {}", points.len(), deltas.len()),
        ));
    }
    Ok((points, dofs))
}

/// The finished curve of one external run.
pub fn curve(name: &str, case: &ContactCase, points: Vec<ForcePoint>, dofs: usize, run: &RunOutcome) -> ForceCurve {
    let l = case.surface.length;
    ForceCurve {
        solver: name.to_string(),
        points,
        length: l,
        nominal_area: l * l,
        e_star: case.material.e_star(),
        dofs,
        seconds: run.seconds,
        peak_memory_bytes: run.peak_memory_bytes,
    }
}

/// A solver's deck in a directory: the mesh command (already run; none for the half-space
/// solver Tamaas), the solver command and the output file it writes.
#[derive(Debug, Clone)]
pub struct Deck {
    /// The Gmsh command and its run, when the solver takes a mesh.
    pub mesh: Option<(Invocation, RunOutcome)>,
    pub run: Invocation,
    /// Output file name in the deck dir.
    pub output: &'static str,
    /// One line on what it computes.
    pub description: &'static str,
    /// The program versions the deck was tested with (written into run.sh).
    pub tested_with: &'static str,
}

impl Deck {
    /// Mesh and solver runs together: summed wall time, larger peak memory.
    pub fn total(&self, solve: &RunOutcome) -> RunOutcome {
        let Some((_, mesh_run)) = &self.mesh else { return solve.clone() };
        let peak = match (mesh_run.peak_memory_bytes, solve.peak_memory_bytes) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        RunOutcome { seconds: mesh_run.seconds + solve.seconds, peak_memory_bytes: peak, ..solve.clone() }
    }

    /// `run.sh`: the exact solver command line, run from the deck dir.
    pub fn run_sh(&self) -> String {
        let mesh = match &self.mesh {
            Some((inv, _)) => format!("# The mesh was made by: {}\n", inv.command_line()),
            None => String::new(),
        };
        format!(
            "#!/bin/sh\n# {}\n# Tested with: {}\n{mesh}set -e\ncd \"$(dirname \"$0\")\"\n{}\n",
            self.description,
            self.tested_with,
            self.run.command_line()
        )
    }
}

/// The small rough-block case of the external tests and benchmark: a Weierstrass-Mandelbrot
/// surface (docs/theory.md §1 surface values, 3 ridges, seed 7) on a `grid` × `grid` height map, Gmsh
/// mesh of linear tetrahedra (refinement 1, grading 4), δ_max = 0.3 (z_max - z_min) in 4 steps.
pub fn sample_rough_case(material: crate::fe::case::Material, grid: usize) -> Result<ContactCase> {
    use crate::fe::case::{MeshSpec, Mesher};
    use crate::surface::{HeightMap, SurfaceKind, WmParams};
    let surface = HeightMap::generate(&SurfaceKind::Wm(WmParams { ridges: 3, seed: 7, ..WmParams::default() }), grid)?;
    let s = surface.stats();
    Ok(ContactCase {
        surface,
        space: Space::ThreeD,
        mesh: MeshSpec { mesher: Mesher::Gmsh, refinement: 1, layers: 1, grading: 4.0, order: 1 },
        material,
        delta_max: 0.3 * (s.z_max - s.z_min),
        steps: 4,
    })
}
