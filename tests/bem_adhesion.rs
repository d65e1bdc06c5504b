//! Adhesion in the half-space BEM (issue 30, part A): the Maugis-Dugdale sphere against its
//! closed form, w → 0 against the non-adhesive solver bit for bit, the approach-retract loop
//! of a rough surface on three grids, Tamaas's exponential-law solver on the same array, and
//! the CLI's one-line errors.

mod common;

use roughcontact::bem::adhesive::AdhesiveSettings;
use roughcontact::bem::adhesive_sweep::{sweep, AdhesiveSweep};
use roughcontact::bem::{AdhesionLaw, BemOptions, BemSolver, Boundary, Branch, CgSettings, Problem};
use roughcontact::external::tamaas_adhesion::{adhesive_sweep, TamaasAdhesiveSettings};
use roughcontact::fe::{ContactCase, Material, MeshSpec, Space};
use roughcontact::reference::maugis::MaugisSphere;
use roughcontact::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};
use std::f64::consts::PI;
use std::process::Command;

/// Maugis's units: K = 4E*/3 = 1, w = 1/π, R = 1, so that a, P and δ are Ā, P̄ and Δ.
const E_STAR: f64 = 0.75;
const R: f64 = 1.0;
const W: f64 = 1.0 / PI;

fn settings(tolerance: f64) -> AdhesiveSettings {
    AdhesiveSettings {
        cg: CgSettings { tolerance, max_iterations: 20_000, hardness: f64::INFINITY },
        tolerance,
        max_outer: 5000,
    }
}

/// A paraboloid on cells × cells cells of the square [-half, half]², apex between cells; the
/// heights are measured from the highest cell, `top` below the apex.
fn sphere(cells: usize, half: f64) -> (Problem, f64, f64) {
    let h = 2.0 * half / cells as f64;
    let mut z = Vec::with_capacity(cells * cells);
    for i in 0..cells {
        for j in 0..cells {
            let (x, y) = ((i as f64 + 0.5) * h - half, (j as f64 + 0.5) * h - half);
            z.push(-(x * x + y * y) / (2.0 * R));
        }
    }
    let top = z.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    (Problem::new(&z, cells, cells, (h, h), Boundary::Free, E_STAR, 1.0).unwrap(), top, h)
}

/// Errors of one sweep against Maugis-Dugdale.
struct MaugisErrors {
    /// The largest error of the force on both branches in contact against the closed form at
    /// the same δ, over |P_pull-off|.
    curve: f64,
    /// The pull-off force against the closed form's minimum over the same δ samples.
    pull_off: f64,
    /// The pull-off force and the closed form's exact minimum, over π w R.
    measured: f64,
    exact: f64,
}

/// The sphere at Maugis parameter λ on cells × cells cells of [-half, half]², δ up to
/// `delta_max` in `steps` steps and back, against the closed form.
fn maugis_errors(lambda: f64, cells: usize, half: f64, delta_max: f64, steps: usize) -> MaugisErrors {
    let md = MaugisSphere::with_lambda(E_STAR, R, W, lambda);
    let law = AdhesionLaw::Maugis { work: W, stress: md.stress };
    let (mut problem, top, h) = sphere(cells, half);
    let s = sweep(&mut problem, &law, delta_max, steps, true, &settings(1e-10)).unwrap();
    let exact = md.pull_off_force();
    let (mut worst, mut sampled) = (0.0f64, 0.0f64);
    let mut radius = f64::INFINITY;
    for st in s.steps.iter().filter(|st| st.report.contact_points > 0) {
        // δ from the sphere's apex: the separation is z_max - z, and z_max = top < 0.
        let Some(m) = md.force_at(st.report.delta - top) else { continue };
        worst = worst.max((st.report.force - m.force).abs() / exact.abs());
        if st.branch == Branch::Retract && m.force < sampled {
            sampled = m.force;
            radius = m.a;
        }
    }
    let pull_off = s.pull_off_force.unwrap();
    eprintln!(
        "λ = {lambda}, {cells}² cells: {} states, pull-off {pull_off:.5} (closed form {exact:.5}, sampled {sampled:.5}), worst curve error {worst:.4}, contact radius {:.1} cells at the pull-off sample, W_h = {:?}",
        s.steps.len(),
        radius / h,
        s.hysteresis_energy
    );
    check_loop(&s);
    assert!(s.hysteresis_energy.unwrap() > 0.0);
    MaugisErrors {
        curve: worst,
        pull_off: (pull_off / sampled - 1.0).abs(),
        measured: pull_off / (PI * W * R),
        exact: exact / (PI * W * R),
    }
}

