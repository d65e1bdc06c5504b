//! The external solvers run for real on a small rough block (docs/theory.md, the static contact problem) and agree with each
//! other; failure paths give typed errors. Needs gmsh, FreeFem++, ccx, /usr/bin/python3 with
//! dolfinx and mpirun (CI installs them; see docs/theory.md, external solvers).

mod common;

use roughcontact::error::Error;
use roughcontact::external::{
    calculix, sample_rough_case, CalculiX, FenicsX, FreeFem, Gmsh, Invocation, MeshFormat, Program,
};
use roughcontact::fe::case::{ContactCase, ContactSolver, ForceCurve, Material, MeshSpec, Mesher, Space, WorkDir};
use roughcontact::solvers::BuiltinOnGmsh;
use roughcontact::surface::{HeightMap, SurfaceKind, WmParams};
use std::path::Path;
use std::time::{Duration, Instant};

use common::STEEL;

fn solve(s: &dyn ContactSolver, m: Material) -> ForceCurve {
    let case = sample_rough_case(m, 9).unwrap();
    let work = WorkDir::temporary().unwrap();
    let c = s.solve(&case, &work).unwrap_or_else(|e| panic!("{}: {e}", s.name()));
    eprintln!(
        "{}: {} dofs, {:.2} s, peak {:?} B, P = {:?}",
        c.solver,
        c.dofs,
        c.seconds,
        c.peak_memory_bytes,
        c.points.iter().map(|p| p.force).collect::<Vec<_>>()
    );
    c
}

fn max_rel_diff(a: &ForceCurve, b: &ForceCurve) -> f64 {
    assert_eq!(a.points.len(), b.points.len());
    a.points.iter().zip(&b.points).map(|(p, q)| ((p.force - q.force) / q.force).abs()).fold(0.0, f64::max)
}

#[test]
fn three_solvers_agree_on_the_rough_block() {
    if !common::have(&["gmsh", "fenicsx", "freefem", "calculix"]) {
        return;
    }
    let fx = solve(&FenicsX::default(), STEEL);
    let ff = solve(&FreeFem::default(), STEEL);
    let cx = solve(&CalculiX::default(), STEEL);
    assert!(fx.points.iter().all(|p| p.force > 0.0));
    assert!(fx.points.windows(2).all(|w| w[1].force > w[0].force));
    // Same mesh, same nodal active set, direct solvers: agreement to round-off (measured ~1e-12).
    assert!(max_rel_diff(&ff, &fx) < 1e-8, "FreeFEM vs FEniCSx {}", max_rel_diff(&ff, &fx));
    // CalculiX's GAPUNI penalty k = 1e4 E h: measured error ~5e-5 (∝ 1/k).
    assert!(max_rel_diff(&cx, &fx) < 1e-3, "CalculiX vs FEniCSx {}", max_rel_diff(&cx, &fx));
    assert_eq!(fx.dofs, ff.dofs);
    assert_eq!(fx.dofs, cx.dofs);
}

#[test]
fn external_solvers_agree_with_the_builtin_solver_on_the_same_gmsh_mesh() {
    if !common::have(&["gmsh", "fenicsx", "calculix"]) {
        return;
    }
    let builtin = solve(&BuiltinOnGmsh::default(), STEEL);
    let fx = solve(&FenicsX::default(), STEEL);
    let cx = solve(&CalculiX::default(), STEEL);
    assert_eq!(builtin.dofs, fx.dofs);
    // Same mesh, same nodal active set: the 1 % of the issue is met by far (measured ~1e-9).
    assert!(max_rel_diff(&fx, &builtin) < 1e-6, "FEniCSx vs builtin {}", max_rel_diff(&fx, &builtin));
    // Penalty k = 1e4 E h (measured ~5e-5).
    assert!(max_rel_diff(&cx, &builtin) < 1e-3, "CalculiX vs builtin {}", max_rel_diff(&cx, &builtin));
}

