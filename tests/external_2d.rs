//! Every external FE solver on the default case (the thesis's M = 1 surface, which
//! `--space auto` solves in plane strain) and on quadratic elements, against the built-in
//! solver on the same Gmsh mesh, elastic and elastic-plastic. Needs gmsh, FreeFem++, ccx and
//! /usr/bin/python3 with dolfinx (CI installs them).

mod common;

use common::solver_cases::{default_case, max_rel_diff, run, BILINEAR};
use common::STEEL;
use roughcontact::external::{CalculiX, FenicsX, FreeFem};
use roughcontact::fe::case::{ContactCase, ContactSolver, Material};
use roughcontact::solvers::BuiltinOnGmsh;

/// Every program these tests run (skip, saying so, when one is missing: tests/common).
fn have_all() -> bool {
    common::have(&["gmsh", "freefem", "calculix", "fenicsx"])
}
#[test]
fn every_fe_solver_agrees_with_the_builtin_one_on_the_default_plane_strain_case() {
    if !have_all() {
        return;
    }
    let case = default_case(STEEL, 4);
    let builtin = run(&BuiltinOnGmsh::default(), &case);
    let (ff, fx, cx) =
        (run(&FreeFem::default(), &case), run(&FenicsX::default(), &case), run(&CalculiX::default(), &case));
    assert!(builtin.points.windows(2).all(|w| w[1].force > w[0].force && w[0].force > 0.0));
    assert_eq!(ff.dofs, builtin.dofs);
    assert_eq!(fx.dofs, builtin.dofs);
    assert_eq!(cx.dofs, builtin.dofs);
    eprintln!(
        "2D elastic vs builtin: freefem {:e}, fenicsx {:e}, calculix {:e}",
        max_rel_diff(&ff, &builtin),
        max_rel_diff(&fx, &builtin),
        max_rel_diff(&cx, &builtin)
    );
    // The issue asks for 1 %. Same mesh, same nodal active set, direct solvers: FreeFEM and
    // FEniCSx agree to round-off; CalculiX's GAPUNI penalty k = 1e4 E L per node has an error
    // ∝ 1/k (measured on this case: see the eprintln above; the bound leaves a factor > 10).
    assert!(max_rel_diff(&ff, &builtin) < 1e-6, "FreeFEM 2D vs builtin {}", max_rel_diff(&ff, &builtin));
    assert!(max_rel_diff(&fx, &builtin) < 1e-6, "FEniCSx 2D vs builtin {}", max_rel_diff(&fx, &builtin));
    assert!(max_rel_diff(&cx, &builtin) < 1e-3, "CalculiX 2D vs builtin {}", max_rel_diff(&cx, &builtin));
}

#[test]
fn elastic_plastic_plane_strain_agrees_with_the_builtin_solver() {
    if !have_all() {
        return;
    }
    let case = default_case(BILINEAR, 8);
    let elastic = run(&BuiltinOnGmsh::default(), &default_case(STEEL, 8));
    let builtin = run(&BuiltinOnGmsh::default(), &case);
    let (fx, cx) = (run(&FenicsX::default(), &case), run(&CalculiX::default(), &case));
    let (p, e) = (builtin.points.last().unwrap().force, elastic.points.last().unwrap().force);
    assert!(p < 0.95 * e, "plastic {p} vs elastic {e}: the case must yield");
    eprintln!(
        "2D plastic vs builtin: fenicsx {:e}, calculix {:e}",
        max_rel_diff(&fx, &builtin),
        max_rel_diff(&cx, &builtin)
    );
    // Same return map and tangent as the built-in solver (one point per P1 triangle), but the
    // plastic curve depends on the load path and the built-in solver may cut a load step
    // into sub-increments, FEniCSx never (measured 8.5e-4, at the first plastic step).
    // CalculiX integrates its wedge expansion of CPE3 with its own sub-increments. Stated
    // tolerances: 5e-3 (FEniCSx), 1 % (CalculiX).
    assert!(max_rel_diff(&fx, &builtin) < 5e-3, "FEniCSx 2D plastic vs builtin {}", max_rel_diff(&fx, &builtin));
    assert!(max_rel_diff(&cx, &builtin) < 1e-2, "CalculiX 2D plastic vs builtin {}", max_rel_diff(&cx, &builtin));
}

