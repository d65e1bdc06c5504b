//! FreeFEM (4.9, Debian's freefem++ and libfreefem++): the contact case by
//! `templates/contact.edp`.
//!
//! Solves the linear-elastic 3D block of SPEC.md §2 on the Gmsh mesh (MSH 2.2, the only
//! version `gmshload3` reads; always the linear mesh, with P1 or P2 elements on it, which for
//! the straight-sided Gmsh tetrahedra is the same discretisation as Gmsh's order-2 mesh);
//! contact by a nodal primal-dual active set on the top nodes (exact penalty tgv = 1e30 for
//! the active constraints, gap tolerance 1e-10 δ_max), each solve by MUMPS. P = Σ λ_i.
//! Plane strain and elastic-plastic cases are refused.

use super::gmsh::{Gmsh, MeshFormat};
use super::process::{render, write_file, Invocation, Program};
use super::{curve, flat_start, number_list, parse_curve_csv, Deck, DEFAULT_TIMEOUT};
use crate::error::{Error, Result};
use crate::fe::case::{ContactCase, ContactSolver, ForceCurve, Material, Space, WorkDir};
use std::path::Path;
use std::time::Duration;

pub const TEMPLATE: &str = include_str!("../../templates/contact.edp");
pub const SCRIPT: &str = "contact.edp";
pub const OUTPUT: &str = "curve_freefem.csv";

#[derive(Debug, Clone)]
pub struct FreeFem {
    pub program: Program,
    /// FreeFEM's plugin folder (the packaged freefem++.pref points to a missing one).
    pub load_path: String,
    pub gmsh: Gmsh,
    pub timeout: Duration,
}

impl Default for FreeFem {
    fn default() -> Self {
        FreeFem {
            program: Program::new("FreeFem++", "freefem++ libfreefem++"),
            load_path: "/usr/lib/freefem++".into(),
            gmsh: Gmsh::default(),
            timeout: DEFAULT_TIMEOUT,
        }
    }
}

impl FreeFem {
    /// The `.edp` script for `case`, reading `mesh_file` and writing [`OUTPUT`].
    pub fn script(case: &ContactCase, mesh_file: &str) -> Result<String> {
        case.validate()?;
        if let Material::Bilinear { .. } = case.material {
            return Err(Error::param(
                "material",
                "bilinear",
                "the FreeFEM script is linear elastic only (use calculix for plasticity)",
            ));
        }
        if case.space == Space::TwoD {
            return Err(Error::param("space", "2d", "the FreeFEM script is 3D only (use fenicsx for plane strain)"));
        }
        render(
            TEMPLATE,
            &[
                ("mesh_file", mesh_file.to_string()),
                ("output", OUTPUT.to_string()),
                ("fe", if case.mesh.order == 2 { "P2" } else { "P1" }.to_string()),
                ("young", format!("{:e}", case.material.young())),
                ("poisson", format!("{:e}", case.material.poisson())),
                ("flat_start", format!("{:e}", flat_start(case))),
                ("deltas", number_list(&case.deltas())),
                ("gap_tol", format!("{:e}", 1e-10 * case.delta_max)),
            ],
        )
    }

    fn invocation(&self) -> Invocation {
        Invocation::new(self.program.clone(), &["-nw", SCRIPT], "freefem", self.timeout)
            .with_env("FF_LOADPATH", &self.load_path)
    }

    /// Mesh with Gmsh (MSH 2.2, linear) and write the script into `dir`.
    pub fn prepare(&self, case: &ContactCase, dir: &Path) -> Result<Deck> {
        let script = Self::script(case, MeshFormat::Msh22.file_name())?;
        let (_, mesh_run) = self.gmsh.mesh(case, dir, MeshFormat::Msh22, 1)?;
        write_file(dir, SCRIPT, &script)?;
        Ok(Deck {
            mesh: self.gmsh.invocation(case, MeshFormat::Msh22, 1),
            mesh_run,
            run: self.invocation(),
            output: OUTPUT,
            description: "FreeFEM 4.9: linear elastic 3D block, rigid frictionless flat, nodal primal-dual active set on the top nodes, MUMPS.",
        })
    }
}

impl ContactSolver for FreeFem {
    fn name(&self) -> &str {
        "freefem"
    }
    fn solve(&self, case: &ContactCase, work: &WorkDir) -> Result<ForceCurve> {
        let dir = work.path();
        let deck = self.prepare(case, dir)?;
        let run = deck.run.run(dir)?;
        let (points, dofs) = parse_curve_csv(&dir.join(OUTPUT), case, &deck.run, dir)?;
        Ok(curve(self.name(), case, points, dofs, &deck.total(&run)))
    }
}