#[test]
fn fenicsx_under_mpirun_gives_the_serial_result() {
    if !common::have(&["gmsh", "fenicsx", "mpirun"]) {
        return;
    }
    let serial = solve(&FenicsX::default(), STEEL);
    let parallel = solve(&FenicsX::parallel(2), STEEL);
    assert_eq!(parallel.solver, "fenicsx-mpi");
    assert!(max_rel_diff(&parallel, &serial) < 1e-6, "mpirun -n 2 vs serial {}", max_rel_diff(&parallel, &serial));
    // Elastic-plastic too (Newton, active set and line search decided on global reductions).
    let plastic = Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 1619e6, tangent_modulus: 10e9 };
    let (serial, parallel) = (solve(&FenicsX::default(), plastic), solve(&FenicsX::parallel(2), plastic));
    assert!(
        max_rel_diff(&parallel, &serial) < 1e-6,
        "plastic mpirun -n 2 vs serial {}",
        max_rel_diff(&parallel, &serial)
    );
}

#[test]
fn the_gmsh_mesh_passes_through_every_height_map_point() {
    if !common::have(&["gmsh"]) {
        return;
    }
    let case = sample_rough_case(STEEL, 9).unwrap();
    let work = WorkDir::temporary().unwrap();
    let (path, _) = Gmsh::default().mesh(&case, work.path(), MeshFormat::Msh41, 1).unwrap();
    let mesh = roughcontact::mesh::msh::read_msh(&path).unwrap();
    let hm = &case.surface;
    let xs = hm.coords();
    let top = mesh.node_set("top");
    let tol = 1e-12 * hm.length;
    for i in 0..hm.n {
        for j in 0..hm.n {
            let hit =
                top.iter().map(|&k| mesh.nodes[k]).find(|p| (p[0] - xs[i]).abs() < tol && (p[1] - xs[j]).abs() < tol);
            let p = hit.unwrap_or_else(|| panic!("no top node at grid point ({i}, {j})"));
            assert!((p[2] - hm.at(i, j)).abs() <= 1e-15 * hm.length, "z at ({i}, {j}): {} vs {}", p[2], hm.at(i, j));
        }
    }
    assert!(mesh.node_set("bottom").iter().all(|&k| (mesh.nodes[k][2] + hm.length).abs() < tol));
}

#[test]
fn calculix_and_fenicsx_elastic_plastic_agree_with_the_builtin_solver() {
    if !common::have(&["gmsh", "fenicsx", "calculix"]) {
        return;
    }
    // docs/theory.md, the static contact problem cases E_t = 10 GPa with Y = 250 MPa (strongly plastic here: the force falls
    // to ~1/3 of the elastic one) and Y = 1619 MPa. The plastic curve depends on the load
    // increments (for every solver: 4 vs 16 steps moves it by 1.9 % at Y = 250 MPa), so the
    // strongly plastic case runs 16 steps (measured max over the steps: CalculiX 2.9e-3,
    // FEniCSx 6.3e-4 from the builtin; at the last step all within 6e-4); at 4
    // steps CalculiX's automatic sub-increments (max 1/steps) differ by 8e-3 from one
    // increment per step. Y = 1619 MPa at 4 steps: measured CalculiX 1.4e-3, FEniCSx 1.2e-3.
    let elastic = solve(&BuiltinOnGmsh::default(), STEEL);
    for (y, steps, tol) in [(250e6, 16, 5e-3), (1619e6, 4, 5e-3)] {
        let plastic = Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: y, tangent_modulus: 10e9 };
        let mut case = sample_rough_case(plastic, 9).unwrap();
        case.steps = steps;
        let run = |s: &dyn ContactSolver| {
            s.solve(&case, &WorkDir::temporary().unwrap()).unwrap_or_else(|e| panic!("{}: {e}", s.name()))
        };
        let (builtin, cx, fx) = (run(&BuiltinOnGmsh::default()), run(&CalculiX::default()), run(&FenicsX::default()));
        let (p, e) = (builtin.points.last().unwrap().force, elastic.points.last().unwrap().force);
        assert!(p < 0.95 * e, "Y = {y}: plastic {p} vs elastic {e}");
        eprintln!(
            "Y = {y:e}, {steps} steps: CalculiX vs builtin {:e}, FEniCSx vs builtin {:e}, FEniCSx vs CalculiX {:e}",
            max_rel_diff(&cx, &builtin),
            max_rel_diff(&fx, &builtin),
            max_rel_diff(&fx, &cx)
        );
        assert!(max_rel_diff(&cx, &builtin) < tol, "Y = {y}: CalculiX vs builtin {}", max_rel_diff(&cx, &builtin));
        assert!(max_rel_diff(&fx, &builtin) < tol, "Y = {y}: FEniCSx vs builtin {}", max_rel_diff(&fx, &builtin));
    }
}

