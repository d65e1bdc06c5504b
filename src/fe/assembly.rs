//! Global assembly of the small-strain equilibrium residual and its consistent tangent:
//! f_int(u) = Σ_e Σ_g w_g |J_g| Bᵀ σ(B u_e), K(u) = ∂f_int/∂u = Σ_e Σ_g w_g |J_g| Bᵀ D_alg B,
//! with σ and D_alg = ∂σ/∂ε from `fe::material::stress_update` at each Gauss point; K(u) is
//! kept as K_e + Σ_yielding w |J| Bᵀ (D_alg - D_e) B.
//!
//! Unknowns: `dim` displacement components per node, DOF `node * dim + component`; the
//! vertical component (z in 3D, the second coordinate in 2D) is component `dim - 1`. The
//! matrix pattern (lower triangle) is built once from the cell connectivity. The element loop
//! (stress updates, cell forces, yielding cells' corrections) runs on all cores in fixed
//! ranges of cells; the cell results are added in cell order, so the sums do not depend on
//! the number of threads.

use super::elements::{b_block, Geometry};
use super::material::{elastic_tangent, stress_update, MaterialState, Tangent, Voigt};
use super::sparse::LowerCsc;
use crate::error::Result;
use crate::fe::case::Material;
use crate::mesh::Mesh;
use rayon::prelude::*;
use std::ops::Range;

/// Element loops over one mesh with a fixed matrix pattern.
pub struct Assembler {
    pub dim: usize,
    pub dofs: usize,
    pub geometry: Geometry,
    /// The tangent (values overwritten by [`Assembler::assemble`]).
    pub matrix: LowerCsc,
    cells: Vec<Vec<usize>>,
    /// The elastic stiffness K_e and the D_e it was assembled with.
    elastic: Option<(Tangent, Vec<f64>)>,
}

/// Cells per task of the parallel element loop: fixed, so that the sums (per cell, then in
/// cell order) and the result do not depend on the number of threads.
const CELL_CHUNK: usize = 512;

/// `cells` cut into consecutive ranges of [`CELL_CHUNK`] cells (the last one shorter).
fn cell_ranges(cells: Range<usize>) -> Vec<Range<usize>> {
    cells.clone().step_by(CELL_CHUNK).map(|s| s..cells.end.min(s + CELL_CHUNK)).collect()
}

/// The element loop's output for one range of cells.
struct Part {
    /// Nodal internal forces, `nodes × dim` per cell.
    forces: Vec<f64>,
    states: Vec<MaterialState>,
    plastic_points: usize,
    /// (cell, correction stiffness) of the yielding cells.
    yielding: Vec<(usize, Vec<f64>)>,
}

/// What one assembly produced besides the matrix.
pub struct Assembled {
    /// Internal force f_int (N).
    pub internal: Vec<f64>,
    /// Trial material states at every Gauss point.
    pub states: Vec<MaterialState>,
    /// Number of Gauss points yielding.
    pub plastic_points: usize,
}

impl Assembler {
    pub fn new(mesh: &Mesh) -> Result<Assembler> {
        let geometry = Geometry::new(mesh)?;
        let dim = mesh.dim;
        let n = mesh.nodes.len();
        let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
        for cell in &mesh.cells {
            for &a in cell {
                neighbours[a].extend_from_slice(cell);
            }
        }
        let mut columns = Vec::with_capacity(n * dim);
        for (b, nb) in neighbours.iter_mut().enumerate() {
            nb.push(b);
            nb.sort_unstable();
            nb.dedup();
            for _cb in 0..dim {
                columns.push(nb.iter().flat_map(|&a| (0..dim).map(move |ca| a * dim + ca)).collect());
            }
        }
        let matrix = LowerCsc::from_columns(n * dim, columns);
        Ok(Assembler { dim, dofs: n * dim, geometry, matrix, cells: mesh.cells.clone(), elastic: None })
    }

    /// Number of Gauss points (length of a material state vector).
    pub fn points(&self) -> usize {
        self.cells.len() * self.geometry.points_per_cell
    }

