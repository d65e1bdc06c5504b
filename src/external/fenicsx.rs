//! FEniCSx (dolfinx 0.5.2, Debian's python3-dolfinx): the contact case by
//! `templates/contact_fenicsx.py`, serially or under `mpirun -n N`.
//!
//! Solves the linear-elastic (3D or plane-strain) block of docs/theory.md §2 on the Gmsh MSH 4.1
//! mesh, elements P1 or P2; contact by a nodal primal-dual active set on the top nodes
//! (gap tolerance 1e-10 δ_max, reaction tolerance 1e-10 max λ). Elastic: K with the bottom
//! fixed is factorised once (MUMPS Cholesky) and the active set solves C_SS f_S = g_S with the
//! top compliance C = (K⁻¹)_top,top, whose columns are computed when a node first becomes active
//! and kept (the same discrete problem as prescribing u_S in K). P = Σ λ_i over the top nodes
//! (2D: per unit depth × L). Elastic-plastic (3D or plane
//! strain, P1 or P2): von Mises with linear isotropic hardening, radial return at the
//! quadrature points (one point for P1, exact; the degree-2 rule for P2, 3 points on a
//! triangle and 4 on a tetrahedron, as the built-in solver's Tri6/Tet10), plane strain with the
//! out-of-plane strain zero, consistent tangent (Simo & Hughes 1998, Box 3.2), Newton merged
//! with the active set (free residual ≤ 1e-9 of the reaction norm, active set unchanged),
//! each Newton step by CG on the tangent preconditioned by the last factorised one (MUMPS
//! Cholesky, symbolic analysis done once), refactorised when CG needs more than its budget.

use super::gmsh::{Gmsh, MeshFormat};
use super::process::{render, write_file, Invocation, Program};
use super::{curve, flat_start, number_list, parse_curve_csv, Deck, DEFAULT_TIMEOUT};
use crate::error::Result;
use crate::fe::case::{ContactCase, ContactSolver, ForceCurve, Material, Space, WorkDir};
use std::path::Path;
use std::time::Duration;

pub const TEMPLATE: &str = include_str!("../../templates/contact_fenicsx.py");
pub const SCRIPT: &str = "contact_fenicsx.py";
pub const OUTPUT: &str = "curve_fenicsx.csv";

/// The FEniCSx solver: the Python interpreter with dolfinx, optionally under mpirun.
#[derive(Debug, Clone)]
pub struct FenicsX {
    /// The interpreter that has dolfinx (Debian: /usr/bin/python3, not a venv's python3).
    pub python: Program,
    /// `mpirun`, used when `ranks` is Some(n ≥ 2).
    pub mpirun: Program,
    pub ranks: Option<usize>,
    pub gmsh: Gmsh,
    pub timeout: Duration,
}

impl Default for FenicsX {
    fn default() -> Self {
        FenicsX {
            python: Program::new("/usr/bin/python3", "python3-dolfinx"),
            mpirun: Program::new("mpirun", "openmpi-bin"),
            ranks: None,
            gmsh: Gmsh::default(),
            timeout: DEFAULT_TIMEOUT,
        }
    }
}

impl FenicsX {
    /// Under `mpirun -n ranks`.
    pub fn parallel(ranks: usize) -> FenicsX {
        FenicsX { ranks: Some(ranks), ..FenicsX::default() }
    }

    /// The script for `case`, reading `mesh_file` and writing [`OUTPUT`].
    pub fn script(case: &ContactCase, mesh_file: &str) -> Result<String> {
        case.validate()?;
        let (plastic, yield_strength, hardening) = match case.material {
            Material::Elastic { .. } => ("False", 0.0, 0.0),
            Material::Bilinear { yield_strength, .. } => {
                ("True", yield_strength, case.material.hardening_modulus().unwrap_or(0.0))
            }
        };
        let depth = if case.space == Space::TwoD { case.surface.length } else { 1.0 };
        render(
            TEMPLATE,
            &[
                ("mesh_file", mesh_file.to_string()),
                ("output", OUTPUT.to_string()),
                ("dim", if case.space == Space::ThreeD { "3" } else { "2" }.to_string()),
                ("order", case.mesh.order.to_string()),
                ("young", format!("{:e}", case.material.young())),
                ("poisson", format!("{:e}", case.material.poisson())),
                ("flat_start", format!("{:e}", flat_start(case))),
                ("deltas", number_list(&case.deltas())),
                ("depth", format!("{depth:e}")),
                ("gap_tol", format!("{:e}", 1e-10 * case.delta_max)),
                ("plastic", plastic.to_string()),
                ("yield_strength", format!("{yield_strength:e}")),
                ("hardening", format!("{hardening:e}")),
            ],
        )
    }

    fn invocation(&self) -> Invocation {
        let base = match self.ranks.filter(|&n| n >= 2) {
            Some(n) => {
                let n = n.to_string();
                Invocation::new(
                    self.mpirun.clone(),
                    &["-n", &n, "--oversubscribe", &self.python.name, SCRIPT],
                    "fenicsx",
                    self.timeout,
                )
            }
            None => Invocation::new(self.python.clone(), &[SCRIPT], "fenicsx", self.timeout),
        };
        base.with_env("OMPI_ALLOW_RUN_AS_ROOT", "1").with_env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    }

    /// Mesh with Gmsh and write the script into `dir`.
    pub fn prepare(&self, case: &ContactCase, dir: &Path) -> Result<Deck> {
        let case = &*case.on_closed_grid();
        let script = Self::script(case, MeshFormat::Msh41.file_name())?;
        let (_, mesh_run) = self.gmsh.mesh(case, dir, MeshFormat::Msh41, case.mesh.order)?;
        write_file(dir, SCRIPT, &script)?;
        Ok(Deck {
            mesh: Some((self.gmsh.invocation(case, MeshFormat::Msh41, case.mesh.order), mesh_run)),
            run: self.invocation(),
            output: OUTPUT,
            tested_with: "dolfinx 0.5.2 (Debian 12 python3-dolfinx, PETSc 3.18, MUMPS), Gmsh 4.8.4, Open MPI 4.1",
            description: "FEniCSx (dolfinx 0.5.2): elastic or elastic-plastic block (3D or plane strain, P1 or P2), rigid frictionless flat, nodal primal-dual active set on the top nodes, MUMPS Cholesky (elastic: one factorisation and the top compliance).",
        })
    }
}

impl ContactSolver for FenicsX {
    fn name(&self) -> &str {
        if self.ranks.is_some_and(|n| n >= 2) {
            "fenicsx-mpi"
        } else {
            "fenicsx"
        }
    }
    fn solve(&self, case: &ContactCase, work: &WorkDir) -> Result<ForceCurve> {
        let case = &*case.on_closed_grid();
        let dir = work.path();
        let deck = self.prepare(case, dir)?;
        let run = deck.run.run(dir)?;
        let (points, dofs) = parse_curve_csv(&dir.join(OUTPUT), case, &deck.run, dir)?;
        Ok(curve(self.name(), case, points, dofs, &deck.total(&run)))
    }
}
