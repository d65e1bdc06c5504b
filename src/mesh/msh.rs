//! Reading a Gmsh MSH 4.1 mesh (ASCII or binary) into a [`Mesh`], through the `mshio` crate.
//!
//! Given: a `.msh` file written by Gmsh 4 (`gmsh -3 block.geo -format msh41`, optionally
//! `-binary` and `-order 2`). Computed: the nodes, the cells of the highest dimension present
//! (one kind: Tet4, Tet10 or Hex8 in 3D; Tri3, Tri6 or Quad4 in 2D) and the boundary node sets.
//!
//! Node sets come from the physical groups of dimension `dim - 1` (surfaces in 3D, curves in
//! 2D). The contract with the `.geo` templates: physical tag 1 = "bottom" (fixed), 2 = "top"
//! (candidate contact nodes), 3 = "sides"; the body itself is physical tag 10 = "block". A name
//! in `$PhysicalNames` (which `mshio` skips, so it is read here) overrides the tag's default;
//! other unnamed groups become `"physical_<tag>"`. "bottom" and "top" must be present.
//!
//! Orientation: 2D meshes are plane-strain sections in the x-z plane (z up). Draw them either in
//! the file's x-y plane (all z equal; the file's y is taken as the vertical z) or in the x-z
//! plane (all y equal); the mesh gets coordinates `[x, z, 0]`. Cells are renumbered, if needed,
//! to have positive area (counter-clockwise in (x, z)) or positive volume.
//!
//! Node tags: `mshio` keeps the tags of a node block only when the file's tags are sparse; for
//! contiguous tags (what Gmsh writes) the tags are taken in block order from the smallest one.
//! Only nodes referenced by a cell are kept, renumbered in order of their tags.

use super::{CellKind, Mesh};
use crate::error::{Error, Result};
use mshio::ElementType;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Read the MSH 4.1 file at `path`.
pub fn read_msh(path: impl AsRef<Path>) -> Result<Mesh> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| Error::io("cannot read mesh file", path, e))?;
    parse_msh(&bytes, path)
}

/// Parse the content `bytes` of a MSH 4.1 file; `path` names it in errors.
pub fn parse_msh(bytes: &[u8], path: &Path) -> Result<Mesh> {
    let fail = |line: usize, message: String| Error::Parse { path: path.to_path_buf(), line, message };
    let msh = mshio::parse_msh_bytes(bytes).map_err(|e| {
        // The innermost error locates the line; the context chain reads outermost first.
        let line = e.begin_msh_errors().next().map_or(0, |(at, _)| line_of(bytes, at));
        let mut chain: Vec<String> =
            e.filter_msh_errors().map(|(_, k)| k.context().map_or_else(|| k.to_string(), str::to_string)).collect();
        chain.reverse();
        chain.dedup();
        fail(line, format!("not a valid Gmsh MSH 4.1 file: {}", chain.join(" > ")))
    })?;
    let nodes = msh.data.nodes.as_ref().ok_or_else(|| fail(0, "no $Nodes section".into()))?;
    let elements = msh.data.elements.as_ref().ok_or_else(|| fail(0, "no $Elements section".into()))?;
    let entities = msh.data.entities.as_ref().ok_or_else(|| fail(0, "no $Entities section".into()))?;
    let coords = node_coordinates(nodes);
    let (dim, kind, cell_tags) = cell_blocks(elements).map_err(|m| fail(0, m))?;
    let (points, index) = referenced_nodes(&coords, &cell_tags, dim).map_err(|m| fail(0, m))?;
    let cells: Vec<Vec<usize>> =
        cell_tags.iter().map(|c| oriented(kind, c.iter().map(|t| index[t]).collect(), &points)).collect();
    let node_sets = boundary_sets(bytes, elements, entities, dim, &index).map_err(|m| fail(0, m))?;
    Ok(Mesh { dim: dim as usize, kind, nodes: points, cells, node_sets })
}

/// Node tag -> coordinates.
fn node_coordinates(nodes: &mshio::Nodes<u64, i32, f64>) -> HashMap<u64, [f64; 3]> {
    let mut coords: HashMap<u64, [f64; 3]> = HashMap::new();
    let mut next_tag = nodes.min_node_tag;
    for block in &nodes.node_blocks {
        match &block.node_tags {
            Some(tags) => {
                for (&tag, &i) in tags {
                    let n = &block.nodes[i];
                    coords.insert(tag, [n.x, n.y, n.z]);
                }
            }
            None => {
                for n in &block.nodes {
                    coords.insert(next_tag, [n.x, n.y, n.z]);
                    next_tag += 1;
                }
            }
        }
    }
    coords
}