    /// Assemble f_int(u) and, when `tangent`, K(u) into `self.matrix`, from the converged
    /// states `old`.
    ///
    /// The tangent is the elastic stiffness K_e (assembled once per material and kept) plus
    /// Σ w |J| Bᵀ (D_alg - D_e) B over the yielding Gauss points only: a plastic zone of a few
    /// cells costs a few cells, not a sweep over the mesh.
    pub fn assemble(&mut self, material: &Material, u: &[f64], old: &[MaterialState], tangent: bool) -> Assembled {
        let elastic = elastic_tangent(material.young(), material.poisson());
        if tangent {
            self.stiffness(material);
        }
        let (dim, nn) = (self.dim, self.geometry.nodes_per_cell);
        let nd = nn * dim;
        let parts: Vec<Part> = cell_ranges(0..self.cells.len())
            .into_par_iter()
            .map(|r| self.cell_range(r, material, u, old, &elastic, tangent))
            .collect();
        let mut internal = vec![0.0; self.dofs];
        let mut states = Vec::with_capacity(old.len());
        let mut plastic_points = 0;
        for (k, part) in parts.into_iter().enumerate() {
            for (i, fe) in part.forces.chunks(nd).enumerate() {
                for (a, &node) in self.cells[k * CELL_CHUNK + i].iter().enumerate() {
                    for d in 0..dim {
                        internal[node * dim + d] += fe[a * dim + d];
                    }
                }
            }
            states.extend(part.states);
            plastic_points += part.plastic_points;
            for (c, ke) in &part.yielding {
                self.scatter(*c, ke);
            }
        }
        Assembled { internal, states, plastic_points }
    }

    /// Put the elastic stiffness K_e of `material` into `self.matrix` (assembled once per
    /// material and kept). The cell matrices are computed on all cores in fixed ranges of
    /// cells and added in cell order (the same bits at any thread count).
    pub fn stiffness(&mut self, material: &Material) {
        let elastic = elastic_tangent(material.young(), material.poisson());
        let stale = self.elastic.as_ref().map(|(d, _)| *d != elastic).unwrap_or(true);
        if stale {
            self.matrix.values.iter_mut().for_each(|v| *v = 0.0);
            // A group of ranges at a time keeps the cell matrices held at once small.
            let ncells = self.cells.len();
            let group = 16 * CELL_CHUNK;
            for start in (0..ncells).step_by(group) {
                let cells = start..ncells.min(start + group);
                let parts: Vec<Vec<Vec<f64>>> = cell_ranges(cells.clone())
                    .into_par_iter()
                    .map(|r| r.map(|c| self.cell_stiffness(c, |_| Some(&elastic))).collect())
                    .collect();
                for (c, ke) in cells.zip(parts.iter().flatten()) {
                    self.scatter(c, ke);
                }
            }
            self.elastic = Some((elastic, self.matrix.values.clone()));
        }
        let (_, values) = self.elastic.as_ref().expect("elastic stiffness");
        self.matrix.values.copy_from_slice(values);
    }

    /// The element loop over `cells`: nodal internal forces, trial states and, when `tangent`,
    /// the stiffness corrections Σ w |J| Bᵀ (D_alg - D_e) B of the yielding cells.
    fn cell_range(
        &self,
        cells: Range<usize>,
        material: &Material,
        u: &[f64],
        old: &[MaterialState],
        elastic: &Tangent,
        tangent: bool,
    ) -> Part {
        let dim = self.dim;
        let nn = self.geometry.nodes_per_cell;
        let np = self.geometry.points_per_cell;
        let nd = nn * dim;
        let mut part = Part {
            forces: vec![0.0; cells.len() * nd],
            states: Vec::with_capacity(cells.len() * np),
            plastic_points: 0,
            yielding: Vec::new(),
        };
        let mut corrections: Vec<Option<Tangent>> = vec![None; np];
        for (i, c) in cells.enumerate() {
            let cell = &self.cells[c];
            let fe = &mut part.forces[i * nd..(i + 1) * nd];
            let mut yielding = false;
            for (g, correction) in corrections.iter_mut().enumerate() {
                let w = self.geometry.weight[c * np + g];
                let grads = self.geometry.gradients(c, g);
                let mut strain: Voigt = [0.0; 6];
                for a in 0..nn {
                    let block = b_block(&grads[a], dim);
                    for k in 0..6 {
                        for d in 0..dim {
                            strain[k] += block[k][d] * u[cell[a] * dim + d];
                        }
                    }
                }
                let up = stress_update(material, &strain, &old[c * np + g]);
                part.states.push(up.state);
                part.plastic_points += up.plastic as usize;
                for a in 0..nn {
                    let block = b_block(&grads[a], dim);
                    for d in 0..dim {
                        fe[a * dim + d] += w * (0..6).map(|k| block[k][d] * up.stress[k]).sum::<f64>();
                    }
                }
                *correction = if up.plastic {
                    yielding = true;
                    Some(std::array::from_fn(|i| std::array::from_fn(|j| up.tangent[i][j] - elastic[i][j])))
                } else {
                    None
                };
            }
            if tangent && yielding {
                part.yielding.push((c, self.cell_stiffness(c, |g| corrections[g].as_ref())));
            }
        }
        part
    }

