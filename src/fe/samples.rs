//! Sample problems with known answers, shared by the FE tests and `bench::fe`.
//!
//! - Hertz (docs/theory.md §2 static contact; Johnson 1985, eq. 4.23): a paraboloid z = -r²/(2R) on an elastic
//!   half-space pressed by a rigid flat, P = (4/3) E' R^(1/2) δ^(3/2), contact radius
//!   a = (R δ)^(1/2). Modelled as a quarter of the block (symmetry planes x = L/2, y = L/2),
//!   plan mesh refined around the apex, so that a ≪ L at a modest cost; the quarter's force
//!   is multiplied by 4.
//! - Uniaxial strain: a flat-topped block with rollers on its sides, P = M δ L² / L with the
//!   constrained modulus M = E (1 - ν) / ((1 + ν)(1 - 2ν)).

use super::case::{ContactCase, ForceCurve, Material, MeshSpec, Space};
use crate::error::Result;
use crate::mesh::{builder, Mesh};
use crate::surface::{HeightMap, SurfaceKind};

/// Hertz force P = (4/3) E' R^(1/2) δ^(3/2) (N).
pub fn hertz_force(e_star: f64, radius: f64, delta: f64) -> f64 {
    4.0 / 3.0 * e_star * radius.sqrt() * delta.powf(1.5)
}

/// The Hertz sample: block edge L, apex radius R, the largest contact radius as a fraction of L.
#[derive(Debug, Clone, Copy)]
pub struct HertzSample {
    pub length: f64,
    pub radius: f64,
    /// a_max / L at δ_max.
    pub contact_fraction: f64,
    pub steps: usize,
    pub young: f64,
    pub poisson: f64,
}

impl Default for HertzSample {
    fn default() -> Self {
        HertzSample { length: 1e-6, radius: 1e-5, contact_fraction: 0.04, steps: 8, young: 200e9, poisson: 0.3 }
    }
}

impl HertzSample {
    pub fn delta_max(&self) -> f64 {
        (self.contact_fraction * self.length).powi(2) / self.radius
    }

    pub fn case(&self, material: Material) -> Result<ContactCase> {
        let surface = HeightMap::generate(&SurfaceKind::Paraboloid { radius: self.radius, length: self.length }, 3)?;
        Ok(ContactCase {
            surface,
            space: Space::ThreeD,
            mesh: MeshSpec::default(),
            material,
            delta_max: self.delta_max(),
            steps: self.steps,
        })
    }

    pub fn elastic_case(&self) -> Result<ContactCase> {
        self.case(Material::Elastic { young: self.young, poisson: self.poisson })
    }

    /// Quarter-block mesh: `fine` equal cells over 1.25 a_max from the apex in x and y, then
    /// cells growing geometrically to the edge; layers graded from the fine size at the top.
    pub fn mesh(&self, fine: usize) -> Result<Mesh> {
        let case = self.elastic_case()?;
        let l = self.length;
        let c = 0.5 * l;
        let window = 1.25 * self.contact_fraction * l;
        let h = window / fine as f64;
        let coarse = (fine / 2).max(4);
        let full = builder::centred_lines(l, 2.0 * window, 2 * fine, coarse)?;
        let lines: Vec<f64> = full.into_iter().filter(|&x| x >= c - 1e-12 * l).collect();
        // Layers: top thickness about h, growing geometrically to the base.
        let layers = (fine + 4).max(8);
        let fractions = builder::graded_fractions(layers, grading_for(l, h, layers));
        let mut mesh = builder::block_mesh_on_lines(&case.surface, Space::ThreeD, &lines, &lines, &fractions)?;
        let on = |v: f64| (v - c).abs() <= 1e-9 * l;
        let fx: Vec<usize> = (0..mesh.nodes.len()).filter(|&n| on(mesh.nodes[n][0])).collect();
        let fy: Vec<usize> = (0..mesh.nodes.len()).filter(|&n| on(mesh.nodes[n][1])).collect();
        mesh.node_sets.insert("fixed_x".into(), fx);
        mesh.node_sets.insert("fixed_y".into(), fy);
        Ok(mesh)
    }

    /// The full-block force from a quarter-model curve (× 4).
    pub fn full_block(curve: &mut ForceCurve) {
        for p in &mut curve.points {
            p.force *= 4.0;
            p.contact_area = p.contact_area.map(|a| 4.0 * a);
        }
    }

    /// Largest relative deviation |P - P_Hertz| / P_Hertz over the curve.
    pub fn max_error(&self, curve: &ForceCurve) -> f64 {
        let e_star = self.young / (1.0 - self.poisson * self.poisson);
        curve
            .points
            .iter()
            .map(|p| (p.force / hertz_force(e_star, self.radius, p.delta) - 1.0).abs())
            .fold(0.0, f64::max)
    }
}

/// Grading ratio (bottom / top layer) for `layers` layers over `depth` whose top layer is `h`.
fn grading_for(depth: f64, h: f64, layers: usize) -> f64 {
    // h (r^m - 1)/(r - 1) = depth for the per-layer ratio r (bisection), grading = r^(m-1).
    let m = layers as i32;
    let total = |r: f64| if (r - 1.0).abs() < 1e-12 { h * m as f64 } else { h * (r.powi(m) - 1.0) / (r - 1.0) };
    if total(1.0) >= depth {
        return 1.0;
    }
    let (mut lo, mut hi) = (1.0, 10.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if total(mid) < depth {
            lo = mid
        } else {
            hi = mid
        }
    }
    (0.5 * (lo + hi)).powi(m - 1)
}

/// Constrained (uniaxial-strain) modulus M = E (1 - ν) / ((1 + ν)(1 - 2ν)).
pub fn constrained_modulus(young: f64, poisson: f64) -> f64 {
    young * (1.0 - poisson) / ((1.0 + poisson) * (1.0 - 2.0 * poisson))
}

/// A flat-topped block (built-in mesher) with rollers on its sides: uniaxial strain.
pub fn uniaxial_block(
    space: Space,
    cells: usize,
    layers: usize,
    material: Material,
    delta_max: f64,
    steps: usize,
) -> Result<(Mesh, ContactCase)> {
    let surface = HeightMap::generate(&SurfaceKind::Flat { length: 1e-6 }, cells + 1)?;
    let spec = MeshSpec { layers, grading: 3.0, ..MeshSpec::default() };
    let case = ContactCase { surface, space, mesh: spec.clone(), material, delta_max, steps };
    let mut mesh = builder::block_mesh(&case.surface, space, &spec)?;
    let l = case.surface.length;
    let on = |v: f64, at: f64| (v - at).abs() <= 1e-9 * l;
    let horizontal = if mesh.dim == 3 { 2 } else { 1 };
    for (d, name) in ["fixed_x", "fixed_y"].iter().enumerate().take(horizontal) {
        let set: Vec<usize> =
            (0..mesh.nodes.len()).filter(|&n| on(mesh.nodes[n][d], 0.0) || on(mesh.nodes[n][d], l)).collect();
        mesh.node_sets.insert(name.to_string(), set);
    }
    Ok((mesh, case))
}
