//! The options of a static contact case as the `static` and `deck` commands and the Python
//! `static()` and `bem()` take them: the material (elastic, or von Mises with bilinear
//! hardening: E, ν, Y, E_t), the number of equal displacement steps of the δ schedule, the
//! mesh size (refinement, grading, layers), the fit window of `static` and the time an
//! external program may run. The defaults are declared here once; both fronts build this type
//! (the surface, the model space and the schedule's δ_max come with the case).

use crate::external::DEFAULT_TIMEOUT;
use crate::fe::{Material, MeshSpec};

/// Which constitutive law the block has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MaterialKind {
    /// Linear isotropic elasticity (E, ν).
    #[default]
    Elastic,
    /// Von Mises with bilinear isotropic hardening (E, ν, Y, E_t).
    Bilinear,
}

/// The case options besides the surface, the model space and δ_max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticOptions {
    pub material: MaterialKind,
    /// Young's modulus E (Pa).
    pub young: f64,
    /// Poisson's ratio ν.
    pub poisson: f64,
    /// Yield strength Y (Pa), bilinear material (the BEM's cap is 2.8 Y).
    pub yield_strength: f64,
    /// Tangent modulus E_t (Pa), bilinear material; 0 = perfectly plastic.
    pub tangent_modulus: f64,
    /// Equal displacement steps up to δ_max.
    pub steps: usize,
    /// Subdivisions of each surface-grid cell in x and y.
    pub refine: usize,
    /// Thickness ratio of the bottom to the top element layer (≥ 1).
    pub grading: f64,
    /// Element layers through the depth.
    pub layers: usize,
    /// Fit window of `static`: lowest and highest δ as fractions of δ_max.
    pub fit_from: f64,
    pub fit_to: f64,
    /// Seconds an external program (Gmsh, a solver) may run before it is killed.
    pub timeout: f64,
}

impl Default for StaticOptions {
    fn default() -> Self {
        let mesh = MeshSpec::default();
        StaticOptions {
            material: MaterialKind::Elastic,
            young: 200e9,
            poisson: 0.3,
            yield_strength: 250e6,
            tangent_modulus: 10e9,
            steps: 20,
            refine: mesh.refinement,
            grading: mesh.grading,
            layers: mesh.layers,
            fit_from: 0.1,
            fit_to: 1.0,
            timeout: DEFAULT_TIMEOUT.as_secs_f64(),
        }
    }
}

impl StaticOptions {
    /// The material of these options (checked with the case: [`crate::fe::ContactCase::validate`]).
    pub fn material(&self) -> Material {
        match self.material {
            MaterialKind::Elastic => Material::Elastic { young: self.young, poisson: self.poisson },
            MaterialKind::Bilinear => Material::Bilinear {
                young: self.young,
                poisson: self.poisson,
                yield_strength: self.yield_strength,
                tangent_modulus: self.tangent_modulus,
            },
        }
    }
}
