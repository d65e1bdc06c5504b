//! FreeFEM (4.9, Debian's freefem++ and libfreefem++): the contact case by
//! `templates/contact.edp`.
//!
//! Solves the linear-elastic block of the static contact case (docs/theory.md) on the Gmsh
//! mesh: 3D by `templates/contact.edp` (`gmshload3`), plane strain by
//! `templates/contact_2d.edp` (`gmshload`, the section drawn as (x, z) → (x, y); P = L Σ λ_i,
//! force per unit depth times the depth L; the 2D mesh and script are in µm, since FreeFEM's
//! 2D reader rejects boundary edges shorter than 1e-8). The mesh is MSH 2.2 (the only version FreeFEM's
//! Gmsh readers take), always linear, with P1 or P2 elements on it, which for straight-sided
//! Gmsh cells is the same discretisation as Gmsh's order-2 mesh. Contact by a nodal
//! primal-dual active set on the top nodes (gap tolerance 1e-10 δ_max). P = Σ λ_i.
//! Elastic: K is factorised once (MUMPS, symmetric) and the active set is solved on the top
//! through the compliance K⁻¹ of the nodes that are or were active (one solve per node, cached
//! across steps) and a small dense solve per iteration: the same discrete problem as
//! prescribing the active displacements in K u = f.
//! Elastic-plastic (bilinear, P1 only): von Mises with linear isotropic hardening
//! H = E E_t / (E - E_t), the plastic state one P0 value per cell (exact: a P1 cell has one
//! strain), radial return with the consistent tangent and Newton merged with the active set
//! (docs/theory.md; the same update as [`crate::fe::material`]); each Newton increment by
//! conjugate gradients preconditioned by the last factorised tangent (exact penalty tgv = 1e30
//! on the then active dofs), refactorised when that stops paying. Quadratic elements with
//! plasticity are refused (a P0 state is not exact there; FEniCSx does them).

use super::gmsh::{Gmsh, MeshFormat};
use super::process::{render, write_file, Invocation, Program};
use super::{curve, flat_start, number_list, parse_curve_csv, Deck, DEFAULT_TIMEOUT};
use crate::error::{Error, Result};
use crate::fe::case::{ContactCase, ContactSolver, ForceCurve, Material, Space, WorkDir};
use std::path::Path;
use std::time::Duration;

pub const TEMPLATE: &str = include_str!("../../templates/contact.edp");
pub const TEMPLATE_2D: &str = include_str!("../../templates/contact_2d.edp");
pub const SCRIPT: &str = "contact.edp";
pub const SCRIPT_2D: &str = "contact_2d.edp";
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
        let (plastic, yield_strength, hardening) = match case.material {
            Material::Elastic { .. } => (0, 0.0, 0.0),
            Material::Bilinear { yield_strength, .. } => {
                if case.mesh.order != 1 {
                    return Err(Error::param(
                        "order",
                        case.mesh.order,
                        "the FreeFEM script is elastic-plastic on linear elements only (use fenicsx for quadratic elastic-plastic)",
                    ));
                }
                (1, yield_strength, case.material.hardening_modulus().unwrap_or(0.0))
            }
        };
        let (template, depth) = match case.space {
            Space::ThreeD => (TEMPLATE, 1.0),
            Space::TwoD => (TEMPLATE_2D, case.surface.length),
        };
        render(
            template,
            &[
                ("depth", format!("{depth:e}")),
                ("mesh_file", mesh_file.to_string()),
                ("output", OUTPUT.to_string()),
                ("fe", if case.mesh.order == 2 { "P2" } else { "P1" }.to_string()),
                ("young", format!("{:e}", case.material.young())),
                ("poisson", format!("{:e}", case.material.poisson())),
                ("flat_start", format!("{:e}", flat_start(case))),
                ("deltas", number_list(&case.deltas())),
                ("gap_tol", format!("{:e}", 1e-10 * case.delta_max)),
                ("plastic", plastic.to_string()),
                ("yield_strength", format!("{yield_strength:e}")),
                ("hardening", format!("{hardening:e}")),
            ],
        )
    }

    /// The script file name for the case's space.
    pub fn script_name(case: &ContactCase) -> &'static str {
        match case.space {
            Space::ThreeD => SCRIPT,
            Space::TwoD => SCRIPT_2D,
        }
    }

    fn invocation(&self, case: &ContactCase) -> Invocation {
        Invocation::new(self.program.clone(), &["-nw", Self::script_name(case)], "freefem", self.timeout)
            .with_env("FF_LOADPATH", &self.load_path)
    }

    /// Mesh with Gmsh (MSH 2.2, linear) and write the script into `dir`.
    pub fn prepare(&self, case: &ContactCase, dir: &Path) -> Result<Deck> {
        let case = &*case.on_closed_grid();
        let script = Self::script(case, MeshFormat::Msh22.file_name())?;
        // The 2D script works in µm (FreeFEM's 2D reader rejects edges below 1e-8).
        let scale = (case.space == Space::TwoD).then_some(1e6);
        let (_, mesh_run) = self.gmsh.mesh_scaled(case, dir, MeshFormat::Msh22, 1, scale)?;
        write_file(dir, Self::script_name(case), &script)?;
        Ok(Deck {
            mesh: Some((self.gmsh.scaled_invocation(case, MeshFormat::Msh22, 1, scale), mesh_run)),
            run: self.invocation(case),
            output: OUTPUT,
            tested_with: "FreeFem++ 4.9 (Debian 12 freefem++, libfreefem++), Gmsh 4.8.4",
            description: "FreeFEM 4.9: elastic or elastic-plastic (P1) block (3D or plane strain), rigid frictionless flat, nodal primal-dual active set on the top nodes; elastic: one MUMPS factorisation and the top compliance; plastic: Newton with CG preconditioned by the last factorised tangent.",
        })
    }
}

impl ContactSolver for FreeFem {
    fn name(&self) -> &str {
        "freefem"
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