/// The cells: the element blocks of the highest dimension, all of one supported kind, as
/// (dimension, kind, node tags per cell).
fn cell_blocks(elements: &mshio::Elements<u64, i32>) -> std::result::Result<(i32, CellKind, Vec<&[u64]>), String> {
    let dim = elements.element_blocks.iter().map(|b| b.entity_dim).max().ok_or("no elements")?;
    if dim != 2 && dim != 3 {
        return Err(format!("the highest element dimension is {dim}; a 2D or 3D mesh is needed"));
    }
    let mut kind = None;
    let mut cell_tags: Vec<&[u64]> = Vec::new();
    for block in elements.element_blocks.iter().filter(|b| b.entity_dim == dim) {
        let k = cell_kind(block.element_type).ok_or_else(|| {
            format!("unsupported element type {:?} (Gmsh type {}); supported: Tet4, Tet10, Hex8 (3D), Tri3, Tri6, Quad4 (2D)",
                block.element_type, block.element_type as u32)
        })?;
        if *kind.get_or_insert(k) != k {
            return Err(format!("mixed cell kinds {:?} and {k:?}: one kind per mesh is supported", kind.unwrap()));
        }
        cell_tags.extend(block.elements.iter().map(|e| e.nodes.as_slice()));
    }
    let kind = kind.ok_or("no cells")?;
    Ok((dim, kind, cell_tags))
}

/// The nodes referenced by a cell, numbered in tag order (2D: mapped to the section plane),
/// and the map tag -> index.
#[allow(clippy::type_complexity)]
fn referenced_nodes(
    coords: &HashMap<u64, [f64; 3]>,
    cell_tags: &[&[u64]],
    dim: i32,
) -> std::result::Result<(Vec<[f64; 3]>, HashMap<u64, usize>), String> {
    let mut used: Vec<u64> = cell_tags.iter().flat_map(|c| c.iter().copied()).collect();
    used.sort_unstable();
    used.dedup();
    let mut index: HashMap<u64, usize> = HashMap::with_capacity(used.len());
    let mut points = Vec::with_capacity(used.len());
    for &tag in &used {
        let p =
            coords.get(&tag).ok_or_else(|| format!("an element references node tag {tag}, which is not in $Nodes"))?;
        if !p.iter().all(|x| x.is_finite()) {
            return Err(format!("node {tag} has a non-finite coordinate {p:?}"));
        }
        index.insert(tag, points.len());
        points.push(*p);
    }
    if dim == 2 {
        to_section_plane(&mut points)?;
    }
    Ok((points, index))
}

/// Boundary node sets from the physical groups of dimension `dim - 1`; "bottom" and "top"
/// must be non-empty.
fn boundary_sets(
    bytes: &[u8],
    elements: &mshio::Elements<u64, i32>,
    entities: &mshio::Entities<i32, f64>,
    dim: i32,
    index: &HashMap<u64, usize>,
) -> std::result::Result<BTreeMap<String, Vec<usize>>, String> {
    let names = physical_names(bytes);
    let group_tags: HashMap<i32, Vec<i32>> = match dim - 1 {
        1 => entities.curves.iter().map(|c| (c.tag, c.physical_tags.clone())).collect(),
        _ => entities.surfaces.iter().map(|s| (s.tag, s.physical_tags.clone())).collect(),
    };
    let mut node_sets: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for block in elements.element_blocks.iter().filter(|b| b.entity_dim == dim - 1) {
        for &group in group_tags.get(&block.entity_tag).map(|v| v.as_slice()).unwrap_or(&[]) {
            let group = group.abs();
            let name = names.get(&(dim - 1, group)).cloned().unwrap_or_else(|| default_name(group));
            let set = node_sets.entry(name).or_default();
            for e in &block.elements {
                set.extend(e.nodes.iter().filter_map(|t| index.get(t)));
            }
        }
    }
    for set in node_sets.values_mut() {
        set.sort_unstable();
        set.dedup();
    }
    for required in ["bottom", "top"] {
        if node_sets.get(required).is_none_or(|s| s.is_empty()) {
            let what = if dim == 3 { "Physical Surface" } else { "Physical Curve" };
            return Err(format!(
                "no boundary nodes in group \"{required}\": the mesh needs {what}(\"bottom\", 1) and (\"top\", 2) (found: {:?})",
                node_sets.keys().collect::<Vec<_>>()
            ));
        }
    }
    Ok(node_sets)
}

