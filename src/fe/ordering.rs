//! Fill-reducing elimination order for the sparse Cholesky: geometric nested dissection.
//!
//! For K = L Lᵀ on a 3D mesh, approximate minimum degree (faer's default) leaves roughly twice
//! the fill and several times the flops of nested dissection (George 1973; Lipton, Rose &
//! Tarjan 1979): cut the node set by a plane normal to a coordinate axis, take as separator S
//! the nodes on one side of the cut with a neighbour on the other, order the two parts
//! (recursively) first and S last. Then no entry of L couples the parts, and the fill is
//! confined to the separators. The cuts tried: each axis, planes through the 45, 50 and 55 %
//! quantiles of the node coordinates, S taken from either side; the smallest S wins (on a
//! graded mesh the nodes crowd near the surface, so the median cut of the longest extent is
//! rarely the best). Entries of L, against the median cut with S on the lower side and faer's
//! AMD: thesis Gmsh mesh (40 431 DOFs) 21.1 M (24.4 M, 24.1 M), and a numeric factorisation
//! about a third faster; built-in 50 × 50 × 12 hex block (101 439 DOFs) 87.0 M (89.4 M,
//! 166.6 M). The node graph comes from the cell connectivity and
//! the coordinates from the mesh, so the order works for built-in and Gmsh meshes alike; each
//! node's `dim` displacement DOFs stay consecutive.

use crate::mesh::Mesh;

/// Node sets of at most this many nodes are ordered as they come.
const LEAF_NODES: usize = 16;
/// Quantiles of the node coordinates at which a cut is tried.
const CUTS: [f64; 3] = [0.45, 0.5, 0.55];

/// DOF permutation `perm[new] = old` for the unknowns `node * dim + component` of `mesh`.
pub fn nested_dissection(mesh: &Mesh) -> Vec<usize> {
    let n = mesh.nodes.len();
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
    for cell in &mesh.cells {
        for &a in cell {
            neighbours[a].extend(cell.iter().copied().filter(|&b| b != a));
        }
    }
    for nb in &mut neighbours {
        nb.sort_unstable();
        nb.dedup();
    }
    let mut side = vec![0u8; n];
    let mut order = Vec::with_capacity(n);
    dissect((0..n).collect(), &mesh.nodes, &neighbours, &mut side, &mut order);
    let dim = mesh.dim;
    order.iter().flat_map(|&node| (0..dim).map(move |d| node * dim + d)).collect()
}

/// Append the nested-dissection order of `set` to `order`. `side` is all zero on entry and exit.
fn dissect(set: Vec<usize>, coords: &[[f64; 3]], neighbours: &[Vec<usize>], side: &mut [u8], order: &mut Vec<usize>) {
    if set.len() <= LEAF_NODES {
        order.extend(set);
        return;
    }
    let sorted: Vec<Vec<usize>> = (0..3)
        .map(|axis| {
            let mut s = set.clone();
            s.sort_by(|&a, &b| coords[a][axis].total_cmp(&coords[b][axis]).then(a.cmp(&b)));
            s
        })
        .collect();
    let mut best: Option<Cut> = None;
    for (axis, sorted) in sorted.iter().enumerate() {
        for q in CUTS {
            // A plane cut: the nodes on the plane through the quantile node go to the upper part.
            let plane = coords[sorted[(sorted.len() as f64 * q) as usize]][axis];
            let k = sorted.partition_point(|&a| coords[a][axis] < plane);
            if k == 0 {
                continue;
            }
            let (lower, upper) = sorted.split_at(k);
            for cut in [separate(lower, upper, neighbours, side), separate(upper, lower, neighbours, side)] {
                if best.as_ref().is_none_or(|b| cut.separator.len() < b.separator.len()) {
                    best = Some(cut);
                }
            }
        }
    }
    let Some(Cut { separator, rest, other }) = best else {
        // Every node at one point (duplicated nodes): no plane separates them.
        order.extend(set);
        return;
    };
    dissect(rest, coords, neighbours, side, order);
    dissect(other.to_vec(), coords, neighbours, side, order);
    order.extend(separator);
}

/// A cut of a node set: the separator, the rest of its side, the other side.
struct Cut<'a> {
    separator: Vec<usize>,
    rest: Vec<usize>,
    other: &'a [usize],
}

/// The cut with the separator on side `a`: the nodes of `a` with a neighbour in `b`.
fn separate<'a>(a: &[usize], b: &'a [usize], neighbours: &[Vec<usize>], side: &mut [u8]) -> Cut<'a> {
    for &n in b {
        side[n] = 1;
    }
    let (separator, rest): (Vec<usize>, Vec<usize>) =
        a.iter().partition(|&&n| neighbours[n].iter().any(|&m| side[m] == 1));
    for &n in b {
        side[n] = 0;
    }
    Cut { separator, rest, other: b }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::MeshSpec;
    use crate::fe::Space;
    use crate::mesh::builder;
    use crate::surface::{HeightMap, SurfaceKind};

    /// The order is a permutation of all DOFs and keeps each node's components together.
    #[test]
    fn is_a_node_blocked_permutation() {
        let surface = HeightMap::generate(&SurfaceKind::Flat { length: 1e-6 }, 9).unwrap();
        let mesh =
            builder::block_mesh(&surface, Space::ThreeD, &MeshSpec { layers: 6, ..MeshSpec::default() }).unwrap();
        let perm = nested_dissection(&mesh);
        let n = mesh.nodes.len() * 3;
        assert_eq!(perm.len(), n);
        let mut seen = vec![false; n];
        for (k, &p) in perm.iter().enumerate() {
            assert!(!seen[p]);
            seen[p] = true;
            if k % 3 > 0 {
                assert_eq!(p, perm[k - 1] + 1);
            }
        }
    }

    /// On a graded 3D block (the thesis's kind of mesh) nested dissection leaves less fill than
    /// faer's AMD (measured 87.0M vs 166.6M entries of L at 50 × 50 × 12 cells).
    #[test]
    fn less_fill_than_amd_on_a_block() {
        use crate::fe::assembly::Assembler;
        use crate::fe::sparse::Cholesky;
        let surface = HeightMap::generate(&SurfaceKind::Flat { length: 1e-6 }, 21).unwrap();
        let mesh = builder::block_mesh(&surface, Space::ThreeD, &MeshSpec::default()).unwrap();
        let asm = Assembler::new(&mesh).unwrap();
        let nd = Cholesky::analyse_ordered(&asm.matrix, &nested_dissection(&mesh)).unwrap().factor_entries();
        let amd = Cholesky::analyse(&asm.matrix).unwrap().factor_entries();
        assert!((nd as f64) < 0.9 * amd as f64, "nested dissection {nd} vs AMD {amd}");
    }
}