#[test]
fn flat_block_in_full_contact_lies_between_the_uniaxial_bounds() {
    if !common::have(&["gmsh", "freefem"]) {
        return;
    }
    // Flat top, bottom clamped, every top node pressed by δ: P is linear in δ and, since
    // linear fields are exact in the FE space, bounded by the uniaxial-stress block
    // (P = E A δ / L, lateral freedom everywhere) and the uniaxial-strain block
    // (P = E(1-ν)/((1+ν)(1-2ν)) A δ / L, lateral constraint everywhere).
    let (l, e, nu) = (1e-6, 200e9, 0.3);
    let surface = HeightMap::generate(&SurfaceKind::Flat { length: l }, 5).unwrap();
    let case = ContactCase {
        surface,
        space: Space::ThreeD,
        mesh: MeshSpec { mesher: Mesher::Gmsh, refinement: 1, layers: 1, grading: 2.0, order: 1 },
        material: STEEL,
        delta_max: 1e-9,
        steps: 2,
    };
    let work = WorkDir::temporary().unwrap();
    let ff = FreeFem::default().solve(&case, &work).unwrap();
    let builtin = BuiltinOnGmsh::default().solve(&case, &WorkDir::temporary().unwrap()).unwrap();
    let (p1, p2) = (ff.points[0].force, ff.points[1].force);
    assert!((p2 / p1 - 2.0).abs() < 1e-9, "P(2δ)/P(δ) = {}", p2 / p1);
    let unit = l * l * case.delta_max / l;
    let (lower, upper) = (e * unit, e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) * unit);
    assert!(p2 > lower && p2 < upper, "P = {p2:e} not in ({lower:e}, {upper:e})");
    let n_contact = ff.points[0].contact_nodes.unwrap();
    assert!(ff.points.iter().all(|p| p.contact_nodes == Some(n_contact)));
    assert!(max_rel_diff(&ff, &builtin) < 1e-8, "FreeFEM vs builtin on the flat block {}", max_rel_diff(&ff, &builtin));
}

/// The case `roughcontact deck --grid 9 --ridges 3 --seed 7 --delta-max 2e-9 --steps 3` builds.
fn deck_case() -> ContactCase {
    ContactCase {
        surface: HeightMap::generate(&SurfaceKind::Wm(WmParams { ridges: 3, seed: 7, ..WmParams::default() }), 9)
            .unwrap(),
        space: Space::ThreeD,
        mesh: MeshSpec { mesher: Mesher::Gmsh, refinement: 1, layers: 1, grading: 8.0, order: 1 },
        material: STEEL,
        delta_max: 2e-9,
        steps: 3,
    }
}

fn csv_forces(path: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| l.split(',').nth(2).unwrap().parse().unwrap()).collect()
}

