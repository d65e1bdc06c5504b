//! Global assembly of the small-strain equilibrium residual and its consistent tangent:
//! f_int(u) = Σ_e Σ_g w_g |J_g| Bᵀ σ(B u_e), K(u) = ∂f_int/∂u = Σ_e Σ_g w_g |J_g| Bᵀ D_alg B,
//! with σ and D_alg = ∂σ/∂ε from `fe::material::stress_update` at each Gauss point.
//!
//! Unknowns: `dim` displacement components per node, DOF `node * dim + component`; the
//! vertical component (z in 3D, the second coordinate in 2D) is component `dim - 1`. The
//! matrix pattern (lower triangle) is built once from the cell connectivity.

use super::elements::{b_block, Geometry};
use super::material::{stress_update, MaterialState, Tangent, Voigt};
use super::sparse::LowerCsc;
use crate::error::Result;
use crate::fe::case::Material;
use crate::mesh::Mesh;

/// Element loops over one mesh with a fixed matrix pattern.
pub struct Assembler {
    pub dim: usize,
    pub dofs: usize,
    pub geometry: Geometry,
    /// The tangent (values overwritten by [`Assembler::assemble`]).
    pub matrix: LowerCsc,
    cells: Vec<Vec<usize>>,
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
        Ok(Assembler { dim, dofs: n * dim, geometry, matrix, cells: mesh.cells.clone() })
    }

    /// Number of Gauss points (length of a material state vector).
    pub fn points(&self) -> usize {
        self.cells.len() * self.geometry.points_per_cell
    }

    /// Assemble f_int(u) and, when `tangent`, K(u) into `self.matrix`, from the converged
    /// states `old`.
    pub fn assemble(&mut self, material: &Material, u: &[f64], old: &[MaterialState], tangent: bool) -> Assembled {
        let dim = self.dim;
        let nn = self.geometry.nodes_per_cell;
        let np = self.geometry.points_per_cell;
        let nd = nn * dim;
        if tangent {
            self.matrix.values.iter_mut().for_each(|v| *v = 0.0);
        }
        let mut internal = vec![0.0; self.dofs];
        let mut states = Vec::with_capacity(old.len());
        let mut plastic_points = 0;
        let mut ke = vec![0.0; nd * nd];
        let mut fe = vec![0.0; nd];
        let mut blocks = vec![[[0.0; 3]; 6]; nn];
        let mut db = vec![[[0.0; 3]; 6]; nn];
        for c in 0..self.cells.len() {
            ke.iter_mut().for_each(|v| *v = 0.0);
            fe.iter_mut().for_each(|v| *v = 0.0);
            let cell = &self.cells[c];
            for g in 0..np {
                let w = self.geometry.weight[c * np + g];
                let grads = self.geometry.gradients(c, g);
                let mut strain: Voigt = [0.0; 6];
                for a in 0..nn {
                    blocks[a] = b_block(&grads[a], dim);
                    for k in 0..6 {
                        for d in 0..dim {
                            strain[k] += blocks[a][k][d] * u[cell[a] * dim + d];
                        }
                    }
                }
                let up = stress_update(material, &strain, &old[c * np + g]);
                states.push(up.state);
                plastic_points += up.plastic as usize;
                for a in 0..nn {
                    for d in 0..dim {
                        fe[a * dim + d] += w * (0..6).map(|k| blocks[a][k][d] * up.stress[k]).sum::<f64>();
                    }
                }
                if tangent {
                    let dmat: &Tangent = &up.tangent;
                    for a in 0..nn {
                        for k in 0..6 {
                            for d in 0..dim {
                                db[a][k][d] = (0..6).map(|m| dmat[k][m] * blocks[a][m][d]).sum();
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
            }
            for a in 0..nn {
                for i in 0..dim {
                    let r = cell[a] * dim + i;
                    internal[r] += fe[a * dim + i];
                    if !tangent {
                        continue;
                    }
                    for b in 0..nn {
                        for j in 0..dim {
                            let s = cell[b] * dim + j;
                            if r >= s {
                                let p = self.matrix.position(r, s).expect("entry in the assembled pattern");
                                self.matrix.values[p] += ke[(a * dim + i) * nd + b * dim + j];
                            }
                        }
                    }
                }
            }
        }
        Assembled { internal, states, plastic_points }
    }
}
