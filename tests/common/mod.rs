//! Helpers shared by the integration tests (`mod common;` in each test file).
// Each test crate uses only some of them.
#![allow(dead_code)]

pub mod outputs;
pub mod solver_cases;
pub mod two_branch_rk4;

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
/// it (`apt-get install PACKAGE`), or panic when [`REQUIRE_EXTERNAL`] is `1`.
pub fn skip(what: &str, package: &str) {
    skip_with(what, &format!("apt-get install {package}"));
}

/// [`skip`] with any install hint.
pub fn skip_with(what: &str, install: &str) {
    let notice = format!("skipped: {what} not installed ({install})");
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

/// A Python interpreter that imports `module` (a peer installed with pip in a virtual
/// environment): `$VAR` when set (as .ci/run sets TAMAAS_PYTHON and
/// SURFACETOPOGRAPHY_PYTHON), else the venv .ci/run creates
/// (`~/.cache/roughcontact-venvs/<venv>/bin/python`), else `python3` on the PATH. None after
/// [`skip`] (naming the pip command) when none imports it.
pub fn python_with(module: &str, var: &str, venv: &str, pip: &str) -> Option<PathBuf> {
    let cache = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")));
    let candidates: Vec<PathBuf> = std::env::var_os(var)
        .map(PathBuf::from)
        .into_iter()
        .chain(cache.map(|c| c.join("roughcontact-venvs").join(venv).join("bin/python")))
        .chain([PathBuf::from("python3")])
        .collect();
    let imports = |p: &PathBuf| {
        Command::new(p).args(["-c", &format!("import {module}")]).output().is_ok_and(|o| o.status.success())
    };
    if let Some(p) = candidates.into_iter().find(imports) {
        return Some(p);
    }
    skip_with(
        &format!("a Python with {module} (set {var})"),
        &format!("python3 -m venv ~/.cache/roughcontact-venvs/{venv}, then its bin/pip install {pip}"),
    );
    None
}

/// The Python with Tamaas ([`python_with`]).
pub fn tamaas_python() -> Option<PathBuf> {
    python_with("tamaas", "TAMAAS_PYTHON", "tamaas", "'tamaas==2.9.*'")
}

/// True when a SLURM controller answers (`sinfo` lists a node that takes jobs, as
/// `.ci/slurm.sh` starts one); otherwise [`skip`] naming what to install and start.
pub fn slurm() -> bool {
    let up = Command::new("sinfo").args(["-h", "-o", "%T"]).output().is_ok_and(|o| {
        o.status.success()
            && String::from_utf8_lossy(&o.stdout)
                .lines()
                .any(|l| ["idle", "mix", "alloc"].iter().any(|s| l.trim().starts_with(s)))
    });
    if !up {
        skip_with("a SLURM controller (sinfo, sbatch)", "apt-get install slurm-wlm munge, then .ci/slurm.sh");
    }
    up
}