/// The loop closes: the retract ends separated where the approach is separated too, with the
/// same force.
fn check_loop(s: &AdhesiveSweep) {
    let first = s.steps.first().unwrap();
    let last = s.steps.last().unwrap();
    assert_eq!(last.branch, Branch::Retract);
    assert_eq!(last.report.contact_points, 0);
    assert_eq!(first.report.contact_points, 0);
    assert_eq!(first.report.delta, last.report.delta);
    let scale = s.steps.iter().map(|st| st.report.force.abs()).fold(0.0, f64::max);
    assert!(s.loop_mismatch.unwrap() <= 1e-8 * scale, "{:?} of {scale}", s.loop_mismatch);
    assert_eq!(s.jump_in[0].patches_before, 0);
    assert_eq!(s.pull_off.last().unwrap().patches_after, 0);
}

/// Within 2 % of Maugis-Dugdale: the curve, and the pull-off force against the δ samples and
/// against the exact minimum.
fn assert_within_two_percent(e: &MaugisErrors) {
    assert!(e.curve < 0.02, "curve error {}", e.curve);
    assert!(e.pull_off < 0.02, "pull-off error {}", e.pull_off);
    assert!((e.measured / e.exact - 1.0).abs() < 0.02, "{} vs {}", e.measured, e.exact);
}

// The errors quoted below were measured on the grids of these tests with
// `cargo run --release --example maugis_sphere -- λ CELLS HALF δ_MAX STEPS`; docs/solvers.md
// (adhesion) has the grid series.

#[test]
fn maugis_sphere_low_lambda_matches_the_closed_form() {
    // λ = 0.3 (DMT side): cohesive zone out to c ≈ 2.5 at δ_max, grid ±2.8 of 96 cells.
    // Measured: pull-off 0.04 %, curve 0.05 %.
    let e = maugis_errors(0.3, 96, 2.8, 1.2, 6);
    assert_within_two_percent(&e);
    // Nearer DMT's -2 than JKR's -1.5.
    assert!(e.measured < -1.75, "{}", e.measured);
}

#[test]
fn maugis_sphere_unit_lambda_matches_the_closed_form() {
    // λ = 1: contact radius 19.5 cells at the pull-off force (h = 0.046). Measured: pull-off
    // 0.06 %, curve 0.19 % (144²: 0.04 %, 0.06 %).
    let e = maugis_errors(1.0, 96, 2.2, 1.0, 10);
    assert_within_two_percent(&e);
    assert!(e.measured > -1.75 && e.measured < -1.5, "{}", e.measured);
}

#[test]
fn maugis_sphere_high_lambda_matches_the_closed_form() {
    // λ = 3 (JKR side): the cohesive zone c - a is 0.07 a at the pull-off force, 1.4 cells of
    // h = 0.045 here. With the tension sampled at the cell centres the contact edge was
    // trapped and the pull-off force 27 % off on such a grid (docs/solvers.md). Measured:
    // pull-off 0.28 % (0.42 % from the exact minimum), curve 1.57 % (96² on ±2.0: 0.03 %,
    // 0.64 %; 192²: 0.04 %, 0.46 %).
    let e = maugis_errors(3.0, 80, 1.8, 0.5, 5);
    assert_within_two_percent(&e);
    assert!(e.measured > -1.55 && e.measured < -1.5, "{}", e.measured);
}

