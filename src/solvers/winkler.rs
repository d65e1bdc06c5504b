//! The elastic-foundation (Winkler) estimate of the rough block's force curve: every surface
//! grid point is an independent column of depth L and modulus E' that is compressed once the
//! flat reaches it,
//!
//!   P(δ) = Σ_i (E' / L) (δ - g_i)_+ a_i,    g_i = z_max - z_i,
//!
//! with a_i the trapezoidal area weight of grid point i (3D: the whole map; 2D: the section
//! y = 0, times the depth L). Given a [`ContactCase`] (elastic only), it returns a
//! [`ForceCurve`] with contact areas. A cheap, crude model (no interaction between asperities,
//! Johnson 1985, *Contact Mechanics*, §4.3 for the elastic foundation): it gives the study's
//! pipeline something to run in seconds; it is not a substitute for the FE solvers.

use crate::error::{Error, Result};
use crate::fe::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, Space, WorkDir};

/// The Winkler-foundation contact solver.
#[derive(Debug, Clone, Copy, Default)]
pub struct WinklerSolver;

impl ContactSolver for WinklerSolver {
    fn name(&self) -> &str {
        "winkler"
    }

    fn solve(&self, case: &ContactCase, _work: &WorkDir) -> Result<ForceCurve> {
        case.validate()?;
        let case = &*case.on_closed_grid();
        if !matches!(case.material, Material::Elastic { .. }) {
            return Err(Error::param("material", "bilinear", "the winkler estimate is elastic only"));
        }
        let t = std::time::Instant::now();
        let s = &case.surface;
        let (n, h, l) = (s.n, s.spacing(), s.length);
        let w = |i: usize| if i == 0 || i + 1 == n { 0.5 * h } else { h };
        // (gap, area weight) per grid point.
        let cols: Vec<(f64, f64)> = match case.space {
            Space::ThreeD => {
                (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| (s.at(i, j), w(i) * w(j))).collect()
            }
            Space::TwoD => (0..n).map(|i| (s.at(i, 0), w(i) * l)).collect(),
        };
        let zmax = cols.iter().map(|c| c.0).fold(f64::NEG_INFINITY, f64::max);
        let stiff = case.material.e_star() / l;
        let points = case
            .deltas()
            .into_iter()
            .map(|d| {
                let (mut force, mut area, mut nodes) = (0.0, 0.0, 0);
                for &(z, a) in &cols {
                    let pen = d - (zmax - z);
                    if pen > 0.0 {
                        force += stiff * pen * a;
                        area += a;
                        nodes += 1;
                    }
                }
                ForcePoint { delta: d, force, contact_nodes: Some(nodes), contact_area: Some(area) }
            })
            .collect();
        Ok(ForceCurve {
            solver: "winkler".into(),
            points,
            length: l,
            nominal_area: l * l,
            e_star: case.material.e_star(),
            dofs: cols.len(),
            seconds: t.elapsed().as_secs_f64(),
            peak_memory_bytes: None,
        })
    }
}
