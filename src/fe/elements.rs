//! Isoparametric small-strain elements: shape functions N_a(ξ), Gauss rules and the
//! strain-displacement operator B, with ε = B u (Voigt xx, yy, zz, xy, yz, zx; engineering
//! shear), internal force f_e = Σ_g w_g |J_g| Bᵀ σ and tangent K_e = Σ_g w_g |J_g| Bᵀ D B.
//!
//! Cells (Gmsh node ordering): Tri3 (1-point rule), Tri6 (3 points), Quad4 (2 × 2 Gauss),
//! Tet4 (1 point), Tet10 (4 points), Hex8 (2 × 2 × 2 Gauss): each rule integrates the stiffness
//! of an affine (or, for Quad4/Hex8, parallelepiped) cell exactly (Hughes 2000, §3.8 and
//! Table 3.I.1). In 2D (plane strain) the mesh coordinates are (x, z) and the strain is
//! (ε_xx, ε_zz, 0, γ_xz, 0, 0) in the material's Voigt slots 1, 2, 4 (the law is isotropic).

use crate::error::{Error, Result};
use crate::mesh::{CellKind, Mesh};

/// Shape function values and reference derivatives dN/dξ at one point.
fn shape(kind: CellKind, p: [f64; 3], n: &mut [f64], dn: &mut [[f64; 3]]) {
    let [x, y, z] = p;
    match kind {
        CellKind::Quad4 => {
            let s = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
            for (a, c) in s.iter().enumerate() {
                n[a] = 0.25 * (1.0 + c[0] * x) * (1.0 + c[1] * y);
                dn[a] = [0.25 * c[0] * (1.0 + c[1] * y), 0.25 * c[1] * (1.0 + c[0] * x), 0.0];
            }
        }
        CellKind::Hex8 => {
            let s = [
                [-1.0, -1.0, -1.0],
                [1.0, -1.0, -1.0],
                [1.0, 1.0, -1.0],
                [-1.0, 1.0, -1.0],
                [-1.0, -1.0, 1.0],
                [1.0, -1.0, 1.0],
                [1.0, 1.0, 1.0],
                [-1.0, 1.0, 1.0],
            ];
            for (a, c) in s.iter().enumerate() {
                let (fx, fy, fz) = (1.0 + c[0] * x, 1.0 + c[1] * y, 1.0 + c[2] * z);
                n[a] = 0.125 * fx * fy * fz;
                dn[a] = [0.125 * c[0] * fy * fz, 0.125 * c[1] * fx * fz, 0.125 * c[2] * fx * fy];
            }
        }
        CellKind::Tri3 => {
            n[..3].copy_from_slice(&[1.0 - x - y, x, y]);
            dn[0] = [-1.0, -1.0, 0.0];
            dn[1] = [1.0, 0.0, 0.0];
            dn[2] = [0.0, 1.0, 0.0];
        }
        CellKind::Tet4 => {
            n[..4].copy_from_slice(&[1.0 - x - y - z, x, y, z]);
            dn[0] = [-1.0, -1.0, -1.0];
            dn[1] = [1.0, 0.0, 0.0];
            dn[2] = [0.0, 1.0, 0.0];
            dn[3] = [0.0, 0.0, 1.0];
        }
        CellKind::Tri6 => {
            // Barycentric L = (1 - x - y, x, y); edges 3: 0-1, 4: 1-2, 5: 2-0.
            let l = [1.0 - x - y, x, y];
            let dl = [[-1.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
            quadratic_simplex(&l, &dl, &[(0, 1), (1, 2), (2, 0)], n, dn);
        }
        CellKind::Tet10 => {
            // Barycentric L = (1 - x - y - z, x, y, z); Gmsh edges 4: 0-1, 5: 1-2, 6: 2-0,
            // 7: 3-0, 8: 3-2, 9: 3-1.
            let l = [1.0 - x - y - z, x, y, z];
            let dl = [[-1.0, -1.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            quadratic_simplex(&l, &dl, &[(0, 1), (1, 2), (2, 0), (3, 0), (3, 2), (3, 1)], n, dn);
        }
    }
}

/// Quadratic Lagrange functions on a simplex: corners L_i (2 L_i - 1), edge nodes 4 L_a L_b.
fn quadratic_simplex(l: &[f64], dl: &[[f64; 3]], edges: &[(usize, usize)], n: &mut [f64], dn: &mut [[f64; 3]]) {
    let c = l.len();
    for i in 0..c {
        n[i] = l[i] * (2.0 * l[i] - 1.0);
        for d in 0..3 {
            dn[i][d] = (4.0 * l[i] - 1.0) * dl[i][d];
        }
    }
    for (e, &(a, b)) in edges.iter().enumerate() {
        n[c + e] = 4.0 * l[a] * l[b];
        for d in 0..3 {
            dn[c + e][d] = 4.0 * (dl[a][d] * l[b] + l[a] * dl[b][d]);
        }
    }
}

/// Gauss points and weights on the reference cell.
fn quadrature(kind: CellKind) -> Vec<([f64; 3], f64)> {
    let g = 1.0 / 3f64.sqrt();
    match kind {
        CellKind::Quad4 => [[-g, -g], [g, -g], [g, g], [-g, g]].iter().map(|p| ([p[0], p[1], 0.0], 1.0)).collect(),
        CellKind::Hex8 => {
            let mut v = Vec::with_capacity(8);
            for &z in &[-g, g] {
                for &y in &[-g, g] {
                    for &x in &[-g, g] {
                        v.push(([x, y, z], 1.0));
                    }
                }
            }
            v
        }
        CellKind::Tri3 => vec![([1.0 / 3.0, 1.0 / 3.0, 0.0], 0.5)],
        CellKind::Tri6 => vec![
            ([1.0 / 6.0, 1.0 / 6.0, 0.0], 1.0 / 6.0),
            ([2.0 / 3.0, 1.0 / 6.0, 0.0], 1.0 / 6.0),
            ([1.0 / 6.0, 2.0 / 3.0, 0.0], 1.0 / 6.0),
        ],
        CellKind::Tet4 => vec![([0.25, 0.25, 0.25], 1.0 / 6.0)],
        CellKind::Tet10 => {
            let (a, b) = (0.585_410_196_624_968_5, 0.138_196_601_125_010_5);
            vec![([b, b, b], 1.0 / 24.0), ([a, b, b], 1.0 / 24.0), ([b, a, b], 1.0 / 24.0), ([b, b, a], 1.0 / 24.0)]
        }
    }
}

/// Per cell and Gauss point: the weight w |J| and the physical gradients dN_a/dx.
pub struct Geometry {
    pub dim: usize,
    pub nodes_per_cell: usize,
    pub points_per_cell: usize,
    /// w |J| for cell c, point g at `[c * points_per_cell + g]`.
    pub weight: Vec<f64>,
    /// dN_a/dx_d at `[(c * points_per_cell + g) * nodes_per_cell + a][d]` (d < dim).
    pub grad: Vec<[f64; 3]>,
}

impl Geometry {
    pub fn new(mesh: &Mesh) -> Result<Geometry> {
        let kind = mesh.kind;
        if kind.dim() != mesh.dim {
            return Err(Error::Other(format!("the built-in solver supports Tri3, Tri6, Quad4 (2D) and Tet4, Tet10, Hex8 (3D) cells, not {kind:?} in {}D", mesh.dim)));
        }
        let dim = mesh.dim;
        let nn = kind.nodes();
        let rule = quadrature(kind);
        let np = rule.len();
        let mut weight = Vec::with_capacity(mesh.cells.len() * np);
        let mut grad = Vec::with_capacity(mesh.cells.len() * np * nn);
        let mut n = vec![0.0; nn];
        let mut dn = vec![[0.0; 3]; nn];
        for (c, cell) in mesh.cells.iter().enumerate() {
            if cell.len() != nn {
                return Err(Error::Other(format!("cell {c} has {} nodes, {kind:?} needs {nn}", cell.len())));
            }
            for &(p, w) in &rule {
                shape(kind, p, &mut n, &mut dn);
                // J_ij = Σ_a x_a,i dN_a/dξ_j.
                let mut jac = [[0.0; 3]; 3];
                for (a, &node) in cell.iter().enumerate() {
                    let x = mesh.nodes[node];
                    for i in 0..dim {
                        for j in 0..dim {
                            jac[i][j] += x[i] * dn[a][j];
                        }
                    }
                }
                let (det, inv) = invert(&jac, dim);
                if det.is_nan() || det <= 0.0 {
                    return Err(Error::Numerical {
                        context: "element geometry".into(),
                        detail: format!(
                            "cell {c} has non-positive Jacobian determinant {det:e} (inverted or degenerate element)"
                        ),
                    });
                }
                weight.push(w * det);
                for dna in &dn[..nn] {
                    // dN/dx_i = Σ_j dN/dξ_j (J⁻¹)_ji.
                    let mut g = [0.0; 3];
                    for (i, gi) in g.iter_mut().enumerate().take(dim) {
                        *gi = (0..dim).map(|j| dna[j] * inv[j][i]).sum();
                    }
                    grad.push(g);
                }
            }
        }
        Ok(Geometry { dim, nodes_per_cell: nn, points_per_cell: np, weight, grad })
    }

    /// Gradients of the shape functions at point `g` of cell `c`.
    pub fn gradients(&self, c: usize, g: usize) -> &[[f64; 3]] {
        let s = (c * self.points_per_cell + g) * self.nodes_per_cell;
        &self.grad[s..s + self.nodes_per_cell]
    }
}

/// Determinant and inverse of the leading `dim` × `dim` block.
#[allow(clippy::needless_range_loop)] // the cofactor formula indexes rows and columns cyclically
fn invert(a: &[[f64; 3]; 3], dim: usize) -> (f64, [[f64; 3]; 3]) {
    let mut inv = [[0.0; 3]; 3];
    if dim == 2 {
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        inv[0] = [a[1][1] / det, -a[0][1] / det, 0.0];
        inv[1] = [-a[1][0] / det, a[0][0] / det, 0.0];
        return (det, inv);
    }
    let det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for i in 0..3 {
        for j in 0..3 {
            let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
            let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
            inv[i][j] = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
        }
    }
    (det, inv)
}

/// The Voigt strain-displacement block B_a (6 × dim, stored 6 × 3) of a node with gradient `g`.
pub fn b_block(g: &[f64; 3], dim: usize) -> [[f64; 3]; 6] {
    let mut b = [[0.0; 3]; 6];
    if dim == 2 {
        b[0][0] = g[0];
        b[1][1] = g[1];
        b[3][0] = g[1];
        b[3][1] = g[0];
    } else {
        b[0][0] = g[0];
        b[1][1] = g[1];
        b[2][2] = g[2];
        b[3][0] = g[1];
        b[3][1] = g[0];
        b[4][1] = g[2];
        b[4][2] = g[1];
        b[5][0] = g[2];
        b[5][2] = g[0];
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Σ_a N_a = 1 and Σ_a dN_a/dξ = 0 at an arbitrary point; N_a(ξ_b) = δ_ab at the nodes.
    #[test]
    fn partition_of_unity() {
        for kind in [CellKind::Tri3, CellKind::Tri6, CellKind::Quad4, CellKind::Tet4, CellKind::Tet10, CellKind::Hex8] {
            let nn = kind.nodes();
            let (mut n, mut dn) = (vec![0.0; nn], vec![[0.0; 3]; nn]);
            shape(kind, [0.21, 0.13, 0.17], &mut n, &mut dn);
            assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14, "{kind:?}");
            for d in 0..3 {
                assert!(dn.iter().map(|v| v[d]).sum::<f64>().abs() < 1e-14, "{kind:?}");
            }
        }
        let tet10_nodes = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.5, 0.0, 0.0],
            [0.5, 0.5, 0.0],
            [0.0, 0.5, 0.0],
            [0.0, 0.0, 0.5],
            [0.0, 0.5, 0.5],
            [0.5, 0.0, 0.5],
        ];
        let (mut n, mut dn) = (vec![0.0; 10], vec![[0.0; 3]; 10]);
        for (b, p) in tet10_nodes.iter().enumerate() {
            shape(CellKind::Tet10, *p, &mut n, &mut dn);
            for (a, na) in n.iter().enumerate() {
                assert!((na - if a == b { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
    }
}