/// The pull-off force goes from DMT's -2 π w R to JKR's -3/2 π w R as λ grows, on modest
/// grids: each within 2 % of the closed form's minimum, monotone in λ, λ = 0.1 within 4 % of
/// DMT and λ = 5 within 1.5 % of JKR (the closed form: 2.5 % and 0.4 %). Measured P̄ = -1.9377,
/// -1.8105, -1.5969, -1.5104, -1.5017 against the closed form's -1.9506, -1.8156, -1.6007,
/// -1.5168, -1.5064 (0.66 % at most; 3.1 % from DMT at λ = 0.1, 0.11 % from JKR at λ = 5).
#[test]
fn maugis_pull_off_goes_from_dmt_to_jkr_as_lambda_grows() {
    // λ = 5: c - a = 0.86 cells of h = 0.033 at the pull-off force (the edge is resolved
    // within a cell; on 64² of ±1.6 and ±1.8 it was 0.9 % and 1.3 % off, either side).
    let cases = [
        (0.1, 48, 4.5, 1.0, 4),
        (0.3, 64, 2.8, 1.2, 6),
        (1.0, 64, 2.2, 1.0, 10),
        (3.0, 80, 1.8, 0.5, 5),
        (5.0, 96, 1.6, 0.3, 3),
    ];
    let mut measured: Vec<f64> = Vec::new();
    for (lambda, cells, half, delta_max, steps) in cases {
        let e = maugis_errors(lambda, cells, half, delta_max, steps);
        assert!((e.measured / e.exact - 1.0).abs() < 0.02, "λ = {lambda}: {} vs {}", e.measured, e.exact);
        if let Some(&last) = measured.last() {
            assert!(e.measured > last, "λ = {lambda}: {} after {last}", e.measured);
        }
        measured.push(e.measured);
    }
    let (dmt, jkr) = (measured[0] / -2.0 - 1.0, measured[4] / -1.5 - 1.0);
    assert!(dmt.abs() < 0.04, "λ = 0.1 against DMT: {dmt}");
    assert!(jkr.abs() < 0.015, "λ = 5 against JKR: {jkr}");
}

fn rough(n: usize, length: f64, rq: f64) -> HeightMap {
    let p = SpectralParams {
        hurst: 0.8,
        length,
        rolloff: length / 4.0,
        cutoff: length / 8.0,
        amplitude: SpectralAmplitude::Rq(rq),
        seed: 5,
    };
    HeightMap::generate(&SurfaceKind::Spectral(p), n).unwrap()
}

/// Every `k`-th sample of a height map (the same surface on a coarser grid of its convention).
fn coarsen(map: &HeightMap, k: usize) -> HeightMap {
    let n = map.intervals() / k + (map.n - map.intervals());
    let mut z = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            z.push(map.z[i * k * map.n + j * k]);
        }
    }
    let mut out = map.clone();
    out.n = n;
    out.z = z;
    out.source = None;
    out
}

fn case(map: HeightMap, delta_max: f64, steps: usize) -> ContactCase {
    ContactCase {
        surface: map,
        space: Space::ThreeD,
        mesh: MeshSpec::default(),
        material: Material::Elastic { young: 1e6 * (1.0 - 0.09), poisson: 0.3 },
        delta_max,
        steps,
    }
}

