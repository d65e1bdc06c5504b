//! The built-in FE solver (`crate::fe`) on the Gmsh mesh (MSH 4.1, read by `mesh::msh`) that
//! the external solvers get, so that comparisons are on identical discretisations.

use crate::error::Result;
use crate::external::{Gmsh, MeshFormat};
use crate::fe::{ContactCase, ContactSolver, ForceCurve, WorkDir};

/// The built-in FE solver on the Gmsh mesh of the case.
#[derive(Debug, Clone, Default)]
pub struct BuiltinOnGmsh {
    pub gmsh: Gmsh,
}

impl ContactSolver for BuiltinOnGmsh {
    fn name(&self) -> &str {
        "builtin-gmsh"
    }
    fn solve(&self, case: &ContactCase, work: &WorkDir) -> Result<ForceCurve> {
        let case = &*case.on_closed_grid();
        let (path, mesh_run) = self.gmsh.mesh(case, work.path(), MeshFormat::Msh41, case.mesh.order)?;
        let mesh = crate::mesh::msh::read_msh(&path)?;
        let mut c = crate::fe::solver::solve_on_mesh(&mesh, case, &mut |_| {})?;
        c.solver = self.name().to_string();
        // Like the external solvers' times, include the Gmsh run.
        c.seconds += mesh_run.seconds;
        Ok(c)
    }
}
