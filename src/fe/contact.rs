//! Frictionless contact of the top surface nodes with a rigid flat.
//!
//! The flat starts at the height z_max of the highest top node and moves down by δ. With the
//! initial gap g_i = z_max - z_i of top node i, non-penetration, compression and
//! complementarity read (docs/theory.md §2 static contact; Wriggers 2006, §4.1, node-to-rigid-surface)
//!
//!   u_z,i ≤ g_i - δ,   λ_i = -f_int,z,i ≥ 0,   λ_i (u_z,i - g_i + δ) = 0,
//!
//! enforced exactly at the nodes by a primal-dual active set (semi-smooth Newton; Hintermüller,
//! Ito & Kunisch 2002): an active node has u_z,i = g_i - δ imposed; an active node whose
//! reaction λ_i turns tensile is released, an inactive node that penetrates is activated.
//! The flat constrains only u_z. The contact area is the sum of the tributary areas (projected
//! on the nominal plane) of the nodes in contact.
//!
//! [`RigidFlat`] is the geometry (candidate nodes, initial gaps, tributary areas);
//! [`ContactState`] the converged contact state of a solve (active set, reactions, nodes in
//! contact), shared by the Newton and the condensed engines.

use crate::error::{Error, Result};
use crate::mesh::{CellKind, Mesh};

/// The candidate contact nodes and their data.
pub struct RigidFlat {
    /// Top node indices.
    pub nodes: Vec<usize>,
    /// Initial gaps g_i = z_max - z_i (m).
    pub gap: Vec<f64>,
    /// Tributary projected area of each node (m²; in 2D the length times `depth`).
    pub area: Vec<f64>,
}

impl RigidFlat {
    /// The flat over the node set "top" of `mesh`; `depth` multiplies lengths into areas in 2D.
    pub fn new(mesh: &Mesh, depth: f64) -> Result<RigidFlat> {
        let nodes = mesh.node_set("top").to_vec();
        if nodes.is_empty() {
            return Err(Error::Other("the mesh has no node set 'top' (the contact surface)".into()));
        }
        if mesh.node_set("bottom").is_empty() {
            return Err(Error::Other("the mesh has no node set 'bottom' (the fixed base)".into()));
        }
        let vertical = mesh.dim - 1;
        let z_max = nodes.iter().map(|&n| mesh.nodes[n][vertical]).fold(f64::NEG_INFINITY, f64::max);
        let gap = nodes.iter().map(|&n| z_max - mesh.nodes[n][vertical]).collect();
        let mut slot = vec![usize::MAX; mesh.nodes.len()];
        for (k, &n) in nodes.iter().enumerate() {
            slot[n] = k;
        }
        let mut area = vec![0.0; nodes.len()];
        for cell in &mesh.cells {
            for face in faces(mesh.kind) {
                if face.iter().all(|&a| slot[cell[a]] != usize::MAX) {
                    for (pieces, share) in pieces(mesh.kind, face) {
                        let pts: Vec<[f64; 3]> = pieces.iter().map(|&a| mesh.nodes[cell[a]]).collect();
                        let a = projected_measure(&pts, mesh.dim) * if mesh.dim == 2 { depth } else { 1.0 };
                        for &p in &pieces {
                            area[slot[cell[p]]] += a * share;
                        }
                    }
                }
            }
        }
        Ok(RigidFlat { nodes, gap, area })
    }
}

/// Local node lists of the cell's boundary faces (edges in 2D), corners first.
fn faces(kind: CellKind) -> &'static [&'static [usize]] {
    match kind {
        CellKind::Hex8 => &[&[0, 1, 2, 3], &[4, 5, 6, 7], &[0, 1, 5, 4], &[1, 2, 6, 5], &[2, 3, 7, 6], &[3, 0, 4, 7]],
        CellKind::Tet4 => &[&[0, 1, 2], &[0, 1, 3], &[1, 2, 3], &[0, 2, 3]],
        // Corners then the mid-edge nodes a-b, b-c, c-a.
        CellKind::Tet10 => &[&[0, 1, 2, 4, 5, 6], &[0, 1, 3, 4, 9, 7], &[1, 2, 3, 5, 8, 9], &[0, 2, 3, 6, 8, 7]],
        CellKind::Quad4 => &[&[0, 1], &[1, 2], &[2, 3], &[3, 0]],
        CellKind::Tri3 => &[&[0, 1], &[1, 2], &[2, 0]],
        CellKind::Tri6 => &[&[0, 1, 3], &[1, 2, 4], &[2, 0, 5]],
    }
}

