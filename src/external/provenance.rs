//! Provenance of a result: the roughcontact version (and git commit when built from a
//! checkout), each external program's version as the program reports it, the hash of the
//! mesh file and of the case, and the date. Kept apart from the result numbers (its own JSON
//! field or `provenance.json`). Asking a program for its version starts a process; nothing
//! here is numerical.

use crate::error::Result;
use crate::fe::case::ContactCase;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};

/// The file name of a provenance record in an output directory.
pub const FILE: &str = "provenance.json";

/// Where a result came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    pub roughcontact_version: String,
    /// `git rev-parse HEAD` at build time, when built from a checkout.
    pub git_commit: Option<String>,
    /// Program name → version line as the program reports it (only the programs used).
    pub programs: BTreeMap<String, String>,
    /// Per solver: FNV-1a 64 of the mesh file it solved on (hex), when it took a mesh.
    pub mesh_hashes: BTreeMap<String, String>,
    /// FNV-1a 64 (hex) of the case (surface, space, mesh spec, material, δ schedule).
    pub case_hash: String,
    /// UTC, ISO 8601.
    pub date: String,
}

impl Provenance {
    /// The record for `case`, with the versions of the programs behind `solvers` (names as in
    /// the registry: builtin, fenicsx, freefem, calculix, tamaas, ...).
    pub fn new(case: &ContactCase, solvers: &[&str]) -> Provenance {
        let mut programs = BTreeMap::new();
        for s in solvers {
            for (name, version) in program_versions(s) {
                programs.insert(name, version);
            }
        }
        Provenance {
            roughcontact_version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: option_env!("ROUGHCONTACT_GIT_COMMIT").filter(|s| !s.is_empty()).map(str::to_string),
            programs,
            mesh_hashes: BTreeMap::new(),
            case_hash: case_hash(case),
            date: utc_now(),
        }
    }

    /// Record Tamaas's version as the interpreter `python` reports it (when the solver was
    /// given an interpreter that the default search would not find).
    pub fn add_tamaas(&mut self, python: &Path) {
        if let Some((k, v)) = module_version(&python.to_string_lossy(), "tamaas") {
            self.programs.insert(k, v);
        }
    }

    /// Record the hash of the mesh file `path` under `key` (nothing if it is missing).
    pub fn add_mesh(&mut self, key: &str, path: &Path) {
        if let Ok(bytes) = std::fs::read(path) {
            self.mesh_hashes.insert(key.to_string(), format!("{:016x}", fnv1a(&bytes)));
        }
    }

    /// Record the hash of the case's mesh: with the Gmsh mesher, of the MSH 4.1 file Gmsh
    /// writes for it (key "gmsh", the mesh every solver on the Gmsh mesh gets); with the
    /// built-in mesher, of its nodes and cells (key "builtin"). Nothing when meshing fails
    /// (the solve reports that).
    pub fn add_case_mesh(&mut self, case: &ContactCase) {
        self.add_case_mesh_from(case, None)
    }

    /// As [`Provenance::add_case_mesh`], hashing `written` (the MSH 4.1 file a solver just
    /// wrote for `case` with the Gmsh mesher: builtin-gmsh's and FEniCSx's `block.msh`) instead
    /// of running Gmsh again, when it exists.
    pub fn add_case_mesh_from(&mut self, case: &ContactCase, written: Option<&Path>) {
        match (case.mesh.mesher, written.filter(|p| p.is_file())) {
            (crate::fe::case::Mesher::Gmsh, Some(path)) => self.add_mesh("gmsh", path),
            (crate::fe::case::Mesher::Gmsh, None) => {
                let Ok(dir) = tempfile::tempdir() else { return };
                let fmt = super::gmsh::MeshFormat::Msh41;
                if let Ok((path, _)) = super::gmsh::Gmsh::default().mesh(case, dir.path(), fmt, case.mesh.order) {
                    self.add_mesh("gmsh", &path);
                }
            }
            (crate::fe::case::Mesher::Builtin, _) => {
                if let Ok(m) = crate::fe::solver::case_mesh(case) {
                    let text = format!("{:?}{:?}{:?}", m.kind, m.nodes, m.cells);
                    self.mesh_hashes.insert("builtin".into(), format!("{:016x}", fnv1a(text.as_bytes())));
                }
            }
        }
    }

