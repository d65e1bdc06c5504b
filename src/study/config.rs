//! The study file (TOML): surfaces, materials, the cases that pair them, static-contact
//! settings, fit settings, dynamics settings and the reduced resolution of `--quick`.
//!
//! Parsing is strict (`deny_unknown_fields`); every error names the key and the line:
//! syntax, unknown keys, missing values and wrong types through the spans of `toml`'s errors,
//! out-of-range values through the span of the offending key (located with `toml::de::DeTable`).
//! See `fixtures/thesis.toml` for a complete example.

use crate::error::{Error, Result};
use crate::fe::{ContactCase, Material, MeshSpec, Mesher, Space};
use crate::fit::{FitOptions, Law, Method, WindowChoice};
use crate::surface::{HeightMap, RidgeIndexing, SurfaceKind, WmParams};
use serde::{Deserialize, Serialize};
use std::path::Path;

fn one() -> usize {
    1
}

/// The whole study file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyConfig {
    pub study: StudySection,
    /// Defaults for every `[[surface]]` (each surface may override them).
    #[serde(default)]
    pub surface_defaults: SurfaceDefaults,
    pub surface: Vec<SurfaceSpec>,
    pub material: Vec<MaterialSpec>,
    pub case: Vec<CaseSpec>,
    #[serde(rename = "static")]
    pub statics: StaticSpec,
    #[serde(default)]
    pub fit: FitSpec,
    pub dynamics: Option<DynamicsSpec>,
    #[serde(default)]
    pub quick: QuickSpec,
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

/// Shared surface parameters (SPEC.md §1 thesis values by default).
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