#[test]
fn a_deck_run_by_its_own_run_sh_gives_the_toolkit_curve() {
    if !common::have(&["gmsh", "fenicsx", "freefem", "calculix"]) {
        return;
    }
    let out = tempfile::tempdir().unwrap();
    for (solver, csv) in
        [("freefem", "curve_freefem.csv"), ("fenicsx", "curve_fenicsx.csv"), ("calculix", "contact.dat")]
    {
        let dir = out.path().join(solver);
        let st = std::process::Command::new(env!("CARGO_BIN_EXE_roughcontact"))
            .args([
                "deck",
                "--solver",
                solver,
                "--grid",
                "9",
                "--ridges",
                "3",
                "--seed",
                "7",
                "--delta-max",
                "2e-9",
                "--steps",
                "3",
                "-o",
            ])
            .arg(&dir)
            .output()
            .unwrap();
        assert!(st.status.success(), "deck --solver {solver}: {}", String::from_utf8_lossy(&st.stderr));
        for f in ["run.sh", "README.md", "block.geo"] {
            assert!(dir.join(f).exists(), "{solver} deck lacks {f}");
        }
        let run = std::process::Command::new("sh").arg(dir.join("run.sh")).current_dir("/").output().unwrap();
        assert!(run.status.success(), "{solver} run.sh failed: {}", String::from_utf8_lossy(&run.stderr));
        let from_deck = if solver == "calculix" {
            // P = -RF3 of the flat, µN in the deck.
            let dat = std::fs::read_to_string(dir.join(csv)).unwrap();
            calculix::parse_dat_totals(&dat, "FLAT").into_iter().map(|(_, fz)| -fz.unwrap() * 1e-6).collect()
        } else {
            csv_forces(&dir.join(csv))
        };
        let solver_obj: Box<dyn ContactSolver> = match solver {
            "freefem" => Box::new(FreeFem::default()),
            "fenicsx" => Box::new(FenicsX::default()),
            _ => Box::new(CalculiX::default()),
        };
        let toolkit = solver_obj.solve(&deck_case(), &WorkDir::temporary().unwrap()).unwrap();
        assert_eq!(from_deck.len(), toolkit.points.len());
        for (a, b) in from_deck.iter().zip(&toolkit.points) {
            assert!(((a - b.force) / b.force).abs() < 1e-12, "{solver}: deck {a:e} vs toolkit {:e}", b.force);
        }
    }
}

/// A stand-in executable: a shell script with `body`.
fn fake_program(dir: &Path, name: &str, body: &str) -> Program {
    use std::os::unix::fs::PermissionsExt;
    let p = dir.join(name);
    std::fs::write(&p, format!("#!/bin/sh\n{body}\n")).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    Program::new(p.to_str().unwrap(), "fake")
}

fn fake_freefem(body: &str, timeout: Duration) -> (FreeFem, tempfile::TempDir) {
    let bin = tempfile::tempdir().unwrap();
    let program = fake_program(bin.path(), "FreeFem++", body);
    (FreeFem { program, timeout, ..FreeFem::default() }, bin)
}

fn external_status(r: Result<ForceCurve, Error>) -> (String, String) {
    match r {
        Err(Error::External { status, log_tail, command, workdir, .. }) => {
            assert!(!command.is_empty() && !workdir.as_os_str().is_empty());
            (status, log_tail)
        }
        other => panic!("expected Error::External, got {other:?}"),
    }
}

#[test]
fn a_solver_missing_from_the_path_names_its_debian_package() {
    if !common::have(&["gmsh"]) {
        return;
    }
    let case = sample_rough_case(STEEL, 5).unwrap();
    let mut ff = FreeFem::default();
    ff.program.search_path = Some("/nonexistent".into());
    let (status, tail) = external_status(ff.solve(&case, &WorkDir::temporary().unwrap()));
    assert_eq!(status, "not found");
    assert!(tail.contains("apt-get install freefem++"), "{tail}");
    let mut cx = CalculiX::default();
    cx.gmsh.program.search_path = Some("/nonexistent".into());
    let (_, tail) = external_status(cx.solve(&case, &WorkDir::temporary().unwrap()));
    assert!(tail.contains("'gmsh'"), "{tail}");
}

