//! Which solver takes which option: the one table ([`OPTIONS`]) by which `static`, `compare`,
//! study files and the Python binding refuse a solver-specific option given to a solver that
//! does not use it, instead of ignoring it.
//!
//! A solver is named as it names itself ([`crate::fe::ContactSolver::name`]): the names of
//! [`super::REGISTRY`], and `builtin-gmsh` for the built-in FE solver on the Gmsh mesh
//! (`--solver builtin --mesher gmsh`). An option is named by its command-line flag; `key` is
//! its key in a study or compare file where it has one (`[static.mesh]`).
//!
//! To add an option: one [`SolverOption`] row in [`OPTIONS`]; [`check`], [`takes`] and the
//! test that walks the table follow from it.

use crate::error::{Error, Result};

/// One solver-specific option and the solvers that use it.
#[derive(Debug, Clone, Copy)]
pub struct SolverOption {
    /// The command-line flag, e.g. `--load`.
    pub flag: &'static str,
    /// Its key in a study or compare file (`[static.mesh]`), where there is one.
    pub key: Option<&'static str>,
    /// The solvers that use it (as they name themselves).
    pub solvers: &'static [&'static str],
    /// What it sets, in a few words.
    pub what: &'static str,
}

/// The finite-element solvers: the ones with a mesh.
const FE: &[&str] = &["builtin", "builtin-gmsh", "fenicsx", "freefem", "calculix"];
/// The built-in half-space BEM, periodic or an isolated patch.
const BEM: &[&str] = &["bem", "bem-free"];

/// The table: one row per solver-specific option.
pub const OPTIONS: &[SolverOption] = &[
    SolverOption {
        flag: "--load",
        key: None,
        solvers: &["bem", "bem-free", "tamaas"],
        what: "load control: total forces instead of the δ schedule",
    },
    SolverOption { flag: "--boundary", key: None, solvers: BEM, what: "what lies beyond the grid" },
    SolverOption { flag: "--tolerance", key: None, solvers: BEM, what: "relative residual of the constrained CG" },
    SolverOption { flag: "--hardness", key: None, solvers: BEM, what: "pressure cap H" },
    SolverOption { flag: "--python", key: None, solvers: &["tamaas"], what: "the Python that imports tamaas" },
    SolverOption {
        flag: "--timeout",
        key: None,
        solvers: &["builtin-gmsh", "fenicsx", "freefem", "calculix", "tamaas"],
        what: "time limit of the external programs",
    },
    SolverOption {
        flag: "--mesher",
        key: Some("mesher"),
        solvers: &["builtin", "builtin-gmsh"],
        what: "which mesher (the external FE solvers always mesh with Gmsh)",
    },
    SolverOption { flag: "--layers", key: Some("layers"), solvers: FE, what: "element layers through the depth" },
    SolverOption { flag: "--refine", key: Some("refinement"), solvers: FE, what: "subdivisions of a grid cell" },
    SolverOption { flag: "--grading", key: Some("grading"), solvers: FE, what: "bottom/top mesh-size ratio" },
    SolverOption { flag: "--order", key: Some("order"), solvers: FE, what: "element order" },
    SolverOption { flag: "--adhesion", key: None, solvers: BEM, what: "adhesive interaction law" },
    SolverOption { flag: "--work", key: None, solvers: BEM, what: "work of adhesion w" },
    SolverOption { flag: "--stress", key: None, solvers: BEM, what: "Maugis-Dugdale cohesive stress σ₀" },
    SolverOption { flag: "--range", key: None, solvers: BEM, what: "range ρ of the exponential law" },
    SolverOption { flag: "--retract", key: None, solvers: BEM, what: "approach-retract sweep" },
];

/// The solvers that model plasticity as a pressure cap without hardening: a tangent modulus
/// E_t other than 0 given to them is refused ([`check_tangent`]).
pub const CAPPED: &[&str] = &["bem", "bem-free", "tamaas"];

