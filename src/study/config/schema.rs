//! The sections of a study file as serde types. The `[fit]` table is the library's
//! [`crate::fit::FitOptions`] itself; surfaces, materials and the mesh keep the file's flatter
//! keys (`dimension`, `ridge_start`, `kind = "bilinear"` with optional keys, defaults shared
//! through `[surface_defaults]`) and convert to the library types, naming a missing value.

use crate::error::{Error, Result};
use crate::fe::{ContactCase, Material, MeshSpec, Mesher, Space};
use crate::surface::{HeightMap, RidgeIndexing, SurfaceKind, WmParams};
use crate::topography::prepare::Measured;
use serde::{Deserialize, Serialize};

fn one() -> usize {
    1
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Random phase sets per surface (seed, seed+1, ...), ≥ 1; `--seeds` overrides.
    #[serde(default = "one")]
    pub seeds: usize,
}

/// Shared surface parameters; by default those of [`WmParams::default`] (the thesis values)
/// on a 50 × 50 grid.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceDefaults {
    /// L (m).
    pub length: f64,
    /// L_s (m).
    pub cutoff: f64,
    pub gamma: f64,
    /// M.
    pub ridges: usize,
    /// 1: m = 1..M; 0: the thesis's printed m = 0..M.
    pub ridge_start: u8,
    /// Grid points per side.
    pub grid: usize,
    /// Seed of the random phases (first realisation).
    pub seed: u64,
}

/// Grid points per side of a surface when neither the surface nor the defaults say.
pub const DEFAULT_GRID: usize = 50;

impl Default for SurfaceDefaults {
    fn default() -> Self {
        let w = WmParams::default();
        SurfaceDefaults {
            length: w.length,
            cutoff: w.cutoff,
            gamma: w.gamma,
            ridges: w.ridges,
            ridge_start: ridge_start(w.indexing),
            grid: DEFAULT_GRID,
            seed: w.seed,
        }
    }
}

