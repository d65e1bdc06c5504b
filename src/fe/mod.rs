//! Finite-element static contact: elements, materials, assembly, rigid-flat contact and the
//! load-stepping driver. See `case` for the problem statement and the solver interface.

pub mod assembly;
pub mod case;
pub mod contact;
pub mod elements;
pub mod material;
pub mod ordering;
pub mod samples;
pub mod solver;
pub mod sparse;

pub use case::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, MeshSpec, Mesher, Space, WorkDir};
pub use solver::{solve_on_mesh, BuiltinSolver};
