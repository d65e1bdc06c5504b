//! The static contact problem as data, and the one interface every contact solver implements.
//!
//! A [`ContactCase`] is a deformable block L × L × L (or its plane-strain section L × L) whose
//! top face is a [`HeightMap`], bottom face fixed, pressed by a rigid frictionless flat that
//! starts touching the highest point and moves down by δ in equal steps to `delta_max`
//! (docs/theory.md §2 static contact). A solver returns a [`ForceCurve`]: the total normal reaction P(δ) per step.
//! Normalisation (docs/theory.md §2 static contact): P* = P / (A_0 E'), δ* = δ / L, A_0 = L², E' = E / (1 - ν²).

use crate::error::{require, Result};
pub use crate::mesh::spec::{MeshSpec, Mesher, Space};
use crate::surface::HeightMap;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The largest admissible Young's modulus (Pa).
pub const MAX_YOUNG: f64 = 1e18;
/// Above this Poisson's ratio linear elements lock ([`ContactCase::warnings`]).
pub const LOCKING_POISSON: f64 = 0.49;

/// Constitutive law of the block.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Material {
    /// Linear isotropic elasticity.
    Elastic {
        /// Young's modulus E (Pa), > 0.
        young: f64,
        /// Poisson's ratio ν, in (-1, 0.5).
        poisson: f64,
    },
    /// Von Mises plasticity with bilinear isotropic hardening.
    Bilinear {
        /// Young's modulus E (Pa), > 0.
        young: f64,
        /// Poisson's ratio ν, in (-1, 0.5).
        poisson: f64,
        /// Initial yield strength Y (Pa), > 0.
        yield_strength: f64,
        /// Tangent modulus E_t of the uniaxial stress-strain curve (Pa), 0 ≤ E_t < E.
        /// The plastic (hardening) modulus is H = E E_t / (E - E_t).
        tangent_modulus: f64,
    },
}

impl Material {
    pub fn young(&self) -> f64 {
        match *self {
            Material::Elastic { young, .. } | Material::Bilinear { young, .. } => young,
        }
    }
    pub fn poisson(&self) -> f64 {
        match *self {
            Material::Elastic { poisson, .. } | Material::Bilinear { poisson, .. } => poisson,
        }
    }
    /// Plane-strain modulus E' = E / (1 - ν²).
    pub fn e_star(&self) -> f64 {
        self.young() / (1.0 - self.poisson().powi(2))
    }
    /// Plastic modulus H = E E_t / (E - E_t) (None for an elastic material).
    pub fn hardening_modulus(&self) -> Option<f64> {
        match *self {
            Material::Elastic { .. } => None,
            Material::Bilinear { young, tangent_modulus, .. } => {
                Some(young * tangent_modulus / (young - tangent_modulus))
            }
        }
    }
    pub fn validate(&self) -> Result<()> {
        let (e, nu) = (self.young(), self.poisson());
        require(e.is_finite() && e > 0.0, "young", e, "Young's modulus must be > 0 (Pa)")?;
        require(
            e <= MAX_YOUNG,
            "young",
            e,
            "Young's modulus must be <= 1e18 Pa (a million times diamond's; larger values overflow the stiffness)",
        )?;
        require(nu > -1.0 && nu < 0.5, "poisson", nu, "Poisson's ratio must be in (-1, 0.5)")?;
        if let Material::Bilinear { yield_strength, tangent_modulus, .. } = *self {
            require(
                yield_strength.is_finite() && yield_strength > 0.0,
                "yield_strength",
                yield_strength,
                "yield strength must be > 0 (Pa)",
            )?;
            require(
                tangent_modulus >= 0.0 && tangent_modulus < e,
                "tangent_modulus",
                tangent_modulus,
                "tangent modulus must satisfy 0 <= E_t < E",
            )?;
        }
        Ok(())
    }
}

/// One static contact problem, solved the same way by every [`ContactSolver`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ContactCase {
    pub surface: HeightMap,
    pub space: Space,
    pub mesh: MeshSpec,
    pub material: Material,
    /// Final interference δ_max of the rigid flat (m), > 0.
    pub delta_max: f64,
    /// Number of equal displacement steps, ≥ 1.
    pub steps: usize,
}

