//! How the block is meshed: the model space (plane strain or 3D), the mesher and the mesh
//! spec (refinement, layers, grading, element order), with the one definition of their
//! defaults ([`MeshSpec::default`]), used by the library, the CLI and study files.

use serde::{Deserialize, Serialize};

/// Spatial model: plane strain (a section y = const of an extruded surface) or full 3D.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Space {
    /// Plane strain in the x-z plane. Forces are reported for the block's full depth L
    /// (force per unit depth × L) so that 2D and 3D curves compare directly.
    TwoD,
    ThreeD,
}

/// Which mesher makes the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mesher {
    Builtin,
    Gmsh,
}

/// How the block is meshed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshSpec {
    pub mesher: Mesher,
    /// Subdivisions of each surface-grid cell in x and y (1 = the grid itself), ≥ 1.
    pub refinement: usize,
    /// Number of element layers through the depth (builtin mesher), ≥ 1.
    pub layers: usize,
    /// Geometric grading ratio of layer thickness, bottom / top (≥ 1; 1 = uniform).
    pub grading: f64,
    /// Element order: 1 (linear) or 2 (quadratic).
    pub order: usize,
}

impl Default for MeshSpec {
    fn default() -> Self {
        MeshSpec { mesher: Mesher::Builtin, refinement: 1, layers: 12, grading: 8.0, order: 1 }
    }
}
