//! Every [`ContactSolver`] in one room, with the one registry that the CLI (`static`,
//! `compare`, `study`) and studies use to build a solver from its name.
//!
//! The solvers: `builtin` (the built-in FE solver, `crate::fe`, on the built-in mesh or, with
//! the Gmsh mesher, on exactly the Gmsh mesh the external solvers get: [`BuiltinOnGmsh`]),
//! `fenicsx`, `freefem`, `calculix` (external programs, `crate::external`, always on the Gmsh
//! mesh), `tamaas` (the external periodic half-space BEM, on the height map), `bem` (the FFT
//! boundary-element solver on a half-space, `crate::bem`, periodic boundary by default) and
//! `winkler` (the elastic-foundation estimate, [`WinklerSolver`]).
//!
//! To add a solver: implement [`ContactSolver`] (in its own room or a file here) and add one
//! [`Entry`] to [`REGISTRY`]; [`solver_by_name`], [`names`] and the error listing the names
//! follow from the table. Which solver takes which option: [`options::OPTIONS`].

pub mod builtin_gmsh;
pub mod options;
pub mod static_options;
pub mod winkler;

pub use builtin_gmsh::BuiltinOnGmsh;
pub use winkler::WinklerSolver;

use crate::error::{Error, Result};
use crate::external::{CalculiX, FenicsX, FreeFem, Gmsh, Tamaas};
use crate::fe::{BuiltinSolver, ContactSolver, Mesher};
use std::time::Duration;

/// One registered solver.
pub struct Entry {
    /// The name users pass (`--solver`, `--solvers`, `statics.solver` in a study file).
    pub name: &'static str,
    /// One line on what it is.
    pub description: &'static str,
    /// The solver with default settings for the case's mesher.
    pub build: fn(Mesher) -> Box<dyn ContactSolver>,
    /// What it discretises (for the size budget, before it runs).
    pub model: Model,
}

/// What a solver discretises: a meshed block (FE), or only the surface of a half-space
/// (boundary elements), on the grid itself or on the zero-padded grid of an isolated patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    Mesh,
    HalfSpace { padded: bool },
}

/// The model of the solver `name` ([`Model::Mesh`] for a name not registered: the larger
/// estimate, and the name is refused when the solver is built).
pub fn model(name: &str) -> Model {
    REGISTRY.iter().find(|e| e.name == name).map_or(Model::Mesh, |e| e.model)
}

/// The registered solvers, in the order they are listed to users.
pub const REGISTRY: &[Entry] = &[
    Entry {
        name: "builtin",
        description: "built-in FE solver (on the Gmsh mesh when the mesher is gmsh)",
        build: builtin,
        model: Model::Mesh,
    },
    Entry {
        name: "fenicsx",
        description: "FEniCSx (dolfinx), on the Gmsh mesh",
        build: |_| Box::new(FenicsX::default()),
        model: Model::Mesh,
    },
    Entry {
        name: "freefem",
        description: "FreeFEM, on the Gmsh mesh",
        build: |_| Box::new(FreeFem::default()),
        model: Model::Mesh,
    },
    Entry {
        name: "calculix",
        description: "CalculiX, on the Gmsh mesh",
        build: |_| Box::new(CalculiX::default()),
        model: Model::Mesh,
    },
    Entry {
        name: "winkler",
        description: "elastic-foundation (Winkler) estimate, elastic only",
        build: |_| Box::new(WinklerSolver),
        model: Model::HalfSpace { padded: false },
    },
    Entry {
        name: "bem",
        description: "FFT boundary elements on an elastic half-space (periodic boundary), no mesh",
        build: |_| Box::new(crate::bem::BemSolver::default()),
        model: Model::HalfSpace { padded: false },
    },
    Entry {
        name: "bem-free",
        description: "FFT boundary elements, an isolated patch on a half-space (DC-FFT)",
        build: |_| {
            Box::new(crate::bem::BemSolver::new(crate::bem::BemOptions {
                boundary: crate::bem::Boundary::Free,
                ..crate::bem::BemOptions::default()
            }))
        },
        model: Model::HalfSpace { padded: true },
    },
    Entry {
        name: "tamaas",
        description: "Tamaas, the periodic FFT-BEM half-space (Polonsky-Keer), no mesh",
        build: |_| Box::new(Tamaas::default()),
        model: Model::HalfSpace { padded: false },
    },
];

fn builtin(mesher: Mesher) -> Box<dyn ContactSolver> {
    match mesher {
        Mesher::Builtin => Box::new(BuiltinSolver),
        Mesher::Gmsh => Box::new(BuiltinOnGmsh::default()),
    }
}

/// The names of the registered solvers, in [`REGISTRY`] order.
pub fn names() -> Vec<&'static str> {
    REGISTRY.iter().map(|e| e.name).collect()
}

/// The solver called `name` with default settings for `mesher`; an unknown name is an
/// [`Error::InvalidParameter`] on `solver` listing the registered names.
pub fn solver_by_name(name: &str, mesher: Mesher) -> Result<Box<dyn ContactSolver>> {
    match REGISTRY.iter().find(|e| e.name == name) {
        Some(e) => Ok((e.build)(mesher)),
        None => Err(Error::param("solver", name, &format!("solvers are {}", names().join(", ")))),
    }
}

/// [`solver_by_name`] with `timeout` for every external program it runs (Gmsh and the
/// solver); the solvers that run no program are as [`solver_by_name`] builds them.
pub fn solver_with_timeout(name: &str, mesher: Mesher, timeout: Duration) -> Result<Box<dyn ContactSolver>> {
    let gmsh = Gmsh { timeout, ..Gmsh::default() };
    Ok(match name {
        "fenicsx" => Box::new(FenicsX { gmsh, timeout, ..FenicsX::default() }),
        "freefem" => Box::new(FreeFem { gmsh, timeout, ..FreeFem::default() }),
        "calculix" => Box::new(CalculiX { gmsh, timeout, ..CalculiX::default() }),
        "builtin" if mesher == Mesher::Gmsh => Box::new(BuiltinOnGmsh { gmsh }),
        other => solver_by_name(other, mesher)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_name_builds_and_unknown_names_list_them() {
        for e in REGISTRY {
            let s = solver_by_name(e.name, Mesher::Builtin).unwrap();
            // The built solver reports the registered name (builtin on the Gmsh mesh: builtin-gmsh).
            assert_eq!(s.name(), e.name);
        }
        assert_eq!(solver_by_name("builtin", Mesher::Gmsh).unwrap().name(), "builtin-gmsh");
        let err = solver_by_name("nope", Mesher::Builtin).err().unwrap().to_string();
        assert!(err.contains("builtin, fenicsx, freefem, calculix, winkler"), "{err}");
    }
}
