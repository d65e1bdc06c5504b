//! Finite-element static contact: elements, materials, assembly, rigid-flat contact and the
//! load-stepping driver. See `case` for the problem statement and the solver interface.

pub mod case;
pub mod material;

pub use case::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, MeshSpec, Mesher, Space, WorkDir};
