//! Helpers shared by the integration tests (`mod common;` in each test file).
// Each test crate uses only some of them.
#![allow(dead_code)]

use roughcontact::fe::Material;
use std::path::PathBuf;
use std::process::Command;

/// Linear-elastic steel, E = 200 GPa, ν = 0.3 (the thesis's block material).
pub const STEEL: Material = Material::Elastic { young: 200e9, poisson: 0.3 };

/// When this variable is `1` (CI sets it in .ci/run), a test that would be skipped for a
/// missing external program fails instead, so that CI runs every test.
pub const REQUIRE_EXTERNAL: &str = "ROUGHCONTACT_REQUIRE_EXTERNAL";

/// The external programs the tests may need: (name, how it is found, Debian package).
const EXTERNALS: &[(&str, &str, &str)] = &[
    ("gmsh", "gmsh", "gmsh"),
    ("freefem", "FreeFem++", "freefem++ libfreefem++"),
    ("calculix", "ccx", "calculix-ccx"),
    ("fenicsx", "/usr/bin/python3 -c 'import dolfinx'", "python3-dolfinx"),
    ("mpirun", "mpirun", "openmpi-bin"),
];

/// Whether `check` (a program on the PATH, or `/usr/bin/python3 -c 'import M'`) is present.
fn present(check: &str) -> bool {
    match check.strip_prefix("/usr/bin/python3 -c 'import ") {
        Some(module) => Command::new("/usr/bin/python3")
            .args(["-c", &format!("import {}", module.trim_end_matches('\''))])
            .output()
            .is_ok_and(|o| o.status.success()),
        None => which::which(check).is_ok(),
    }
}

/// The one skip of the test suite: print a notice naming what is missing and how to install
/// it, or panic when [`REQUIRE_EXTERNAL`] is `1`.
pub fn skip(what: &str, package: &str) {
    let notice = format!("skipped: {what} not installed (apt-get install {package})");
    if std::env::var(REQUIRE_EXTERNAL).is_ok_and(|v| v == "1") {
        panic!("{notice}, and {REQUIRE_EXTERNAL}=1 makes a skip a failure");
    }
    // Straight to stderr, past the test harness's capture: the notice shows in `cargo test`.
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{notice}");
}

/// True when every external program named in `names` (see [`EXTERNALS`]: gmsh, freefem,
/// calculix, fenicsx, mpirun) is installed; otherwise [`skip`] for the missing ones and false.
pub fn have(names: &[&str]) -> bool {
    let mut missing = Vec::new();
    for name in names {
        let (_, check, package) =
            EXTERNALS.iter().find(|(n, _, _)| n == name).unwrap_or_else(|| panic!("unknown external program {name}"));
        if !present(check) {
            missing.push((*check, *package));
        }
    }
    if missing.is_empty() {
        return true;
    }
    let what: Vec<&str> = missing.iter().map(|m| m.0).collect();
    let packages: Vec<&str> = missing.iter().map(|m| m.1).collect();
    skip(&what.join(", "), &packages.join(" "));
    false
}

/// The path of `program` when it is installed; otherwise `None`, after [`skip`] (which
/// names the Debian package that provides it).
pub fn installed(program: &str, package: &str) -> Option<PathBuf> {
    match which::which(program) {
        Ok(p) => Some(p),
        Err(_) => {
            skip(program, package);
            None
        }
    }
}