#[test]
fn a_nonzero_exit_is_an_error_with_the_log_tail() {
    if !common::have(&["gmsh", "calculix"]) {
        return;
    }
    let case = sample_rough_case(STEEL, 5).unwrap();
    let (ff, _bin) = fake_freefem("echo 'fatal: singular matrix' >&2; exit 3", DEFAULT);
    let (status, tail) = external_status(ff.solve(&case, &WorkDir::temporary().unwrap()));
    assert!(status.contains("exit status: 3"), "{status}");
    assert!(tail.contains("fatal: singular matrix"), "{tail}");
    // The real CalculiX on a broken input deck.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.inp"), "*NODE\n1, a, b, c\n*STEP\n*STATIC\n*END STEP\n").unwrap();
    let inv = Invocation::new(Program::new("ccx", "calculix-ccx"), &["-i", "bad"], "ccx", DEFAULT);
    match inv.run(dir.path()) {
        Err(Error::External { status, log_tail, .. }) => {
            assert!(status.starts_with("exit status"), "{status}");
            assert!(log_tail.contains("ERROR"), "{log_tail}");
        }
        other => panic!("expected an error, got {other:?}"),
    }
}

const DEFAULT: Duration = Duration::from_secs(60);

#[test]
fn a_solver_running_past_the_timeout_is_killed() {
    if !common::have(&["gmsh"]) {
        return;
    }
    let case = sample_rough_case(STEEL, 5).unwrap();
    // The fake starts a grandchild (as mpirun starts ranks): it must die too.
    let (ff, _bin) = fake_freefem("sleep 30 &\necho $! > grandchild.pid\nwait", Duration::from_secs(1));
    let work = WorkDir::temporary().unwrap();
    let t = Instant::now();
    let (status, _) = external_status(ff.solve(&case, &work));
    assert!(status.contains("timeout"), "{status}");
    assert!(t.elapsed() < Duration::from_secs(20), "took {:?}", t.elapsed());
    let pid = std::fs::read_to_string(work.path().join("grandchild.pid")).unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let state = std::fs::read_to_string(format!("/proc/{}/stat", pid.trim())).unwrap_or_default();
    // Gone, or a zombie waiting for init to reap it.
    assert!(state.is_empty() || state.contains(") Z"), "grandchild {} still running: {state}", pid.trim());
}

#[test]
fn missing_or_garbled_output_is_an_error_not_a_curve() {
    if !common::have(&["gmsh"]) {
        return;
    }
    let case = sample_rough_case(STEEL, 5).unwrap();
    // Exit 0, no output file.
    let (ff, _bin) = fake_freefem("exit 0", DEFAULT);
    let (status, _) = external_status(ff.solve(&case, &WorkDir::temporary().unwrap()));
    assert!(status.contains("missing"), "{status}");
    // Garbled numbers.
    let header = "step,delta,force,contact_nodes,iterations,dofs";
    let (ff, _bin) = fake_freefem(&format!("printf '{header}\\n1,abc,1.0,1,1,10\\n' > curve_freefem.csv"), DEFAULT);
    assert!(matches!(ff.solve(&case, &WorkDir::temporary().unwrap()), Err(Error::Parse { .. })));
    // A truncated curve (1 of 4 steps).
    let d1 = case.deltas()[0];
    let (ff, _bin) = fake_freefem(&format!("printf '{header}\\n1,{d1:e},1.0,1,1,10\\n' > curve_freefem.csv"), DEFAULT);
    match ff.solve(&case, &WorkDir::temporary().unwrap()) {
        Err(Error::Parse { message, .. }) => assert!(message.contains("expected 4"), "{message}"),
        other => panic!("expected a parse error, got {other:?}"),
    }
    // CalculiX: a .dat without the force blocks.
    let bin = tempfile::tempdir().unwrap();
    let program = fake_program(bin.path(), "ccx", "echo garbage > contact.dat");
    let cx = CalculiX { program, ..CalculiX::default() };
    assert!(matches!(cx.solve(&case, &WorkDir::temporary().unwrap()), Err(Error::Parse { .. })));
}