/// A face split into linear pieces, each shared equally among its nodes.
fn pieces(kind: CellKind, f: &[usize]) -> Vec<(Vec<usize>, f64)> {
    match kind {
        CellKind::Tet10 => {
            let (a, b, c, ab, bc, ca) = (f[0], f[1], f[2], f[3], f[4], f[5]);
            vec![
                (vec![a, ab, ca], 1.0 / 3.0),
                (vec![ab, b, bc], 1.0 / 3.0),
                (vec![ca, bc, c], 1.0 / 3.0),
                (vec![ab, bc, ca], 1.0 / 3.0),
            ]
        }
        CellKind::Tri6 => vec![(vec![f[0], f[2]], 0.5), (vec![f[2], f[1]], 0.5)],
        _ => vec![(f.to_vec(), 1.0 / f.len() as f64)],
    }
}

/// Length of a segment projected on x (2D) or area of a polygon projected on x-y (3D).
fn projected_measure(p: &[[f64; 3]], dim: usize) -> f64 {
    if dim == 2 {
        return (p[1][0] - p[0][0]).abs();
    }
    let m = p.len();
    let twice: f64 = (0..m).map(|i| p[i][0] * p[(i + 1) % m][1] - p[(i + 1) % m][0] * p[i][1]).sum();
    0.5 * twice.abs()
}

/// The contact state at the top nodes.
pub struct ContactState {
    pub flat: RigidFlat,
    pub active: Vec<bool>,
    /// Nodes on the flat (active, or inactive with a zero reaction but no gap, as the corner
    /// nodes of quadratic faces under a smooth pressure): these count as in contact.
    pub touching: Vec<bool>,
    /// Reactions λ_i (N; per unit depth in 2D) at the converged state.
    pub reaction: Vec<f64>,
    /// Penetration tolerance (m).
    pub gap_tolerance: f64,
}

impl ContactState {
    /// No node in contact; penetration tolerance 1e-9 `delta_max`.
    pub fn new(flat: RigidFlat, delta_max: f64) -> ContactState {
        let n = flat.nodes.len();
        ContactState {
            flat,
            active: vec![false; n],
            touching: vec![false; n],
            reaction: vec![0.0; n],
            gap_tolerance: 1e-9 * delta_max,
        }
    }

    /// Mark the touching nodes given the vertical displacements `u_top` of the top nodes.
    pub fn mark_touching(&mut self, delta: f64, u_top: impl Fn(usize) -> f64) {
        for t in 0..self.flat.nodes.len() {
            self.touching[t] = self.active[t] || u_top(t) >= self.flat.gap[t] - delta - self.gap_tolerance;
        }
    }

    /// (Σ λ_i, nodes in contact, contact area, max λ_i / A_i) at the converged state (λ per unit
    /// depth in 2D, where A_i includes the depth).
    pub fn summary(&self, depth: f64) -> (f64, usize, f64, f64) {
        let mut force = 0.0;
        let mut nodes = 0;
        let mut area = 0.0;
        let mut pmax: f64 = 0.0;
        for t in 0..self.flat.nodes.len() {
            force += self.reaction[t];
            if self.touching[t] {
                nodes += 1;
                area += self.flat.area[t];
                if self.flat.area[t] > 0.0 {
                    pmax = pmax.max(self.reaction[t] * depth / self.flat.area[t]);
                }
            }
        }
        (force, nodes, area, pmax)
    }
}
