//! Finite-element static contact: elements, materials, assembly, rigid-flat contact and the
//! load-stepping driver. See `case` for the problem statement and the solver interface.
//!
//! Files: [`case`] (problem and solver interface), [`elements`], [`material`], [`assembly`],
//! [`contact`] (rigid flat and contact state), [`constraints`] (Dirichlet conditions on a
//! fixed pattern), [`sparse`] (sparse Cholesky), [`cg`] (preconditioned CG), [`ordering`]
//! (nested dissection), [`newton`] and [`condensed`] (the two engines), [`solver`] (the
//! load-stepping driver), [`work`] (its work counters), [`samples`].

pub mod assembly;
pub mod case;
pub mod cg;
pub mod condensed;
pub mod constraints;
pub mod contact;
pub mod elements;
pub mod material;
pub mod newton;
pub mod ordering;
pub mod samples;
pub mod solver;
pub mod sparse;
pub mod work;

pub use case::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, MeshSpec, Mesher, Space, WorkDir};
pub use solver::{solve_on_mesh, BuiltinSolver};