    /// What differs from `other` (an earlier run), one sentence per field, empty if nothing.
    pub fn changes_from(&self, other: &Provenance) -> Vec<String> {
        let mut out = Vec::new();
        if self.case_hash != other.case_hash {
            out.push(format!("case hash {} (baseline {})", self.case_hash, other.case_hash));
        }
        if self.roughcontact_version != other.roughcontact_version || self.git_commit != other.git_commit {
            out.push(format!(
                "roughcontact {} {} (baseline {} {})",
                self.roughcontact_version,
                self.git_commit.as_deref().unwrap_or("-"),
                other.roughcontact_version,
                other.git_commit.as_deref().unwrap_or("-")
            ));
        }
        let keys = self.programs.keys().chain(other.programs.keys()).collect::<std::collections::BTreeSet<_>>();
        for k in keys {
            let (a, b) = (self.programs.get(k), other.programs.get(k));
            if a != b {
                out.push(format!("{k} {} (baseline {})", a.map_or("-", |s| s), b.map_or("-", |s| s)));
            }
        }
        let keys = self.mesh_hashes.keys().chain(other.mesh_hashes.keys()).collect::<std::collections::BTreeSet<_>>();
        for k in keys {
            let (a, b) = (self.mesh_hashes.get(k), other.mesh_hashes.get(k));
            if a != b {
                out.push(format!("mesh of {k} {} (baseline {})", a.map_or("-", |s| s), b.map_or("-", |s| s)));
            }
        }
        out
    }

    /// Write `provenance.json` into `dir` (atomically).
    pub fn write(&self, dir: &Path) -> Result<std::path::PathBuf> {
        let text = serde_json::to_string_pretty(self).map_err(|e| crate::error::Error::Other(e.to_string()))?;
        super::process::write_file(dir, FILE, &(text + "\n"))
    }
}

/// FNV-1a, 64 bit (Fowler, Noll & Vo): a stable, dependency-free content hash.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The case's hash: FNV-1a of its JSON form without the surface's generator record, so that a
/// height map read back from a file hashes like the one generated.
pub fn case_hash(case: &ContactCase) -> String {
    let mut c = case.clone();
    c.surface.source = None;
    let json = serde_json::to_string(&c).unwrap_or_default();
    format!("{:016x}", fnv1a(json.as_bytes()))
}

/// The first non-empty line of a command's stdout or stderr, if it runs.
fn first_line(program: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(program).args(args).stdin(Stdio::null()).output().ok()?;
    let text = format!("{}\n{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    text.lines().map(str::trim).find(|l| !l.is_empty()).map(str::to_string)
}

/// True for the solvers that solve on a mesh (FE), false for the half-space and foundation
/// solvers (tamaas, bem, winkler), whose provenance has no mesh hash.
pub fn uses_mesh(solver: &str) -> bool {
    matches!(solver, "builtin" | "builtin-gmsh" | "fenicsx" | "fenicsx-mpi" | "freefem" | "calculix")
}

/// (module, `module.__version__`) as the interpreter `python` reports it.
pub fn module_version(python: &str, module: &str) -> Option<(String, String)> {
    first_line(python, &["-c", &format!("import {module}; print({module}.__version__)")])
        .filter(|v| !v.contains("Error"))
        .map(|v| (module.to_string(), v))
}

/// (program, version) pairs for a registry solver name.
pub fn program_versions(solver: &str) -> Vec<(String, String)> {
    let gmsh = || first_line("gmsh", &["--version"]).map(|v| ("gmsh".to_string(), v));
    let python_module = module_version;
    let v: Vec<Option<(String, String)>> = match solver {
        "builtin" | "builtin-gmsh" => vec![gmsh()],
        "freefem" => vec![
            gmsh(),
            // Without a script FreeFem++ prints "FreeFem++ - version 4.9 (...) 64bits" and its usage.
            first_line("FreeFem++", &["-nw"]).filter(|l| l.contains("version")).map(|v| ("FreeFem++".into(), v)),
        ],
        "calculix" => vec![
            gmsh(),
            first_line("ccx", &["-v"]).map(|v| ("ccx".into(), v.trim_start_matches("This is ").to_string())),
        ],
        "fenicsx" | "fenicsx-mpi" => vec![
            gmsh(),
            python_module("/usr/bin/python3", "dolfinx"),
            first_line("mpirun", &["--version"]).map(|v| ("mpirun".into(), v)),
        ],
        "tamaas" => {
            let python = super::tamaas::Tamaas::default().interpreter().ok();
            vec![python.and_then(|p| python_module(&p.to_string_lossy(), "tamaas"))]
        }
        _ => vec![],
    };
    v.into_iter().flatten().collect()
}

/// The current UTC time as `YYYY-MM-DDTHH:MM:SSZ` (civil-from-days, Hinnant 2013).
pub fn utc_now() -> String {
    utc_from_secs(std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0))
}

/// Seconds since 1970-01-01 UTC as `YYYY-MM-DDTHH:MM:SSZ`.
pub fn utc_from_secs(secs: u64) -> String {
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // Fowler-Noll-Vo reference vectors: "" and "a".
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn utc_dates_of_known_instants() {
        // The epoch, a leap day (date -u -d @951782400) and the 2038 rollover (2^31 s).
        assert_eq!(utc_from_secs(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_from_secs(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_from_secs(2_147_483_648), "2038-01-19T03:14:08Z");
    }
}