/// Default name of a boundary physical tag (the contract with the .geo templates).
fn default_name(tag: i32) -> String {
    match tag {
        1 => "bottom".into(),
        2 => "top".into(),
        3 => "sides".into(),
        t => format!("physical_{t}"),
    }
}

fn cell_kind(t: ElementType) -> Option<CellKind> {
    Some(match t {
        ElementType::Tri3 => CellKind::Tri3,
        ElementType::Tri6 => CellKind::Tri6,
        ElementType::Qua4 => CellKind::Quad4,
        ElementType::Tet4 => CellKind::Tet4,
        ElementType::Tet10 => CellKind::Tet10,
        ElementType::Hex8 => CellKind::Hex8,
        _ => return None,
    })
}

/// 1-based line of the position `at` (a sub-slice of `bytes`).
fn line_of(bytes: &[u8], at: &[u8]) -> usize {
    let offset = (at.as_ptr() as usize).saturating_sub(bytes.as_ptr() as usize).min(bytes.len());
    1 + bytes[..offset].iter().filter(|&&b| b == b'\n').count()
}

/// `$PhysicalNames` entries (dim, tag) -> name. The section is text in ASCII and binary files.
fn physical_names(bytes: &[u8]) -> HashMap<(i32, i32), String> {
    let mut names = HashMap::new();
    let Some(start) = find(bytes, b"$PhysicalNames") else { return names };
    let rest = &bytes[start..];
    let end = find(rest, b"$EndPhysicalNames").unwrap_or(rest.len());
    for line in String::from_utf8_lossy(&rest[..end]).lines().skip(2) {
        let mut parts = line.splitn(3, char::is_whitespace);
        if let (Some(d), Some(t), Some(n)) = (parts.next(), parts.next(), parts.next()) {
            if let (Ok(d), Ok(t)) = (d.parse(), t.parse()) {
                names.insert((d, t), n.trim().trim_matches('"').to_string());
            }
        }
    }
    names
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// Map a planar 2D mesh to the section plane: coordinates [x, z, 0] (see the module doc).
fn to_section_plane(points: &mut [[f64; 3]]) -> std::result::Result<(), String> {
    let span = |k: usize| {
        let (lo, hi) =
            points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[k]), hi.max(p[k])));
        hi - lo
    };
    let vertical = if span(2) == 0.0 {
        1
    } else if span(1) == 0.0 {
        2
    } else {
        return Err(
            "a 2D mesh must lie in the plane z = const (file y is vertical) or y = const (file z is vertical)".into()
        );
    };
    for p in points.iter_mut() {
        *p = [p[0], p[vertical], 0.0];
    }
    Ok(())
}

/// The node permutation that reverses a cell's orientation (Gmsh node ordering).
fn reversal(kind: CellKind) -> &'static [usize] {
    match kind {
        CellKind::Tri3 => &[0, 2, 1],
        // Mid-edge nodes 3: (0,1), 4: (1,2), 5: (2,0).
        CellKind::Tri6 => &[0, 2, 1, 5, 4, 3],
        CellKind::Quad4 => &[0, 3, 2, 1],
        CellKind::Tet4 => &[0, 2, 1, 3],
        // Mid-edge nodes 4: (0,1), 5: (1,2), 6: (2,0), 7: (3,0), 8: (3,2), 9: (3,1).
        CellKind::Tet10 => &[0, 2, 1, 3, 6, 5, 4, 7, 9, 8],
        CellKind::Hex8 => &[0, 3, 2, 1, 4, 7, 6, 5],
    }
}