#[test]
fn zero_work_is_the_non_adhesive_solver_to_the_last_digit() {
    let c = case(rough(32, 1e-3, 1e-6), 2e-6, 5);
    let plain = BemSolver::default().solve_detailed(&c, None).unwrap();
    for law in [AdhesionLaw::Maugis { work: 0.0, stress: 1e3 }, AdhesionLaw::Exponential { work: 0.0, range: 1e-7 }] {
        let opts = BemOptions { adhesion: Some(law), retract: true, ..BemOptions::default() };
        let adh = BemSolver::new(opts).solve_detailed(&c, None).unwrap();
        let sw = adh.sweep.as_ref().unwrap();
        let approach: Vec<_> =
            sw.steps.iter().filter(|s| s.branch == Branch::Approach && s.report.delta > 0.0).collect();
        assert_eq!(approach.len(), plain.steps.len());
        for (a, p) in approach.iter().zip(&plain.steps) {
            assert_eq!(a.report.delta.to_bits(), p.delta.to_bits());
            assert_eq!(a.report.force.to_bits(), p.force.to_bits(), "{law:?} at δ = {}", p.delta);
            assert_eq!(a.report.contact_points, p.contact_points);
        }
        assert_eq!(adh.pressure, plain.pressure);
        // Without adhesion the loop has no hysteresis beyond the solver's tolerance.
        let top = plain.steps.last().unwrap().force * 2e-6;
        assert!(sw.hysteresis_energy.unwrap().abs() < 1e-8 * top, "{:?}", sw.hysteresis_energy);
        assert!(sw.pull_off_force.unwrap() >= 0.0);
    }
}

/// The exponential law on a periodic rough surface, L = 1 mm, Rq = 1 µm, E* = 1 MPa:
/// w = 1e-3 J/m², ρ = 0.2 µm (ℓ = E* ρ²/w = 40 µm, 1.3 cells of the coarsest grid).
/// (Measured: the pull-off force -4.808e-5, -4.955e-5, -4.964e-5 N on 32², 64², 128².) This
/// case stalled at an outer residual of 1e-9 with the CG without restarts until the outer
/// iteration took the contact cells' tension as σ(0) and tightened its inner tolerance
/// (src/bem/adhesive.rs).
#[test]
fn rough_loop_closes_and_its_pull_off_force_converges_over_three_grids() {
    let fine = rough(128, 1e-3, 1e-6);
    let law = AdhesionLaw::Exponential { work: 1e-3, range: 2e-7 };
    let mut energies = Vec::new();
    for k in [4, 2, 1] {
        let c = case(coarsen(&fine, k), 1.5e-6, 6);
        let opts = BemOptions { adhesion: Some(law), retract: true, tolerance: 1e-10, ..BemOptions::default() };
        let r = BemSolver::new(opts).solve_detailed(&c, None).unwrap();
        let sw = r.sweep.unwrap();
        check_loop(&sw);
        let pull = sw.pull_off_force.unwrap();
        assert!(pull < 0.0, "{pull}");
        eprintln!(
            "grid {}: {} states, W_h = {:e} J, pull-off {pull:e} N, {} jump-in and {} pull-off events",
            c.surface.intervals(),
            sw.steps.len(),
            sw.hysteresis_energy.unwrap(),
            sw.jump_in.len(),
            sw.pull_off.len()
        );
        // This law leaves the rough loop without bistable patches: W_h is round-off here.
        assert!(sw.hysteresis_energy.unwrap().abs() < 1e-8 * pull.abs() * 1.5e-6, "{:?}", sw.hysteresis_energy);
        energies.push(pull);
    }
    let (d1, d2) = ((energies[1] - energies[0]).abs(), (energies[2] - energies[1]).abs());
    eprintln!("pull-off force differences {d1:e}, {d2:e}");
    assert!(d2 < d1, "not converging: {energies:?}");
    assert!(d2 < 0.1 * energies[2].abs(), "{energies:?}");
}

