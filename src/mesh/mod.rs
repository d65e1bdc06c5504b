//! Meshes: nodes, cells and boundary node sets, shared by the built-in mesher, the Gmsh
//! reader and every solver.

pub mod builder;
pub mod msh;
pub mod spec;

pub use spec::{MeshSpec, Mesher, Space};

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Cell type. Node ordering follows Gmsh's conventions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CellKind {
    Tri3,
    Tri6,
    Quad4,
    Tet4,
    Tet10,
    Hex8,
}

impl CellKind {
    pub fn nodes(self) -> usize {
        match self {
            CellKind::Tri3 => 3,
            CellKind::Tri6 => 6,
            CellKind::Quad4 => 4,
            CellKind::Tet4 => 4,
            CellKind::Tet10 => 10,
            CellKind::Hex8 => 8,
        }
    }
    pub fn dim(self) -> usize {
        match self {
            CellKind::Tri3 | CellKind::Tri6 | CellKind::Quad4 => 2,
            _ => 3,
        }
    }
}

/// A mesh of one cell kind. In 2D (plane strain, x-z plane) node coordinates are `[x, z, 0]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Mesh {
    pub dim: usize,
    pub kind: CellKind,
    pub nodes: Vec<[f64; 3]>,
    /// Connectivity, `kind.nodes()` node indices per cell.
    pub cells: Vec<Vec<usize>>,
    /// Named node sets: at least "bottom" (fixed) and "top" (candidate contact nodes);
    /// "sides" where present.
    pub node_sets: BTreeMap<String, Vec<usize>>,
}

impl Mesh {
    pub fn node_set(&self, name: &str) -> &[usize] {
        self.node_sets.get(name).map(|v| v.as_slice()).unwrap_or(&[])
    }
}