#[test]
fn fenicsx_plane_strain_agrees_with_the_builtin_solver() {
    if !common::have(&["gmsh", "fenicsx"]) {
        return;
    }
    // The section y = 0 of the sample surface, 17 grid points, plane strain (forces × L).
    let mut case = sample_rough_case(STEEL, 17).unwrap();
    case.space = Space::TwoD;
    let fx = FenicsX::default().solve(&case, &WorkDir::temporary().unwrap()).unwrap();
    let builtin = BuiltinOnGmsh::default().solve(&case, &WorkDir::temporary().unwrap()).unwrap();
    eprintln!("2D: {} dofs, P = {:?}", fx.dofs, fx.points.iter().map(|p| p.force).collect::<Vec<_>>());
    assert_eq!(fx.dofs, builtin.dofs);
    assert!(max_rel_diff(&fx, &builtin) < 1e-6, "2D FEniCSx vs builtin {}", max_rel_diff(&fx, &builtin));
}

fn static_json(dir: &Path, solver: &str) -> serde_json::Value {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["static", "--solver", solver, "--space", "3d", "--grid", "9", "--ridges", "3", "--seed", "7"])
        // The external FE solvers always mesh with Gmsh; --mesher is the built-in solver's.
        .args(if solver == "builtin" { &["--mesher", "gmsh"][..] } else { &[] })
        .args(["--delta-max", "2e-9", "--steps", "3", "--json", "-o"])
        .arg(dir.join(solver))
        .output()
        .unwrap();
    assert!(out.status.success(), "static --solver {solver}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn static_with_an_external_solver_reports_like_the_builtin_one() {
    if !common::have(&["gmsh", "calculix"]) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let builtin = static_json(dir.path(), "builtin");
    let calculix = static_json(dir.path(), "calculix");
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&builtin), keys(&calculix));
    assert_eq!(builtin["solver"], "builtin-gmsh");
    assert_eq!(calculix["solver"], "calculix");
    assert_eq!(builtin["dofs"], calculix["dofs"]);
    for (a, b) in builtin["curve"].as_array().unwrap().iter().zip(calculix["curve"].as_array().unwrap()) {
        let (fa, fb) = (a["force"].as_f64().unwrap(), b["force"].as_f64().unwrap());
        assert!(((fa - fb) / fa).abs() < 1e-3, "builtin {fa:e} vs calculix {fb:e}");
    }
    for f in ["force.csv", "force.svg"] {
        assert!(dir.path().join("calculix").join(f).exists(), "no {f}");
    }
    assert!(dir.path().join("calculix/work-calculix/calculix.stdout.log").exists());
}

#[test]
fn quadratic_elements_agree_across_solvers() {
    if !common::have(&["gmsh", "fenicsx", "freefem", "calculix"]) {
        return;
    }
    // Tet10 (Gmsh -order 2; FreeFEM: P2 on the linear mesh, the same straight-sided space).
    let mut case = sample_rough_case(STEEL, 5).unwrap();
    case.mesh.order = 2;
    let run = |s: &dyn ContactSolver| {
        s.solve(&case, &WorkDir::temporary().unwrap()).unwrap_or_else(|e| panic!("{}: {e}", s.name()))
    };
    let (builtin, fx, ff, cx) =
        (run(&BuiltinOnGmsh::default()), run(&FenicsX::default()), run(&FreeFem::default()), run(&CalculiX::default()));
    eprintln!(
        "order 2: {} dofs; fenicsx {:e}, freefem {:e}, calculix {:e} from builtin",
        builtin.dofs,
        max_rel_diff(&fx, &builtin),
        max_rel_diff(&ff, &builtin),
        max_rel_diff(&cx, &builtin)
    );
    assert_eq!(fx.dofs, builtin.dofs);
    // Measured: FEniCSx 9e-14, FreeFEM 1.5e-12, CalculiX (penalty) 1.3e-4.
    assert!(max_rel_diff(&fx, &builtin) < 1e-6);
    assert!(max_rel_diff(&ff, &builtin) < 1e-6);
    assert!(max_rel_diff(&cx, &builtin) < 1e-3);
}