    /// Σ_g w_g |J_g| Bᵀ D_g B of cell `c` (row-major, `nodes × dim` square) over the points
    /// where `d(g)` gives a matrix.
    fn cell_stiffness<'a>(&self, c: usize, d: impl Fn(usize) -> Option<&'a Tangent>) -> Vec<f64> {
        let dim = self.dim;
        let nn = self.geometry.nodes_per_cell;
        let nd = nn * dim;
        let mut ke = vec![0.0; nd * nd];
        let mut blocks = vec![[[0.0; 3]; 6]; nn];
        let mut db = vec![[[0.0; 3]; 6]; nn];
        for g in 0..self.geometry.points_per_cell {
            let Some(dmat) = d(g) else { continue };
            let w = self.geometry.weight[c * self.geometry.points_per_cell + g];
            let grads = self.geometry.gradients(c, g);
            for a in 0..nn {
                blocks[a] = b_block(&grads[a], dim);
                for k in 0..6 {
                    for j in 0..dim {
                        db[a][k][j] = (0..6).map(|m| dmat[k][m] * blocks[a][m][j]).sum();
                    }
                }
            }
            for a in 0..nn {
                for b in 0..nn {
                    for i in 0..dim {
                        for j in 0..dim {
                            let v: f64 = (0..6).map(|k| blocks[a][k][i] * db[b][k][j]).sum();
                            ke[(a * dim + i) * nd + b * dim + j] += w * v;
                        }
                    }
                }
            }
        }
        ke
    }

    /// Add the lower triangle of the cell matrix `ke` into `self.matrix`.
    fn scatter(&mut self, c: usize, ke: &[f64]) {
        let dim = self.dim;
        let cell = &self.cells[c];
        let nd = cell.len() * dim;
        for (a, &na) in cell.iter().enumerate() {
            for i in 0..dim {
                let r = na * dim + i;
                for (b, &nb) in cell.iter().enumerate() {
                    for j in 0..dim {
                        let s = nb * dim + j;
                        if r >= s {
                            let p = self.matrix.position(r, s).expect("entry in the assembled pattern");
                            self.matrix.values[p] += ke[(a * dim + i) * nd + b * dim + j];
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::{MeshSpec, Space};
    use crate::mesh::builder;
    use crate::surface::{HeightMap, SurfaceKind};

    /// The assembled tangent K_e + Σ Bᵀ(D_alg - D_e)B equals the finite-difference derivative
    /// of the assembled f_int at a state with yielding and elastic points (central differences,
    /// step 1e-7 of the displacement scale; tolerance 1e-5 of the largest entry).
    #[test]
    fn assembled_tangent_matches_finite_differences() {
        let surface = HeightMap::generate(&SurfaceKind::Flat { length: 1e-6 }, 3).unwrap();
        let mesh =
            builder::block_mesh(&surface, Space::ThreeD, &MeshSpec { layers: 2, ..MeshSpec::default() }).unwrap();
        let material = Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 250e6, tangent_modulus: 10e9 };
        let mut asm = Assembler::new(&mesh).unwrap();
        let old = vec![MaterialState::default(); asm.points()];
        // A displacement field that yields the upper points only: u_z = -c s³ (strain ∝ s²).
        let z0 = mesh.nodes.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
        let u: Vec<f64> = mesh
            .nodes
            .iter()
            .flat_map(|p| {
                let s = (p[2] - z0) / 1e-6;
                [1e-10 * s * p[0] / 1e-6, 0.0, -1.67e-9 * s * s * s]
            })
            .collect();
        let a = asm.assemble(&material, &u, &old, true);
        assert!(
            a.plastic_points > 0 && a.plastic_points < asm.points(),
            "plastic {} of {}",
            a.plastic_points,
            asm.points()
        );
        let k = asm.matrix.clone();
        let scale = k.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let h = 1e-7 * 1.67e-9;
        for j in (0..asm.dofs).step_by(5) {
            let mut up = u.clone();
            let mut down = u.clone();
            up[j] += h;
            down[j] -= h;
            let fp = asm.assemble(&material, &up, &old, false).internal;
            let fm = asm.assemble(&material, &down, &old, false).internal;
            let mut e = vec![0.0; asm.dofs];
            e[j] = 1.0;
            let column = k.sym_matvec(&e);
            for i in 0..asm.dofs {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((fd - column[i]).abs() <= 1e-5 * scale, "K[{i},{j}] = {} vs FD {fd}", column[i]);
            }
        }
    }
}