/// A longer-ranged, stronger law on the same surface, w = 0.05 J/m², ρ = 2 µm (ℓ = 80 µm,
/// 1.3 cells of the coarsest grid): patches snap in and off, the loop has an area, and that
/// hysteresis energy converges under grid refinement over 16², 32², 64². Measured (dev
/// profile): W_h = 1.330e-9, 4.507e-10, 4.765e-10 J, successive differences 8.8e-10 then
/// 2.6e-11.
#[test]
fn rough_hysteresis_energy_converges_over_three_grids() {
    let fine = rough(128, 1e-3, 1e-6);
    let law = AdhesionLaw::Exponential { work: 0.05, range: 2e-6 };
    let mut energies = Vec::new();
    for k in [8, 4, 2] {
        let c = case(coarsen(&fine, k), 1.5e-6, 6);
        let opts = BemOptions { adhesion: Some(law), retract: true, tolerance: 1e-10, ..BemOptions::default() };
        let r = BemSolver::new(opts).solve_detailed(&c, None).unwrap();
        let sw = r.sweep.unwrap();
        check_loop(&sw);
        let (wh, pull) = (sw.hysteresis_energy.unwrap(), sw.pull_off_force.unwrap());
        eprintln!(
            "grid {}: {} states, W_h = {wh:e} J, pull-off {pull:e} N, {} jump-in and {} pull-off events",
            c.surface.intervals(),
            sw.steps.len(),
            sw.jump_in.len(),
            sw.pull_off.len()
        );
        // A loop with an area: far above the round-off bound of the test above.
        assert!(wh > 1e-3 * pull.abs() * 1.5e-6, "W_h {wh:e}, pull-off {pull:e}");
        energies.push(wh);
    }
    let (d1, d2) = ((energies[1] - energies[0]).abs(), (energies[2] - energies[1]).abs());
    eprintln!("hysteresis energy differences {d1:e}, {d2:e}");
    assert!(d2 < 0.5 * d1, "not converging: {energies:?}");
    assert!(d2 < 0.1 * energies[2], "{energies:?}");
}

fn roughcontact(args: &[&str], out: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_roughcontact")).args(args).arg("-o").arg(out).output().unwrap()
}