/// Ok unless `solver` caps the pressure ([`CAPPED`]) and `tangent_modulus` (Pa, given) is not 0:
/// those solvers have no hardening, and would ignore it.
pub fn check_tangent(solver: &str, tangent_modulus: f64) -> Result<()> {
    if CAPPED.contains(&solver) && tangent_modulus != 0.0 {
        return Err(Error::param(
            "tangent_modulus",
            tangent_modulus,
            &format!(
                "the {solver} solver caps the pressure at H = 2.8 Y without hardening: give E_t = 0 (or none), \
                 or an FE solver ({}) for hardening",
                FE.join(", ")
            ),
        ));
    }
    Ok(())
}

/// The solver names the table speaks of: the registry's and `builtin-gmsh`.
pub fn solver_names() -> Vec<&'static str> {
    let mut names = super::names();
    names.insert(1, "builtin-gmsh");
    names
}

/// The row of `flag` (e.g. `--load`), if it is solver-specific.
pub fn option(flag: &str) -> Option<&'static SolverOption> {
    OPTIONS.iter().find(|o| o.flag == flag)
}

/// The row whose file key is `key` (e.g. `layers`).
pub fn option_by_key(key: &str) -> Option<&'static SolverOption> {
    OPTIONS.iter().find(|o| o.key == Some(key))
}

/// Whether `solver` uses the option `flag` (an option not in the table is not
/// solver-specific: every solver takes it).
pub fn takes(solver: &str, flag: &str) -> bool {
    option(flag).is_none_or(|o| o.solvers.contains(&solver))
}

/// Ok when `solver` uses `flag`; otherwise [`Error::UnusedOption`] naming the solvers that
/// take it. `given` is how the option was given (the flag, or a file key), for the message.
pub fn check(solver: &str, flag: &str, given: &str) -> Result<()> {
    match option(flag) {
        Some(o) if !o.solvers.contains(&solver) => Err(Error::UnusedOption {
            option: given.to_string(),
            solver: solver.to_string(),
            used_by: o.solvers.join(", "),
        }),
        _ => Ok(()),
    }
}

/// [`check`] for each of `flags`: the first refused one.
pub fn check_all<'a>(solver: &str, flags: impl IntoIterator<Item = &'a str>) -> Result<()> {
    flags.into_iter().try_for_each(|f| check(solver, f, f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_names_known_solvers_and_check_follows_the_row() {
        let names = solver_names();
        for o in OPTIONS {
            assert!(o.flag.starts_with("--"), "{}", o.flag);
            assert!(!o.solvers.is_empty(), "{}", o.flag);
            for s in o.solvers {
                assert!(names.contains(s), "{} lists the unknown solver {s}", o.flag);
            }
            for s in &names {
                let r = check(s, o.flag, o.flag);
                assert_eq!(r.is_ok(), o.solvers.contains(s), "{} for {s}", o.flag);
                if let Err(e) = r {
                    let text = e.to_string();
                    assert!(text.contains(o.flag) && text.contains(s), "{text}");
                    assert!(text.contains(&o.solvers.join(", ")), "{text}");
                    assert!(!text.contains('\n'), "{text}");
                }
            }
        }
        // Flags are unique; so are file keys.
        for (i, o) in OPTIONS.iter().enumerate() {
            assert!(OPTIONS[i + 1..].iter().all(|p| p.flag != o.flag && (o.key.is_none() || p.key != o.key)));
        }
        // Not solver-specific: taken by every solver.
        assert!(takes("bem", "--young") && takes("calculix", "--delta-max"));
        assert_eq!(option_by_key("refinement").map(|o| o.flag), Some("--refine"));
        // E_t: 0 (perfectly plastic) is what a pressure cap models; anything else is refused.
        assert!(check_tangent("bem", 0.0).is_ok() && check_tangent("builtin", 1e9).is_ok());
        let e = check_tangent("tamaas", 1e9).unwrap_err().to_string();
        assert!(e.contains("tangent_modulus = 1000000000") && e.contains("E_t = 0"), "{e}");
    }
}