#[test]
fn elastic_plastic_on_quadratic_elements_agrees_with_the_builtin_solver() {
    if !have_all() {
        return;
    }
    // P2 / Tri6 and Tet10 with the degree-2 rule (3 / 4 points) in both codes.
    let mut plane = default_case(BILINEAR, 8);
    plane.mesh.order = 2;
    let mut solid = roughcontact::external::sample_rough_case(
        Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 1619e6, tangent_modulus: 10e9 },
        5,
    )
    .unwrap();
    solid.mesh.order = 2;
    for case in [plane, solid] {
        let builtin = run(&BuiltinOnGmsh::default(), &case);
        let fx = run(&FenicsX::default(), &case);
        assert_eq!(fx.dofs, builtin.dofs);
        let d = max_rel_diff(&fx, &builtin);
        eprintln!("{:?} order 2 plastic: fenicsx vs builtin {d:e}", case.space);
        // The same degree-2 points (Strang-Fix) in both codes; the difference is the load path
        // (the built-in solver's sub-increments; measured 2D 5.4e-3 at the first plastic
        // step, 1.3e-3 at the last): a stated tolerance of 1 %.
        assert!(d < 1e-2, "{:?} P2 plastic FEniCSx vs builtin {d}", case.space);
    }
}

fn csv_forces(path: &std::path::Path) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| l.split(',').nth(2).unwrap().parse().unwrap()).collect()
}

#[test]
fn plane_strain_decks_run_by_run_sh_alone_give_the_toolkit_curve() {
    if !have_all() {
        return;
    }
    // `deck` on the default surface (M = 1: --space auto gives plane strain), then `sh run.sh`.
    let out = tempfile::tempdir().unwrap();
    let case = ContactCase { delta_max: 5e-9, steps: 3, ..default_case(STEEL, 3) };
    for (solver, output) in
        [("freefem", "curve_freefem.csv"), ("fenicsx", "curve_fenicsx.csv"), ("calculix", "contact.dat")]
    {
        let dir = out.path().join(solver);
        let st = std::process::Command::new(env!("CARGO_BIN_EXE_roughcontact"))
            .args(["deck", "--solver", solver, "--delta-max", "5e-9", "--steps", "3", "--json", "-o"])
            .arg(&dir)
            .output()
            .unwrap();
        assert!(st.status.success(), "deck --solver {solver}: {}", String::from_utf8_lossy(&st.stderr));
        let run_sh = std::fs::read_to_string(dir.join("run.sh")).unwrap();
        assert!(run_sh.contains("# Tested with: "), "{run_sh}");
        assert!(dir.join("provenance.json").exists());
        let sh = std::process::Command::new("sh").arg(dir.join("run.sh")).current_dir("/").output().unwrap();
        assert!(sh.status.success(), "{solver} run.sh failed: {}", String::from_utf8_lossy(&sh.stderr));
        let from_deck: Vec<f64> = if solver == "calculix" {
            // P = -RF2 of the flat (vertical axis y in 2D), µN in the deck.
            let dat = std::fs::read_to_string(dir.join(output)).unwrap();
            roughcontact::external::calculix::parse_dat_component(&dat, "FLAT", 1)
                .into_iter()
                .map(|(_, f)| -f.unwrap() * 1e-6)
                .collect()
        } else {
            csv_forces(&dir.join(output))
        };
        let toolkit: Box<dyn ContactSolver> = match solver {
            "freefem" => Box::new(FreeFem::default()),
            "fenicsx" => Box::new(FenicsX::default()),
            _ => Box::new(CalculiX::default()),
        };
        let curve = run(toolkit.as_ref(), &case);
        assert_eq!(from_deck.len(), curve.points.len());
        for (a, b) in from_deck.iter().zip(&curve.points) {
            // The same files and program: equal up to the deck's printed digits (ccx prints 7).
            assert!(((a - b.force) / b.force).abs() < 1e-6, "{solver}: deck {a:e} vs toolkit {:e}", b.force);
        }
    }
}