/// The file's `ridge_start` (0 or 1) of an indexing.
pub fn ridge_start(indexing: RidgeIndexing) -> u8 {
    match indexing {
        RidgeIndexing::FromZero => 0,
        RidgeIndexing::FromOne => 1,
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SurfaceKindName {
    #[default]
    Wm,
    Paraboloid,
    Flat,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub kind: SurfaceKindName,
    /// D (wm).
    pub dimension: Option<f64>,
    /// G (m) (wm).
    pub roughness: Option<f64>,
    /// Apex radius R (m) (paraboloid).
    pub radius: Option<f64>,
    pub length: Option<f64>,
    pub cutoff: Option<f64>,
    pub gamma: Option<f64>,
    pub ridges: Option<usize>,
    pub ridge_start: Option<u8>,
    pub grid: Option<usize>,
    pub seed: Option<u64>,
    /// A measured topography (X3P, GSF, height matrix, x y z table), relative to the study
    /// file's directory, instead of generated parameters; the keys below are those of
    /// `--surface FILE` (`--surface-format`, ...) without the prefix.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// x3p, gsf, matrix, xyz (default: from the file's first bytes and extension).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    /// Pixel size (m) where the file does not give it: S, or [DX, DY].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pixel_size: Option<PixelSize>,
    /// Unit of the file's numbers where it does not give it (m, mm, µm or um, nm, Å, pm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Missing points: refuse, mean, neighbours (default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub missing: Option<String>,
    /// Detrending before solving: none (default: the surface given is solved), mean, plane
    /// (removes the tilt).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub detrend: Option<String>,
    /// Periodicity of the file's surface: auto (default: the file's grid tag, else periodic
    /// only when its last row and column repeat the first), yes, no.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub periodic: Option<String>,
    /// The file read and prepared when the study file was (see [`super::measured`]).
    #[serde(skip)]
    pub measured: Option<std::sync::Arc<Measured>>,
}

/// `pixel_size` of a measured surface: one size for square pixels, or [dx, dy] (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PixelSize {
    Square(f64),
    Rect([f64; 2]),
}

/// The value a kind requires, or [`Error::MissingValue`].
fn required(v: Option<f64>, name: &str, kind: &str) -> Result<f64> {
    v.ok_or_else(|| Error::MissingValue { name: name.into(), reason: format!("required for kind = \"{kind}\"") })
}

impl SurfaceSpec {
    /// The surface, with `d` for what it leaves out, realisation `r` (seed + r). A measured
    /// surface has none: an error on `file`.
    pub fn kind(&self, d: &SurfaceDefaults, r: usize) -> Result<SurfaceKind> {
        if let Some(f) = &self.file {
            return Err(Error::param("file", f, "a measured surface is read from its file, not generated"));
        }
        let length = self.length.unwrap_or(d.length);
        Ok(match self.kind {
            SurfaceKindName::Wm => SurfaceKind::Wm(WmParams {
                fractal_dimension: required(self.dimension, "dimension", "wm")?,
                roughness: required(self.roughness, "roughness", "wm")?,
                length,
                cutoff: self.cutoff.unwrap_or(d.cutoff),
                gamma: self.gamma.unwrap_or(d.gamma),
                ridges: self.ridges.unwrap_or(d.ridges),
                indexing: if self.ridge_start.unwrap_or(d.ridge_start) == 0 {
                    RidgeIndexing::FromZero
                } else {
                    RidgeIndexing::FromOne
                },
                seed: self.seed.unwrap_or(d.seed) + r as u64,
            }),
            SurfaceKindName::Paraboloid => {
                SurfaceKind::Paraboloid { radius: required(self.radius, "radius", "paraboloid")?, length }
            }
            SurfaceKindName::Flat => SurfaceKind::Flat { length },
        })
    }

    /// Grid points per side (the surface's, else a measured file's own when it is a square grid
    /// of square pixels, else the defaults').
    pub fn grid(&self, d: &SurfaceDefaults) -> usize {
        match (self.grid, &self.measured) {
            (Some(g), _) => g,
            (None, Some(m)) if m.native_square() => m.topography.nx,
            _ => d.grid,
        }
    }

    /// The file's key for a field of the library's surface types.
    pub fn file_key(field: &str) -> String {
        match field {
            "fractal_dimension" => "dimension".into(),
            "indexing" => "ridge_start".into(),
            f => f.into(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MaterialKindName {
    Elastic,
    Bilinear,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    #[serde(default)]
    pub name: String,
    pub kind: MaterialKindName,
    /// E (Pa).
    pub young: f64,
    /// ν.
    pub poisson: f64,
    /// Y (Pa) (bilinear).
    pub yield_strength: Option<f64>,
    /// E_t (Pa) (bilinear).
    pub tangent_modulus: Option<f64>,
}

impl MaterialSpec {
    /// The material (the keys are the library's field names).
    pub fn material(&self) -> Result<Material> {
        Ok(match self.kind {
            MaterialKindName::Elastic => Material::Elastic { young: self.young, poisson: self.poisson },
            MaterialKindName::Bilinear => Material::Bilinear {
                young: self.young,
                poisson: self.poisson,
                yield_strength: required(self.yield_strength, "yield_strength", "bilinear")?,
                tangent_modulus: required(self.tangent_modulus, "tangent_modulus", "bilinear")?,
            },
        })
    }
}

/// One static contact case: a surface on a material, with the thesis's values where it gives them.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    pub name: String,
    pub surface: String,
    pub material: String,
    /// Thesis table(s) this case belongs to, e.g. ["2.1", "3.1"].
    #[serde(default)]
    pub tables: Vec<String>,
    pub thesis_k: Option<f64>,
    pub thesis_n: Option<f64>,
    pub thesis_u_max: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpaceName {
    #[serde(rename = "2d")]
    TwoD,
    #[serde(rename = "3d")]
    ThreeD,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticSpec {
    /// Solver name: builtin, fenicsx, freefem, calculix (or winkler, the elastic-foundation estimate).
    #[serde(default = "builtin")]
    pub solver: String,
    pub space: SpaceName,
    /// Displacement steps.
    pub steps: usize,
    /// Final interference δ_max (m).
    pub delta_max: f64,
    #[serde(default)]
    pub mesh: MeshSection,
    /// The `[static.mesh]` keys the file gives (not defaulted), filled when the file is read:
    /// [`StaticSpec::check_mesh_keys`] refuses them for solvers without a mesh.
    #[serde(skip)]
    pub given_mesh_keys: Vec<String>,
}

fn builtin() -> String {
    "builtin".into()
}

/// `[static.mesh]`: the keys of [`MeshSpec`], each optional (defaults: [`MeshSpec::default`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshSection {
    pub mesher: Mesher,
    pub refinement: usize,
    pub layers: usize,
    pub grading: f64,
    pub order: usize,
}

impl Default for MeshSection {
    fn default() -> Self {
        let m = MeshSpec::default();
        MeshSection { mesher: m.mesher, refinement: m.refinement, layers: m.layers, grading: m.grading, order: m.order }
    }
}

impl StaticSpec {
    /// The `[static.mesh]` keys given in the TOML `text` of a study or case file.
    pub fn mesh_keys_in(text: &str) -> Vec<String> {
        let table: toml::Table = text.parse().unwrap_or_default();
        table
            .get("static")
            .and_then(|s| s.get("mesh"))
            .and_then(|m| m.as_table())
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default()
    }

    /// Ok when every given `[static.mesh]` key is used by at least one of `solvers`
    /// ([`crate::solvers::options`]); otherwise [`Error::UnusedOption`] naming the key.
    pub fn check_mesh_keys(&self, solvers: &[&str]) -> Result<()> {
        for key in &self.given_mesh_keys {
            if let Some(o) = crate::solvers::options::option_by_key(key) {
                if !solvers.iter().any(|s| o.solvers.contains(s)) {
                    return Err(Error::UnusedOption {
                        option: format!("[static.mesh] {key}"),
                        solver: solvers.join(" or "),
                        used_by: o.solvers.join(", "),
                    });
                }
            }
        }
        Ok(())
    }

    /// The contact case on `surface` with `material`, reduced by `quick` when given.
    pub fn case(&self, surface: HeightMap, material: Material, quick: Option<&QuickSpec>) -> ContactCase {
        let m = &self.mesh;
        ContactCase {
            surface,
            space: if self.space == SpaceName::TwoD { Space::TwoD } else { Space::ThreeD },
            mesh: MeshSpec {
                mesher: m.mesher,
                refinement: m.refinement,
                layers: quick.map_or(m.layers, |q| m.layers.min(q.layers)),
                grading: m.grading,
                order: m.order,
            },
            material,
            delta_max: self.delta_max,
            steps: quick.map_or(self.steps, |q| self.steps.min(q.steps)),
        }
    }
}

/// Dynamics settings (the oscillator of docs/theory.md). The thesis does not give ζ: state it here.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsSpec {
    /// ζ = c / (2 m ω_s), ≥ 0.
    pub damping_ratio: f64,
    /// Points of the Ω₀(u₀) curves between u_min and u_max.
    #[serde(default = "u0_points")]
    pub u0_points: usize,
    pub model1: Option<Model1Spec>,
    pub model2: Option<Model2Spec>,
    pub phase: Option<PhaseSpec>,
}

fn u0_points() -> usize {
    41
}

/// Model I, force excitation: FRCs for every case's fitted n at each F̂.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model1Spec {
    /// F̂ = F / W values.
    pub forcing: Vec<f64>,
    /// [Ω_min, Ω_max].
    pub omega: [f64; 2],
    pub points: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BaseForm {
    /// The thesis's eq. 4.7 (cos^n read as sign(cos)|cos|^n).
    Thesis,
    /// The relative-displacement form (docs/theory.md, Model II).
    Consistent,
}

/// Model II, base excitation: one run per Z with the cases it applies to.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model2Spec {
    pub form: BaseForm,
    pub omega: [f64; 2],
    pub points: usize,
    pub run: Vec<Model2Run>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model2Run {
    /// Z = Y / z_s.
    pub z: f64,
    /// Case names (their fitted n are used) ...
    #[serde(default)]
    pub cases: Vec<String>,
    /// ... and/or explicit exponents.
    #[serde(default)]
    pub exponents: Vec<f64>,
}

/// Phase portraits of free vibration.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    pub exponents: Vec<f64>,
    pub u0: Vec<f64>,
}

/// What `--quick` reduces.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QuickSpec {
    pub grid: usize,
    pub steps: usize,
    pub layers: usize,
    pub u0_points: usize,
    pub omega_points: usize,
    /// FRCs under `--quick` only for these cases (all when absent).
    pub dynamics_cases: Option<Vec<String>>,
    /// Model I: only the first this many F̂ levels.
    pub forcing_levels: usize,
    /// Model II: only the first this many runs.
    pub model2_runs: usize,
}

impl Default for QuickSpec {
    fn default() -> Self {
        QuickSpec {
            grid: 12,
            steps: 12,
            layers: 4,
            u0_points: 11,
            omega_points: 30,
            dynamics_cases: None,
            forcing_levels: 1,
            model2_runs: 1,
        }
    }
}

impl QuickSpec {
    /// Whether case `name`'s FRCs run under `--quick`.
    pub fn runs_dynamics(&self, name: &str) -> bool {
        self.dynamics_cases.as_ref().is_none_or(|c| c.iter().any(|x| x == name))
    }
}