impl Default for SurfaceDefaults {
    fn default() -> Self {
        SurfaceDefaults { length: 1e-6, cutoff: 1.5e-7, gamma: 1.5, ridges: 1, ridge_start: 1, grid: 50, seed: 1 }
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
}

fn builtin() -> String {
    "builtin".into()
}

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

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FitSpec {
    /// auto, all, steps:FIRST,LAST or delta:LO,HI.
    pub window: String,
    pub tolerance: f64,
    pub smoothing: usize,
    pub law: Law,
    pub method: Method,
    pub segments: usize,
}

impl FitSpec {
    /// The fit options these settings describe.
    pub fn options(&self) -> Result<FitOptions> {
        Ok(FitOptions {
            law: self.law,
            method: self.method,
            window: self.window.parse()?,
            tolerance: self.tolerance,
            smoothing: self.smoothing,
            segments: self.segments,
        })
    }
}

impl Default for FitSpec {
    fn default() -> Self {
        let d = FitOptions::default();
        FitSpec {
            window: "auto".into(),
            tolerance: d.tolerance,
            smoothing: d.smoothing,
            law: d.law,
            method: d.method,
            segments: d.segments,
        }
    }
}

/// Dynamics settings (SPEC.md §3). The thesis does not give ζ: state it here.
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
    /// The relative-displacement form of SPEC.md §3.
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

impl SurfaceSpec {
    /// The surface, with `defaults` for what it leaves out, realisation `r` (seed + r).
    pub fn kind(&self, d: &SurfaceDefaults, r: usize) -> SurfaceKind {
        let length = self.length.unwrap_or(d.length);
        match self.kind {
            SurfaceKindName::Wm => SurfaceKind::Wm(WmParams {
                fractal_dimension: self.dimension.unwrap_or(f64::NAN),
                roughness: self.roughness.unwrap_or(f64::NAN),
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
            SurfaceKindName::Paraboloid => SurfaceKind::Paraboloid { radius: self.radius.unwrap_or(f64::NAN), length },
            SurfaceKindName::Flat => SurfaceKind::Flat { length },
        }
    }

    /// Check the values the kind requires and their ranges; errors name keys under `table[i]`
    /// (`table` alone for i = usize::MAX).
    fn check(
        &self,
        d: &SurfaceDefaults,
        table: &str,
        i: usize,
        err: &dyn Fn(Vec<KeyPart>, &str) -> Error,
    ) -> Result<()> {
        let here = || if i == usize::MAX { key(&[table]) } else { vec![KeyPart::Key(table.into()), KeyPart::Index(i)] };
        let field = |f: &str| {
            let mut p = here();
            p.push(KeyPart::Key(f.into()));
            p
        };
        if self.kind == SurfaceKindName::Wm {
            for (f, v) in [("dimension", self.dimension), ("roughness", self.roughness)] {
                if v.is_none() {
                    return Err(err(here(), &format!("missing value `{f}` (required for kind = \"wm\")")));
                }
            }
        }
        if self.kind == SurfaceKindName::Paraboloid && self.radius.is_none() {
            return Err(err(here(), "missing value `radius` (required for kind = \"paraboloid\")"));
        }
        if self.ridge_start.is_some_and(|r| r > 1) {
            return Err(err(field("ridge_start"), "must be 0 or 1"));
        }
        let grid = self.grid.unwrap_or(d.grid);
        if grid < 2 {
            return Err(err(field("grid"), &format!("{grid}: need >= 2 points per side")));
        }
        self.kind(d, 0).validate().map_err(|e| relay(e, &field, err))
    }
}

impl MaterialSpec {
    pub fn material(&self) -> Material {
        match self.kind {
            MaterialKindName::Elastic => Material::Elastic { young: self.young, poisson: self.poisson },
            MaterialKindName::Bilinear => Material::Bilinear {
                young: self.young,
                poisson: self.poisson,
                yield_strength: self.yield_strength.unwrap_or(f64::NAN),
                tangent_modulus: self.tangent_modulus.unwrap_or(f64::NAN),
            },
        }
    }

    fn check(&self, here: Vec<KeyPart>, err: &dyn Fn(Vec<KeyPart>, &str) -> Error) -> Result<()> {
        let field = |f: &str| {
            let mut p = here.clone();
            p.push(KeyPart::Key(f.into()));
            p
        };
        if self.kind == MaterialKindName::Bilinear {
            for (f, v) in [("yield_strength", self.yield_strength), ("tangent_modulus", self.tangent_modulus)] {
                if v.is_none() {
                    return Err(err(here.clone(), &format!("missing value `{f}` (required for kind = \"bilinear\")")));
                }
            }
        }
        self.material().validate().map_err(|e| relay(e, &field, err))
    }
}

impl StaticSpec {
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

    fn check(&self, err: &dyn Fn(Vec<KeyPart>, &str) -> Error) -> Result<()> {
        if self.steps < 3 {
            return Err(err(key(&["static", "steps"]), &format!("{}: need >= 3 steps for a fit", self.steps)));
        }
        if !(self.delta_max.is_finite() && self.delta_max > 0.0) {
            return Err(err(key(&["static", "delta_max"]), &format!("{}: must be > 0 (m)", self.delta_max)));
        }
        let m = &self.mesh;
        for (f, ok, v) in [
            ("refinement", m.refinement >= 1, m.refinement.to_string()),
            ("layers", m.layers >= 1, m.layers.to_string()),
            ("grading", m.grading >= 1.0, m.grading.to_string()),
            ("order", m.order == 1 || m.order == 2, m.order.to_string()),
        ] {
            if !ok {
                return Err(err(
                    key(&["static", "mesh", f]),
                    &format!("{v}: out of range (refinement, layers >= 1; grading >= 1; order 1 or 2)"),
                ));
            }
        }
        Ok(())
    }
}

/// A library validation error names the field; map it to the file's key.
fn relay(e: Error, field: &dyn Fn(&str) -> Vec<KeyPart>, err: &dyn Fn(Vec<KeyPart>, &str) -> Error) -> Error {
    match e {
        Error::InvalidParameter { name, value, reason } => {
            let f = match name.as_str() {
                "yield" => "yield_strength",
                "tangent" => "tangent_modulus",
                n => n,
            };
            err(field(f), &format!("{value}: {reason}"))
        }
        e => e,
    }
}

/// Deserialise a TOML file strictly; errors carry the line and, where the line has one, the key.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, file: &Path) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let line = e.span().map_or(1, |s| line_of(text, s.start));
        let src = text.lines().nth(line - 1).unwrap_or("");
        let key = src.split_once('=').map(|(k, _)| k.trim()).filter(|k| !k.is_empty() && !k.starts_with('['));
        let message = match key {
            Some(k) if !e.message().contains(&format!("`{k}`")) => format!("key `{k}`: {}", e.message()),
            _ => e.message().to_string(),
        };
        Error::Parse { path: file.to_path_buf(), line, message }
    })
}

/// One contact case for `roughcontact compare`: a `[surface]`, a `[material]` and `[static]`
/// with the keys of a study file's `[[surface]]`, `[[material]]` and `[static]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    #[serde(default)]
    pub surface_defaults: SurfaceDefaults,
    pub surface: SurfaceSpec,
    pub material: MaterialSpec,
    #[serde(rename = "static")]
    pub statics: StaticSpec,
    #[serde(default)]
    pub fit: FitSpec,
}

impl CaseFile {
    pub fn read(path: &Path) -> Result<CaseFile> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read case file", path, e))?;
        let c: CaseFile = parse_toml(&text, path)?;
        let err = |p: Vec<KeyPart>, msg: &str| config_error(path, &text, &p, msg);
        c.surface.check(&c.surface_defaults, "surface", usize::MAX, &err)?;
        c.material.check(key(&["material"]), &err)?;
        c.statics.check(&err)?;
        Ok(c)
    }

    /// The contact case.
    pub fn contact_case(&self) -> Result<ContactCase> {
        let grid = self.surface.grid.unwrap_or(self.surface_defaults.grid);
        let map = HeightMap::generate(&self.surface.kind(&self.surface_defaults, 0), grid)?;
        Ok(self.statics.case(map, self.material.material(), None))
    }
}

