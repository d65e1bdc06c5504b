//! Helpers shared by the integration tests (`mod common;` in each test file).
// Each test crate uses only some of them.
#![allow(dead_code)]

use roughcontact::fe::Material;
use std::path::PathBuf;

/// Linear-elastic steel, E = 200 GPa, ν = 0.3 (the thesis's block material).
pub const STEEL: Material = Material::Elastic { young: 200e9, poisson: 0.3 };

/// The path of `program` when it is installed; otherwise `None`, after printing that the
/// test is skipped and which Debian package provides it.
pub fn installed(program: &str, package: &str) -> Option<PathBuf> {
    match which::which(program) {
        Ok(p) => Some(p),
        Err(_) => {
            eprintln!("skipped: {program} not installed (apt-get install {package})");
            None
        }
    }
}
