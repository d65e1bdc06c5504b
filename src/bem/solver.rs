//! The half-space BEM as a [`ContactSolver`]: the same [`ContactCase`] as the FE (height map,
//! material, δ schedule from first touch) gives the same [`ForceCurve`].
//!
//! Modelling choices, stated once: the block is replaced by a half-space of the same E* (the
//! FE block's finite depth and free sides are not modelled); cells are centred on the grid's
//! nodes (free: N × N cells of h × h, h = [`HeightMap::spacing`]; periodic: the distinct
//! samples of one period L, [`HeightMap::intervals`]² of them: all N² of an open grid, the
//! (N-1)² of a closed one, whose row and column N-1 are the image of row and column 0 on a
//! period L); plasticity is the pressure cap p ≤ H with H = [`HARDNESS_FACTOR`] · Y from a
//! bilinear material's yield strength (Tabor 1951, "The Hardness of Metals": H ≈ 2.8 Y), or
//! given; the tangent modulus E_t (hardening) is not in this model: use the FE for it.
//! Plane strain (`Space::TwoD`) uses the section y = L/2 with forces for the full depth L.

use super::drivers::{BemStep, Problem};
use super::profile::{mid_profile, profile_problem};
use super::{Boundary, CgSettings};
use crate::error::{require, Result};
use crate::fe::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, Space, WorkDir};
use crate::surface::HeightMap;
use std::time::Instant;

/// H / Y of the pressure cap derived from a yield strength.
pub const HARDNESS_FACTOR: f64 = 2.8;

/// Settings of the BEM solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BemOptions {
    pub boundary: Boundary,
    /// Relative residual of the constrained CG, in (0, 1).
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Pressure cap H (Pa); None: from the material (∞ if elastic, HARDNESS_FACTOR · Y if not).
    pub hardness: Option<f64>,
}

impl Default for BemOptions {
    fn default() -> Self {
        BemOptions { boundary: Boundary::Periodic, tolerance: 1e-11, max_iterations: 20_000, hardness: None }
    }
}

/// A solve with its per-step details and the fields at the last step.
#[derive(Debug, Clone)]
pub struct BemResult {
    pub curve: ForceCurve,
    pub steps: Vec<BemStep>,
    /// Pressures at the last step (Pa), rows × cols.
    pub pressure: Vec<f64>,
    /// Gaps at the last step (m), rows × cols.
    pub gap: Vec<f64>,
    pub rows: usize,
    pub cols: usize,
    /// The cap used (Pa; ∞ when elastic).
    pub hardness: f64,
}

/// The FFT boundary-element solver.
#[derive(Debug, Clone, Default)]
pub struct BemSolver {
    pub options: BemOptions,
}

/// The 3D problem for a height map: all N × N nodes as cells (free) or the samples of one
/// period L (periodic: all N × N of an open grid; the (N-1) × (N-1) of a closed grid, whose
/// row and column N - 1 sit at x = L, the image of row and column 0).
pub fn surface_problem(map: &HeightMap, boundary: Boundary, e_star: f64) -> Result<Problem> {
    let n = map.n;
    require(map.z.len() == n * n, "grid", map.z.len(), &format!("the height map must be square, {n} x {n}"))?;
    let h = map.spacing();
    match boundary {
        Boundary::Free => Problem::new(&map.z, n, n, (h, h), boundary, e_star, map.length),
        Boundary::Periodic => {
            let m = map.intervals();
            let mut z = Vec::with_capacity(m * m);
            for i in 0..m {
                z.extend_from_slice(&map.z[i * n..i * n + m]);
            }
            Problem::new(&z, m, m, (h, h), boundary, e_star, map.length)
        }
    }
}

impl BemSolver {
    pub fn new(options: BemOptions) -> BemSolver {
        BemSolver { options }
    }

    /// The cap for this material: the given H, else ∞ (elastic) or HARDNESS_FACTOR · Y.
    pub fn hardness(&self, material: &Material) -> Result<f64> {
        match (self.options.hardness, material) {
            (Some(h), _) => {
                require(h.is_finite() && h > 0.0, "hardness", h, "H must be > 0 (Pa)")?;
                Ok(h)
            }
            (None, Material::Elastic { .. }) => Ok(f64::INFINITY),
            (None, Material::Bilinear { yield_strength, .. }) => Ok(HARDNESS_FACTOR * yield_strength),
        }
    }

    /// Solve the case's δ schedule (`loads` = None) or the given total forces (N).
    pub fn solve_detailed(&self, case: &ContactCase, loads: Option<&[f64]>) -> Result<BemResult> {
        let start = Instant::now();
        case.material.validate()?;
        let hardness = self.hardness(&case.material)?;
        let e_star = case.material.e_star();
        let map = &case.surface;
        let length = map.length;
        let (mut problem, depth) = match case.space {
            Space::ThreeD => (surface_problem(map, self.options.boundary, e_star)?, 1.0),
            Space::TwoD => {
                let cells = map.intervals();
                (
                    profile_problem(&mid_profile(map), cells, map.spacing(), self.options.boundary, e_star, length)?,
                    length,
                )
            }
        };
        let set =
            CgSettings { tolerance: self.options.tolerance, max_iterations: self.options.max_iterations, hardness };
        let (steps, state) = match loads {
            None => {
                case.validate()?;
                problem.displacement_control(&case.deltas(), &set)?
            }
            Some(w) => problem.load_control(&w.iter().map(|w| w / depth).collect::<Vec<_>>(), &set)?,
        };
        let points = steps
            .iter()
            .map(|s| ForcePoint {
                delta: s.delta,
                force: s.force * depth,
                contact_nodes: Some(s.contact_points),
                contact_area: Some(s.contact_area * depth),
            })
            .collect();
        let curve = ForceCurve {
            solver: "bem".into(),
            points,
            length,
            nominal_area: length * length,
            e_star,
            dofs: problem.cells(),
            seconds: start.elapsed().as_secs_f64(),
            peak_memory_bytes: Some(super::drivers::estimate_bytes(problem.rows, problem.cols, problem.boundary)),
        };
        Ok(BemResult {
            curve,
            steps,
            pressure: state.p,
            gap: state.g,
            rows: problem.rows,
            cols: problem.cols,
            hardness,
        })
    }
}

impl ContactSolver for BemSolver {
    fn name(&self) -> &str {
        match self.options.boundary {
            Boundary::Periodic => "bem",
            Boundary::Free => "bem-free",
        }
    }
    fn solve(&self, case: &ContactCase, _work: &WorkDir) -> Result<ForceCurve> {
        Ok(self.solve_detailed(case, None)?.curve)
    }
}