/// A path to a key in the study file, e.g. `surface[2].dimension`.
#[derive(Debug, Clone, PartialEq)]
pub enum KeyPart {
    Key(String),
    Index(usize),
}

fn path_string(path: &[KeyPart]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            KeyPart::Key(k) if s.is_empty() => s.push_str(k),
            KeyPart::Key(k) => s.push_str(&format!(".{k}")),
            KeyPart::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn key(parts: &[&str]) -> Vec<KeyPart> {
    parts.iter().map(|p| KeyPart::Key(p.to_string())).collect()
}

fn at(table: &str, i: usize, field: &str) -> Vec<KeyPart> {
    vec![KeyPart::Key(table.into()), KeyPart::Index(i), KeyPart::Key(field.into())]
}

/// 1-based line of byte offset `pos` in `text`.
fn line_of(text: &str, pos: usize) -> usize {
    text[..pos.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

/// Line of the key at `path` (or of the deepest enclosing table that exists).
fn locate(text: &str, path: &[KeyPart]) -> usize {
    let Ok(root) = toml::de::DeTable::parse(text) else { return 1 };
    let mut line = 1;
    let mut table = root.get_ref();
    let mut array: Option<&toml::de::DeArray> = None;
    for part in path {
        let next = match (part, array) {
            (KeyPart::Key(k), None) => {
                table.iter().find(|(key, _)| key.get_ref().as_ref() == k.as_str()).map(|(key, v)| {
                    line = line_of(text, key.span().start);
                    v
                })
            }
            (KeyPart::Index(i), Some(a)) => a.get(*i).inspect(|v| line = line_of(text, v.span().start)),
            _ => None,
        };
        let Some(v) = next else { break };
        array = None;
        match v.get_ref() {
            toml::de::DeValue::Table(t) => table = t,
            toml::de::DeValue::Array(a) => array = Some(a),
            _ => {}
        }
    }
    line
}

/// An error in the study file at `path`, located to its line.
fn config_error(file: &Path, text: &str, path: &[KeyPart], message: &str) -> Error {
    Error::Parse {
        path: file.to_path_buf(),
        line: locate(text, path),
        message: format!("key `{}`: {message}", path_string(path)),
    }
}

impl StudyConfig {
    /// Read and validate a study file.
    pub fn read(path: &Path) -> Result<StudyConfig> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read study file", path, e))?;
        StudyConfig::parse(&text, path)
    }

    /// Parse and validate `text` (`file` names it in errors).
    pub fn parse(text: &str, file: &Path) -> Result<StudyConfig> {
        let cfg: StudyConfig = parse_toml(text, file)?;
        cfg.validate(text, file)?;
        Ok(cfg)
    }

    fn validate(&self, text: &str, file: &Path) -> Result<()> {
        let err = |path: Vec<KeyPart>, msg: &str| config_error(file, text, &path, msg);
        if self.study.seeds < 1 {
            return Err(err(key(&["study", "seeds"]), "must be >= 1"));
        }
        let mut names = std::collections::HashSet::new();
        for (i, s) in self.surface.iter().enumerate() {
            if !names.insert(&s.name) {
                return Err(err(at("surface", i, "name"), &format!("duplicate surface name '{}'", s.name)));
            }
            if s.name.is_empty() {
                return Err(err(vec![KeyPart::Key("surface".into()), KeyPart::Index(i)], "missing value `name`"));
            }
            s.check(&self.surface_defaults, "surface", i, &err)?;
        }
        let mut mnames = std::collections::HashSet::new();
        for (i, m) in self.material.iter().enumerate() {
            if !mnames.insert(&m.name) {
                return Err(err(at("material", i, "name"), &format!("duplicate material name '{}'", m.name)));
            }
            if m.name.is_empty() {
                return Err(err(vec![KeyPart::Key("material".into()), KeyPart::Index(i)], "missing value `name`"));
            }
            m.check(vec![KeyPart::Key("material".into()), KeyPart::Index(i)], &err)?;
        }
        let mut cnames = std::collections::HashSet::new();
        for (i, c) in self.case.iter().enumerate() {
            if !cnames.insert(&c.name) {
                return Err(err(at("case", i, "name"), &format!("duplicate case name '{}'", c.name)));
            }
            if !c.name.chars().all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch)) {
                return Err(err(
                    at("case", i, "name"),
                    &format!("'{}': use letters, digits, '-', '_', '.' only (it names files)", c.name),
                ));
            }
            if !self.surface.iter().any(|s| s.name == c.surface) {
                return Err(err(at("case", i, "surface"), &format!("no [[surface]] named '{}'", c.surface)));
            }
            if !self.material.iter().any(|m| m.name == c.material) {
                return Err(err(at("case", i, "material"), &format!("no [[material]] named '{}'", c.material)));
            }
        }
        self.statics.check(&err)?;
        if let Err(e) = self.fit.window.parse::<WindowChoice>() {
            return Err(err(key(&["fit", "window"]), &e.to_string()));
        }
        if !(self.fit.tolerance > 0.0) {
            return Err(err(key(&["fit", "tolerance"]), &format!("{}: must be > 0", self.fit.tolerance)));
        }
        if self.fit.smoothing < 1 || self.fit.segments < 2 {
            return Err(err(
                key(&["fit", if self.fit.smoothing < 1 { "smoothing" } else { "segments" }]),
                "smoothing >= 1, segments >= 2",
            ));
        }
        if let Some(c) = self.quick.dynamics_cases.iter().flatten().find(|c| !self.case.iter().any(|k| &k.name == *c)) {
            return Err(err(key(&["quick", "dynamics_cases"]), &format!("no [[case]] named '{c}'")));
        }
        if let Some(d) = &self.dynamics {
            if !(d.damping_ratio >= 0.0 && d.damping_ratio.is_finite()) {
                return Err(err(key(&["dynamics", "damping_ratio"]), &format!("{}: must be >= 0", d.damping_ratio)));
            }
            if d.u0_points < 3 {
                return Err(err(key(&["dynamics", "u0_points"]), "must be >= 3"));
            }
            let omega_ok = |o: [f64; 2]| o[0] > 0.0 && o[1] > o[0];
            if let Some(m1) = &d.model1 {
                if !omega_ok(m1.omega) {
                    return Err(err(key(&["dynamics", "model1", "omega"]), "need 0 < omega[0] < omega[1]"));
                }
                if let Some(f) = m1.forcing.iter().find(|f| !(**f > 0.0)) {
                    return Err(err(key(&["dynamics", "model1", "forcing"]), &format!("{f}: F̂ must be > 0")));
                }
            }
            if let Some(m2) = &d.model2 {
                if !omega_ok(m2.omega) {
                    return Err(err(key(&["dynamics", "model2", "omega"]), "need 0 < omega[0] < omega[1]"));
                }
                for (i, r) in m2.run.iter().enumerate() {
                    let p = |f: &str| {
                        vec![
                            KeyPart::Key("dynamics".into()),
                            KeyPart::Key("model2".into()),
                            KeyPart::Key("run".into()),
                            KeyPart::Index(i),
                            KeyPart::Key(f.into()),
                        ]
                    };
                    if !(r.z > 0.0) {
                        return Err(err(p("z"), &format!("{}: Z must be > 0", r.z)));
                    }
                    if let Some(c) = r.cases.iter().find(|c| !self.case.iter().any(|k| &k.name == *c)) {
                        return Err(err(p("cases"), &format!("no [[case]] named '{c}'")));
                    }
                }
            }
        }
        Ok(())
    }

    /// Number of phase realisations (the file's `study.seeds` unless overridden).
    pub fn seeds(&self, overridden: Option<usize>) -> usize {
        overridden.unwrap_or(self.study.seeds).max(1)
    }

    /// The surface of `[[surface]]` number `i`, realisation `r` (seed + r).
    pub fn surface_kind(&self, i: usize, r: usize) -> SurfaceKind {
        self.surface[i].kind(&self.surface_defaults, r)
    }

    /// Grid points per side of surface `i` (reduced under `quick`).
    pub fn grid(&self, i: usize, quick: bool) -> usize {
        let g = self.surface[i].grid.unwrap_or(self.surface_defaults.grid);
        if quick {
            g.min(self.quick.grid)
        } else {
            g
        }
    }

    pub fn material_of(&self, i: usize) -> Material {
        self.material[i].material()
    }

    pub fn surface_index(&self, name: &str) -> usize {
        self.surface.iter().position(|s| s.name == name).expect("validated")
    }

    pub fn material_index(&self, name: &str) -> usize {
        self.material.iter().position(|m| m.name == name).expect("validated")
    }

    /// The contact case of `[[case]]` number `c` on a given surface height map.
    pub fn contact_case(&self, c: usize, surface: HeightMap, quick: bool) -> ContactCase {
        let material = self.material_of(self.material_index(&self.case[c].material));
        self.statics.case(surface, material, quick.then_some(&self.quick))
    }

    pub fn fit_options(&self) -> FitOptions {
        self.fit.options().expect("validated")
    }
}