impl ContactCase {
    /// The case with its surface on the closed grid ([`HeightMap::to_closed`]): what the
    /// solvers that mesh a block with a node at every sample (the FE, Winkler) take. A case
    /// already closed is borrowed as it is.
    pub fn on_closed_grid(&self) -> std::borrow::Cow<'_, ContactCase> {
        match self.surface.to_closed() {
            std::borrow::Cow::Borrowed(_) => std::borrow::Cow::Borrowed(self),
            std::borrow::Cow::Owned(surface) => std::borrow::Cow::Owned(ContactCase {
                surface,
                space: self.space,
                mesh: self.mesh.clone(),
                material: self.material,
                delta_max: self.delta_max,
                steps: self.steps,
            }),
        }
    }

    pub fn validate(&self) -> Result<()> {
        self.validate_setup()?;
        require(self.delta_max.is_finite() && self.delta_max > 0.0, "delta-max", self.delta_max, "must be > 0 (m)")?;
        require(
            self.delta_max < self.surface.length,
            "delta-max",
            self.delta_max,
            &format!(
                "must be < the block edge L = {:e} m (the flat would pass through the block)",
                self.surface.length
            ),
        )?;
        require(self.steps >= 1, "steps", self.steps, "must be >= 1")
    }
    /// [`ContactCase::validate`] without the δ schedule (`delta_max`, `steps`): the material
    /// and the mesh, for load control.
    pub fn validate_setup(&self) -> Result<()> {
        self.material.validate()?;
        require(self.mesh.refinement >= 1, "refinement", self.mesh.refinement, "must be >= 1")?;
        require(self.mesh.layers >= 1, "layers", self.mesh.layers, "must be >= 1")?;
        require(self.mesh.grading >= 1.0, "grading", self.mesh.grading, "must be >= 1")?;
        require(
            self.mesh.order == 1 || self.mesh.order == 2,
            "order",
            self.mesh.order,
            "element order must be 1 or 2",
        )?;
        Ok(())
    }
    /// Warnings on a valid case whose results are doubtful: volumetric locking of linear
    /// elements near incompressibility (ν > 0.49).
    pub fn warnings(&self) -> Vec<String> {
        let nu = self.material.poisson();
        let mut w = Vec::new();
        if nu > LOCKING_POISSON && self.mesh.order == 1 {
            w.push(format!(
                "Poisson's ratio {nu} > {LOCKING_POISSON} with linear elements: volumetric locking makes the block too stiff \
                 (the force is overestimated); use quadratic elements (order 2) or ν <= {LOCKING_POISSON}"
            ));
        }
        w
    }
    /// The δ schedule: δ_i = i δ_max / steps, i = 1..steps.
    pub fn deltas(&self) -> Vec<f64> {
        (1..=self.steps).map(|i| self.delta_max * i as f64 / self.steps as f64).collect()
    }
}

/// One load step of a force curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForcePoint {
    /// Interference δ of the rigid flat (m).
    pub delta: f64,
    /// Total normal reaction P (N), ≥ 0 in compression.
    pub force: f64,
    /// Number of surface nodes in contact (None where a solver does not report it).
    pub contact_nodes: Option<usize>,
    /// Contact area (m²) (None where not reported).
    pub contact_area: Option<f64>,
}

/// P(δ) from one solver, with what is needed to normalise it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ForceCurve {
    pub solver: String,
    pub points: Vec<ForcePoint>,
    /// Block edge L (m).
    pub length: f64,
    /// Nominal area A_0 = L² (m²).
    pub nominal_area: f64,
    /// E' = E / (1 - ν²) (Pa).
    pub e_star: f64,
    /// Degrees of freedom of the discretisation.
    pub dofs: usize,
    /// Wall time of the solve (s).
    pub seconds: f64,
    /// Peak resident memory of the solver process (bytes), where measured: an external solver
    /// reports its child process's; the built-in solvers leave it None (the caller measures
    /// its own process, e.g. `roughcontact static`).
    pub peak_memory_bytes: Option<u64>,
}

impl ForceCurve {
    /// (δ*, P*) = (δ / L, P / (A_0 E')) for every point.
    pub fn normalized(&self) -> Vec<(f64, f64)> {
        self.points.iter().map(|p| (p.delta / self.length, p.force / (self.nominal_area * self.e_star))).collect()
    }
}

/// A directory where a solver writes its deck, logs and outputs.
#[derive(Debug)]
pub struct WorkDir {
    path: PathBuf,
    _temp: Option<tempfile::TempDir>,
}

impl WorkDir {
    /// A fresh temporary directory, removed when dropped.
    pub fn temporary() -> Result<WorkDir> {
        let t = tempfile::Builder::new()
            .prefix("roughcontact-")
            .tempdir()
            .map_err(|e| crate::error::Error::io("cannot create temporary work dir", std::env::temp_dir(), e))?;
        Ok(WorkDir { path: t.path().to_path_buf(), _temp: Some(t) })
    }
    /// A user-chosen directory (created), kept after the run.
    pub fn at(path: impl AsRef<Path>) -> Result<WorkDir> {
        let p = path.as_ref().to_path_buf();
        std::fs::create_dir_all(&p).map_err(|e| crate::error::Error::io("cannot create work dir", &p, e))?;
        Ok(WorkDir { path: p, _temp: None })
    }
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Every static contact solver, built-in or external.
pub trait ContactSolver {
    fn name(&self) -> &str;
    fn solve(&self, case: &ContactCase, work: &WorkDir) -> Result<ForceCurve>;
}