#[test]
fn static_adhesive_retract_writes_the_contract_columns_and_keys() {
    let dir = tempfile::tempdir().unwrap();
    let o = roughcontact(
        &[
            "static",
            "--solver",
            "bem",
            "--space",
            "3d",
            "--grid",
            "33",
            "--delta-max",
            "2e-9",
            "--steps",
            "4",
            "--adhesion",
            "exponential",
            "--work",
            "0.02",
            "--range",
            "2e-10",
            "--retract",
            "--json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["pull_off_force"].as_f64().unwrap() < 0.0, "{}", v["pull_off_force"]);
    assert!(v["hysteresis_energy"].as_f64().unwrap() >= 0.0);
    for key in ["jump_in", "pull_off"] {
        let e = &v[key][0];
        assert!(e["delta"].as_f64().is_some() && e["force"].as_f64().is_some(), "{key}: {v}");
    }
    let csv = std::fs::read_to_string(dir.path().join("force.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("delta,force,delta_star,force_star,contact_nodes,contact_area"), "{header}");
    assert!(header.ends_with(",branch,attractive_area"), "{header}");
    assert!(csv.lines().any(|l| l.contains(",retract,")) && csv.lines().nth(1).unwrap().contains(",approach,"));
    assert!(dir.path().join("pressure_pull_off.png").exists() && dir.path().join("force_loop.svg").exists());
}

#[test]
fn bad_adhesion_input_gives_one_line_errors() {
    let base = ["static", "--solver", "bem", "--space", "3d", "--grid", "33", "--delta-max", "2e-9", "--steps", "2"];
    let cases: [(&[&str], &[&str]); 5] = [
        (&["--adhesion", "maugis", "--work", "-1", "--stress", "1e6"], &["work", "-1"]),
        (&["--adhesion", "exponential", "--work", "0.1", "--range", "0"], &["range", "0"]),
        (&["--adhesion", "exponential", "--work", "0.02", "--range", "1e-11"], &["range", "cannot resolve"]),
        (&["--adhesion", "maugis", "--work", "0.1"], &["--stress"]),
        (&["--work", "0.1"], &["--adhesion"]),
    ];
    for (extra, words) in cases {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        let o = roughcontact(&args, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{extra:?}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.starts_with("error:"), "{err}");
        for w in words {
            assert!(err.contains(w), "{extra:?}: {err}");
        }
        assert!(!out.join("force.csv").exists());
    }
    // An FE solver has no adhesive law.
    let dir = tempfile::tempdir().unwrap();
    let o = roughcontact(
        &["static", "--grid", "8", "--delta-max", "1e-9", "--adhesion", "maugis", "--work", "0.1", "--stress", "1e6"],
        &dir.path().join("o"),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success()
            && err.trim().lines().count() == 1
            && err.contains("--adhesion is not used by the builtin solver"),
        "{err}"
    );
}

/// The exponential law against Tamaas's `PolonskyKeerRey` with `ExponentialAdhesionFunctional`
/// on the same 64² periodic array, in Tamaas's scaled units (L = 1, E* = 1): force and contact
/// area along the approach.
#[test]
fn exponential_law_agrees_with_tamaas_on_a_periodic_array() {
    let Some(python) = common::tamaas_python() else { return };
    let map = rough(64, 1.0, 1e-2);
    let n = map.intervals();
    let mut z = Vec::with_capacity(n * n);
    for i in 0..n {
        z.extend_from_slice(&map.z[i * map.n..i * map.n + n]);
    }
    let (w, rho) = (2e-5, 2e-3);
    let law = AdhesionLaw::Exponential { work: w, range: rho };
    let h = 1.0 / n as f64;
    law.validate_on(1.0, h).unwrap();
    let mut problem = Problem::new(&z, n, n, (h, h), Boundary::Periodic, 1.0, 1.0).unwrap();
    let s = sweep(&mut problem, &law, 0.01, 8, false, &settings(1e-12)).unwrap();
    let deltas: Vec<f64> = s.steps.iter().map(|st| st.report.delta).collect();
    let set = TamaasAdhesiveSettings {
        length: 1.0,
        e_star: 1.0,
        tolerance: 1e-10,
        max_iter: 5000,
        timeout: std::time::Duration::from_secs(1800),
    };
    let rows = adhesive_sweep(&python, &z, n, &law, &deltas, &set).unwrap().states;
    assert_eq!(rows.len(), s.steps.len());
    let scale = s.steps.iter().map(|st| st.report.force.abs()).fold(0.0, f64::max);
    let (mut df, mut da) = (0.0f64, 0.0f64);
    let mut unconverged = 0;
    for (st, t) in s.steps.iter().zip(&rows) {
        assert_eq!(t.delta, st.report.delta);
        let (force, cells) = (t.force, t.contact_cells);
        if !t.converged() {
            // Tamaas's own error above its tolerance: not a reference there (counted, said).
            unconverged += 1;
            eprintln!("δ {:e}: Tamaas did not converge (error {:e}), not compared", st.report.delta, t.error);
            continue;
        }
        df = df.max((st.report.force - force).abs() / scale);
        da = da.max((st.report.contact_points as f64 - cells as f64).abs() / (n * n) as f64);
        eprintln!(
            "δ {:e}: P {:e} vs Tamaas {force:e}, contact {} vs {cells}",
            st.report.delta, st.report.force, st.report.contact_points
        );
    }
    eprintln!("largest force difference {df:e} of max |P|, contact area {da:e} of A0; {unconverged} of {} states without a converged Tamaas answer", rows.len());
    // Out of contact Tamaas's error measure does not fall (it is relative to a vanishing
    // pressure); in contact it converges and is compared.
    assert!(2 * unconverged <= rows.len(), "Tamaas converged on too few states");
    assert!(df < 1e-4 && da < 1e-4, "force {df:e}, area {da:e}");
}