/// Signed measure (twice the area, six times the volume, or the centroid Jacobian) of a cell:
/// positive for the orientation the solvers expect.
fn orientation(kind: CellKind, c: &[usize], p: &[[f64; 3]]) -> f64 {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let triple = |a: [f64; 3], b: [f64; 3], d: [f64; 3]| {
        a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) + a[2] * (b[0] * d[1] - b[1] * d[0])
    };
    let centroid = |ids: [usize; 4]| {
        let mut s = [0.0; 3];
        for i in ids {
            for k in 0..3 {
                s[k] += 0.25 * p[c[i]][k];
            }
        }
        s
    };
    match kind {
        CellKind::Tri3 | CellKind::Tri6 | CellKind::Quad4 => {
            let n = if kind == CellKind::Quad4 { 4 } else { 3 };
            (0..n)
                .map(|i| {
                    let (a, b) = (p[c[i]], p[c[(i + 1) % n]]);
                    a[0] * b[1] - b[0] * a[1]
                })
                .sum()
        }
        CellKind::Tet4 | CellKind::Tet10 => triple(sub(p[c[1]], p[c[0]]), sub(p[c[2]], p[c[0]]), sub(p[c[3]], p[c[0]])),
        CellKind::Hex8 => triple(
            sub(centroid([1, 2, 6, 5]), centroid([0, 3, 7, 4])),
            sub(centroid([3, 2, 6, 7]), centroid([0, 1, 5, 4])),
            sub(centroid([4, 5, 6, 7]), centroid([0, 1, 2, 3])),
        ),
    }
}

fn oriented(kind: CellKind, cell: Vec<usize>, points: &[[f64; 3]]) -> Vec<usize> {
    if orientation(kind, &cell, points) >= 0.0 {
        cell
    } else {
        reversal(kind).iter().map(|&i| cell[i]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gmsh mid-edge nodes of the quadratic cells, after the vertices.
    fn edges(kind: CellKind) -> &'static [(usize, usize)] {
        match kind {
            CellKind::Tri6 => &[(0, 1), (1, 2), (2, 0)],
            CellKind::Tet10 => &[(0, 1), (1, 2), (2, 0), (3, 0), (3, 2), (3, 1)],
            _ => &[],
        }
    }

    /// A cell of each kind with negative orientation (mirrored reference cell), with exact
    /// mid-edge nodes, must come out positive with every mid-edge node still between its ends.
    #[test]
    fn reversal_fixes_orientation_and_keeps_mid_edge_nodes() {
        let mirror = |p: [f64; 3]| [p[1], p[0], p[2]];
        let cases: [(CellKind, Vec<[f64; 3]>); 6] = [
            (CellKind::Tri3, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
            (CellKind::Tri6, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
            (CellKind::Quad4, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]),
            (CellKind::Tet4, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
            (CellKind::Tet10, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
            (
                CellKind::Hex8,
                vec![
                    [0.0, 0.0, 0.0],
                    [1.0, 0.0, 0.0],
                    [1.0, 1.0, 0.0],
                    [0.0, 1.0, 0.0],
                    [0.0, 0.0, 1.0],
                    [1.0, 0.0, 1.0],
                    [1.0, 1.0, 1.0],
                    [0.0, 1.0, 1.0],
                ],
            ),
        ];
        for (kind, vertices) in cases {
            let mut points = vertices.clone();
            for &(a, b) in edges(kind) {
                points.push(std::array::from_fn(|k| 0.5 * (vertices[a][k] + vertices[b][k])));
            }
            let cell: Vec<usize> = (0..kind.nodes()).collect();
            assert!(orientation(kind, &cell, &points) > 0.0, "{kind:?}: reference cell positive");
            let mirrored: Vec<[f64; 3]> = points.iter().map(|&p| mirror(p)).collect();
            assert!(orientation(kind, &cell, &mirrored) < 0.0, "{kind:?}: mirrored cell negative");
            let fixed = oriented(kind, cell.clone(), &mirrored);
            assert!(orientation(kind, &fixed, &mirrored) > 0.0, "{kind:?}");
            let mut sorted = fixed.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, cell, "{kind:?}: a permutation");
            let nv = kind.nodes() - edges(kind).len();
            for (k, &(a, b)) in edges(kind).iter().enumerate() {
                let (pa, pb, pm) = (mirrored[fixed[a]], mirrored[fixed[b]], mirrored[fixed[nv + k]]);
                assert!((0..3).all(|d| pm[d] == 0.5 * (pa[d] + pb[d])), "{kind:?} edge ({a},{b})");
            }
        }
    }
}
