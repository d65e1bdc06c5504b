//! The study file (TOML): surfaces, materials, the cases that pair them, static-contact
//! settings, fit settings, dynamics settings and the reduced resolution of `--quick`.
//!
//! Parsing is strict (`deny_unknown_fields`); every error names the key and the line:
//! syntax, unknown keys, missing values and wrong types through the spans of `toml`'s errors,
//! out-of-range values through the span of the offending key ([`locate`]). The sections are
//! in [`schema`], the checks in [`validate`](mod@validate). See `fixtures/thesis.toml` for a
//! complete example.

pub mod locate;
pub mod measured;
pub mod schema;
pub mod validate;
mod validate_more;

pub use locate::{parse_toml, KeyPart};
pub use schema::*;

use crate::error::{Error, Result};
use crate::fe::{ContactCase, Material};
use crate::fit::FitOptions;
use crate::surface::{HeightMap, SurfaceKind};
use locate::{item, key, Locator};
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
    /// The (Ω, F̂) maps of the cases (`[map]`, see [`crate::study::map`]).
    pub map: Option<crate::study::map::MapSpec>,
    /// A series in the work of adhesion (`[adhesion]`, see [`crate::study::adhesion`]).
    pub adhesion: Option<crate::study::adhesion::AdhesionSpec>,
}

impl StudyConfig {
    /// Read and validate a study file.
    pub fn read(path: &Path) -> Result<StudyConfig> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read study file", path, e))?;
        StudyConfig::parse(&text, path)
    }

    /// Parse and validate `text` (`file` names it in errors, and measured surfaces' files are
    /// relative to its directory; they are read here).
    pub fn parse(text: &str, file: &Path) -> Result<StudyConfig> {
        let mut cfg: StudyConfig = parse_toml(text, file)?;
        cfg.statics.given_mesh_keys = StaticSpec::mesh_keys_in(text);
        cfg.statics.check_mesh_keys(&[cfg.statics.solver.as_str()])?;
        let loc = Locator { file, text };
        for (i, s) in cfg.surface.iter_mut().enumerate() {
            measured::load(s, &item("surface", i), &loc)?;
        }
        validate::study(&cfg, &loc)?;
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

    /// Points per side of measured surface `i`'s height map for `solver`: its `grid` when
    /// given; else a solver without a mesh (the BEM, Tamaas, Winkler) takes the file's own grid (None: native when
    /// square with square pixels, else square cells of the finer pixel size) and the others
    /// [`StudyConfig::grid`] (the native grid when square, else the defaults' grid; `--quick`
    /// reduces it).
    pub fn measured_target(&self, i: usize, quick: bool, solver: &str) -> Option<usize> {
        if self.surface[i].grid.is_none() && half_space_solver(solver) {
            None
        } else {
            Some(self.grid(i, quick))
        }
    }

    /// Grid points per side of surface `i` as `solver` gets it.
    pub fn grid_for(&self, i: usize, quick: bool, solver: &str) -> usize {
        match &self.surface[i].measured {
            Some(m) => m.points(self.measured_target(i, quick, solver)),
            None => self.grid(i, quick),
        }
    }

    /// The height map of measured surface `i` for `solver` and the note saying what was done
    /// to the file; None for a generated surface.
    pub fn measured_map(&self, i: usize, quick: bool, solver: &str) -> Option<Result<(HeightMap, String)>> {
        let m = self.surface[i].measured.as_ref()?;
        Some(m.height_map(self.measured_target(i, quick, solver)))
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

/// Whether `solver` has no mesh (a half-space solver: bem, bem-free, tamaas, winkler), so that
/// it takes a measured surface on its own grid.
pub fn half_space_solver(solver: &str) -> bool {
    matches!(crate::solvers::model(solver), crate::solvers::Model::HalfSpace { .. })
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
    /// Read and validate a case file (a measured surface's file is relative to its directory).
    pub fn read(path: &Path) -> Result<CaseFile> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read case file", path, e))?;
        let mut c: CaseFile = parse_toml(&text, path)?;
        c.statics.given_mesh_keys = StaticSpec::mesh_keys_in(&text);
        let loc = Locator { file: path, text: &text };
        measured::load(&mut c.surface, &key(&["surface"]), &loc)?;
        validate::surface(&c.surface, &c.surface_defaults, &key(&["surface"]), &loc)?;
        validate::material(&c.material, &key(&["material"]), &loc)?;
        validate::statics(&c.statics, &loc)?;
        validate::fit(&c.fit, &loc)?;
        Ok(c)
    }

    /// The contact case.
    pub fn contact_case(&self) -> Result<ContactCase> {
        Ok(self.contact_case_noted()?.0)
    }

    /// For a measured surface, the note saying what was done to its file.
    pub fn surface_note(&self) -> Result<Option<String>> {
        match &self.surface.measured {
            Some(m) => Ok(Some(m.height_map(Some(self.surface.grid(&self.surface_defaults)))?.1)),
            None => Ok(None),
        }
    }

    /// The contact case and, for a measured surface, the note saying what was done to its
    /// file. Every solver gets this one surface (so that their curves compare): a measured
    /// file on its native grid when square with square pixels, else resampled to `grid`.
    pub fn contact_case_noted(&self) -> Result<(ContactCase, Option<String>)> {
        let grid = self.surface.grid(&self.surface_defaults);
        let (map, note) = match &self.surface.measured {
            Some(m) => {
                let (map, note) = m.height_map(Some(grid))?;
                (map, Some(note))
            }
            None => (HeightMap::generate(&self.surface.kind(&self.surface_defaults, 0)?, grid)?, None),
        };
        Ok((self.statics.case(map, self.surface_material()?, None), note))
    }

    fn surface_material(&self) -> Result<Material> {
        self.material.material()
    }
}
