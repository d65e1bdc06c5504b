//! Gmsh: the block with the rough top of a [`HeightMap`](crate::surface::HeightMap) from
//! `templates/block.geo` (tested with Gmsh 4.8.4), meshed by the `gmsh` program.
//!
//! Geometry (built-in kernel): 3D, the block [0, L]² × [-L, z(x, y)] whose top is made of the
//! 2 (N-1)² plane triangles through the grid points (so the top nodes lie exactly on the
//! height map), planar sides whose top edge is the grid polyline, a planar bottom z = -L;
//! 2D (plane strain), the section y = 0, drawn in Gmsh's x-y plane as (x, z). Physical
//! groups: bottom 1, top 2, sides 3, block 10. Mesh size h_top = spacing / refinement at the
//! top grid points, h_bottom = min(h_top · grading, L / 2) at the bottom corners.

use super::process::{render, write_file, Invocation, Program, RunOutcome};
use super::{number_list, top_heights, DEFAULT_TIMEOUT};
use crate::error::Result;
use crate::fe::case::{ContactCase, Space};
use std::path::{Path, PathBuf};
use std::time::Duration;

pub const GEO_TEMPLATE: &str = include_str!("../../templates/block.geo");
/// The geometry file name in a work dir or deck.
pub const GEO_FILE: &str = "block.geo";

/// Output mesh formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// MSH 4.1 (roughcontact's reader, FEniCSx).
    Msh41,
    /// MSH 2.2 (FreeFEM's gmshload3 reads only this).
    Msh22,
    /// Abaqus/CalculiX input with an NSET per physical group.
    Inp,
}

impl MeshFormat {
    pub fn gmsh_name(self) -> &'static str {
        match self {
            MeshFormat::Msh41 => "msh41",
            MeshFormat::Msh22 => "msh22",
            MeshFormat::Inp => "inp",
        }
    }
    /// The mesh file name used in work dirs and decks.
    pub fn file_name(self) -> &'static str {
        match self {
            MeshFormat::Msh41 => "block.msh",
            MeshFormat::Msh22 => "block22.msh",
            MeshFormat::Inp => "block_gmsh.inp",
        }
    }
}

/// The Gmsh program and its time limit.
#[derive(Debug, Clone)]
pub struct Gmsh {
    pub program: Program,
    pub timeout: Duration,
}

impl Default for Gmsh {
    fn default() -> Self {
        Gmsh { program: Program::new("gmsh", "gmsh"), timeout: DEFAULT_TIMEOUT }
    }
}

/// Mesh sizes (h_top, h_bottom) for `case` (m).
pub fn mesh_sizes(case: &ContactCase) -> (f64, f64) {
    let top = case.surface.spacing() / case.mesh.refinement as f64;
    (top, (top * case.mesh.grading).min(0.5 * case.surface.length).max(top))
}

/// The `.geo` text for `case`.
pub fn geo(case: &ContactCase) -> Result<String> {
    case.validate()?;
    let case = &*case.on_closed_grid();
    let hm = &case.surface;
    let (lc_top, lc_bottom) = mesh_sizes(case);
    render(
        GEO_TEMPLATE,
        &[
            ("dim", if case.space == Space::ThreeD { "3" } else { "2" }.to_string()),
            ("n", hm.n.to_string()),
            ("length", format!("{:e}", hm.length)),
            ("coords", number_list(&hm.coords())),
            ("heights", number_list(&top_heights(case))),
            ("lc_top", format!("{lc_top:e}")),
            ("lc_bottom", format!("{lc_bottom:e}")),
            ("order", case.mesh.order.to_string()),
        ],
    )
}

impl Gmsh {
    /// The command that meshes `block.geo` into `format` with element order `order`.
    pub fn invocation(&self, case: &ContactCase, format: MeshFormat, order: usize) -> Invocation {
        self.scaled_invocation(case, format, order, None)
    }

    /// As [`Gmsh::invocation`], the written coordinates multiplied by `scale` (a unit change).
    pub fn scaled_invocation(
        &self,
        case: &ContactCase,
        format: MeshFormat,
        order: usize,
        scale: Option<f64>,
    ) -> Invocation {
        let dim = if case.space == Space::ThreeD { "-3" } else { "-2" };
        let order = order.to_string();
        let mut args = vec![dim, GEO_FILE, "-setnumber", "order", &order];
        let scale = scale.map(|s| format!("{s:e}"));
        if let Some(s) = &scale {
            args.extend(["-setnumber", "scale", s]);
        }
        args.extend(["-format", format.gmsh_name(), "-o", format.file_name()]);
        Invocation::new(self.program.clone(), &args, &format!("gmsh-{}", format.gmsh_name()), self.timeout)
    }

    /// Write `block.geo` into `dir` and mesh it; returns the mesh path and the run.
    /// `order` overrides the case's element order (FreeFEM takes a linear mesh and P2).
    pub fn mesh(
        &self,
        case: &ContactCase,
        dir: &Path,
        format: MeshFormat,
        order: usize,
    ) -> Result<(PathBuf, RunOutcome)> {
        self.mesh_scaled(case, dir, format, order, None)
    }

    /// As [`Gmsh::mesh`], the written coordinates multiplied by `scale`.
    pub fn mesh_scaled(
        &self,
        case: &ContactCase,
        dir: &Path,
        format: MeshFormat,
        order: usize,
        scale: Option<f64>,
    ) -> Result<(PathBuf, RunOutcome)> {
        write_file(dir, GEO_FILE, &geo(case)?)?;
        let inv = self.scaled_invocation(case, format, order, scale);
        let run = inv.run(dir)?;
        let path = dir.join(format.file_name());
        let ok = std::fs::metadata(&path).map(|m| m.len() > 0).unwrap_or(false);
        if !ok {
            return Err(inv.failure(dir, &format!("exit 0 but no mesh {}", path.display())));
        }
        Ok((path, run))
    }
}
