//! Fill-reducing elimination order for the sparse Cholesky: geometric nested dissection.
//!
//! For K = L Lᵀ on a 3D mesh, approximate minimum degree (faer's default) leaves roughly twice
//! the fill and several times the flops of nested dissection (George 1973; Lipton, Rose &
//! Tarjan 1979): split the node set at the median coordinate of the axis giving the smallest separator, take as
//! separator S the nodes of the lower half with a neighbour in the upper half, order the two
//! halves (recursively) first and S last. Then no entry of L couples the halves, and the
//! fill is confined to the separators. The node graph comes from the cell connectivity and
//! the coordinates from the mesh, so the order works for built-in and Gmsh meshes alike; each
//! node's `dim` displacement DOFs stay consecutive.

use crate::mesh::Mesh;

/// Node sets of at most this many nodes are ordered as they come.
const LEAF_NODES: usize = 48;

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
    // The median cut along the axis that gives the smallest separator (not the longest
    // extent: on a graded mesh the nodes crowd near the surface).
    let best = (0..3)
        .map(|axis| bisect(&set, axis, coords, neighbours, side))
        .min_by_key(|(separator, _, _)| separator.len())
        .expect("three axes");
    let (separator, lower, upper) = best;
    dissect(lower, coords, neighbours, side, order);
    dissect(upper, coords, neighbours, side, order);
    order.extend(separator);
}

/// (separator, lower half without it, upper half) of the median cut of `set` along `axis`.
fn bisect(
    set: &[usize],
    axis: usize,
    coords: &[[f64; 3]],
    neighbours: &[Vec<usize>],
    side: &mut [u8],
) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    let mut sorted = set.to_vec();
    sorted.sort_by(|&a, &b| coords[a][axis].total_cmp(&coords[b][axis]));
    let upper = sorted.split_off(sorted.len() / 2);
    for &a in &upper {
        side[a] = 2;
    }
    let (separator, lower): (Vec<usize>, Vec<usize>) =
        sorted.iter().partition(|&&a| neighbours[a].iter().any(|&b| side[b] == 2));
    for &a in &upper {
        side[a] = 0;
    }
    (separator, lower, upper)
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
    /// faer's AMD (measured 89.5M vs 137.7M entries of L at 50 × 50 × 12 cells).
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
