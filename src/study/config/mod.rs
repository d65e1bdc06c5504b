//! The study file (TOML): surfaces, materials, the cases that pair them, static-contact
//! settings, fit settings, dynamics settings and the reduced resolution of `--quick`.
//!
//! Parsing is strict (`deny_unknown_fields`); every error names the key and the line:
//! syntax, unknown keys, missing values and wrong types through the spans of `toml`'s errors,
//! out-of-range values through the span of the offending key ([`locate`]). The sections are
//! in [`schema`], the checks in [`validate`](mod@validate). See `fixtures/thesis.toml` for a
//! complete example.

pub mod locate;
pub mod schema;
pub mod validate;

pub use locate::{parse_toml, KeyPart};
pub use schema::*;

use crate::error::{Error, Result};
use crate::fe::{ContactCase, Material};
use crate::fit::FitOptions;
use crate::surface::{HeightMap, SurfaceKind};
use locate::{key, Locator};
use serde::{Deserialize, Serialize};
use std::path::Path;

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
    pub fit: FitOptions,
    pub dynamics: Option<DynamicsSpec>,
    #[serde(default)]
    pub quick: QuickSpec,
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
        validate::study(&cfg, &Locator { file, text })?;
        Ok(cfg)
    }

    /// Number of phase realisations (the file's `study.seeds` unless overridden).
    pub fn seeds(&self, overridden: Option<usize>) -> usize {
        overridden.unwrap_or(self.study.seeds).max(1)
    }

    /// The surface of `[[surface]]` number `i`, realisation `r` (seed + r).
    pub fn surface_kind(&self, i: usize, r: usize) -> Result<SurfaceKind> {
        self.surface[i].kind(&self.surface_defaults, r)
    }

    /// Grid points per side of surface `i` (reduced under `quick`).
    pub fn grid(&self, i: usize, quick: bool) -> usize {
        let g = self.surface[i].grid(&self.surface_defaults);
        if quick {
            g.min(self.quick.grid)
        } else {
            g
        }
    }

    pub fn material_of(&self, i: usize) -> Result<Material> {
        self.material[i].material()
    }

    /// Index of the `[[surface]]` called `name`.
    pub fn surface_index(&self, name: &str) -> Result<usize> {
        let found = self.surface.iter().position(|s| s.name == name);
        found.ok_or_else(|| Error::NotFound { what: "[[surface]]", name: name.into() })
    }

    /// Index of the `[[material]]` called `name`.
    pub fn material_index(&self, name: &str) -> Result<usize> {
        let found = self.material.iter().position(|m| m.name == name);
        found.ok_or_else(|| Error::NotFound { what: "[[material]]", name: name.into() })
    }

    /// The contact case of `[[case]]` number `c` on a given surface height map.
    pub fn contact_case(&self, c: usize, surface: HeightMap, quick: bool) -> Result<ContactCase> {
        let material = self.material_of(self.material_index(&self.case[c].material)?)?;
        Ok(self.statics.case(surface, material, quick.then_some(&self.quick)))
    }

    pub fn fit_options(&self) -> FitOptions {
        self.fit
    }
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
    pub fit: FitOptions,
}

impl CaseFile {
    pub fn read(path: &Path) -> Result<CaseFile> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read case file", path, e))?;
        let c: CaseFile = parse_toml(&text, path)?;
        let loc = Locator { file: path, text: &text };
        validate::surface(&c.surface, &c.surface_defaults, &key(&["surface"]), &loc)?;
        validate::material(&c.material, &key(&["material"]), &loc)?;
        validate::statics(&c.statics, &loc)?;
        validate::fit(&c.fit, &loc)?;
        Ok(c)
    }

    /// The contact case.
    pub fn contact_case(&self) -> Result<ContactCase> {
        let kind = self.surface.kind(&self.surface_defaults, 0)?;
        let map = HeightMap::generate(&kind, self.surface.grid(&self.surface_defaults))?;
        Ok(self.statics.case(map, self.surface_material()?, None))
    }

    fn surface_material(&self) -> Result<Material> {
        self.material.material()
    }
}
