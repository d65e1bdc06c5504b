//! Round trips are identities: `surface FLAGS -o D --format F`, then `static --surface D/FILE`
//! gives the force curve of `static FLAGS`, bit for bit, for every surface kind, every height
//! format the tool writes (csv, x3p, matrix, xyz; gsf stores float32 heights, so its curve is
//! the generator's to float32 precision) and the built-in FE, bem periodic, bem free and
//! Tamaas (skipped without its Python, see tests/common). And the case with default
//! flags: `surface --ridges 10 --grid 50 -o S`, then `static --surface S/surface.csv --space
//! 3d --delta-max 1e-8 --steps 10` gives 1.919e-4 N at 10 nm, the generator's own answer.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roughcontact"))
}

/// Run `static` with `args` into `out`; its force.csv rows (delta, force, ...) as numbers.
fn force_curve(args: &[&str], out: &Path) -> Vec<Vec<f64>> {
    let o = bin().arg("static").args(args).args(["--json", "-o"]).arg(out).output().unwrap();
    assert!(o.status.success(), "static {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("force.csv")).unwrap();
    text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect()
}

fn files(dir: &Path) -> Vec<(&'static str, PathBuf)> {
    ["surface.csv", "surface.x3p", "surface.gsf", "surface.txt", "surface.xyz"]
        .iter()
        .map(|f| (*f, dir.join(f)))
        .collect()
}

/// The solvers: static flags, and whether the kind can go to it.
fn solvers(python: Option<&PathBuf>) -> Vec<(String, Vec<String>)> {
    let mut v = vec![
        ("builtin".to_string(), vec!["--solver".to_string(), "builtin".to_string()]),
        ("bem".into(), vec!["--solver".into(), "bem".into()]),
        ("bem-free".into(), vec!["--solver".into(), "bem".into(), "--boundary".into(), "free".into()]),
    ];
    if let Some(p) = python {
        v.push(("tamaas".into(), vec!["--solver".into(), "tamaas".into(), "--python".into(), p.display().to_string()]));
    }
    v
}

#[test]
fn every_kind_format_and_solver_round_trips_bit_for_bit() {
    let python = common::tamaas_python();
    let dir = tempfile::tempdir().unwrap();
    let kinds: [(&str, Vec<&str>, &str); 4] = [
        ("wm", vec!["--ridges", "10", "--grid", "16", "--seed", "3"], "2e-9"),
        ("paraboloid", vec!["--kind", "paraboloid", "--grid", "17"], "2e-9"),
        ("flat", vec!["--kind", "flat", "--grid", "9"], "1e-9"),
        ("spectral", vec!["--kind", "spectral", "--hurst", "0.7", "--grid", "16", "--seed", "4"], "1e-9"),
    ];
    for (kind, flags, delta) in &kinds {
        let d = dir.path().join(kind);
        let o = bin()
            .arg("surface")
            .args(flags)
            .args(["--format", "csv,x3p,gsf,matrix,xyz", "--json", "-o"])
            .arg(&d)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let case = ["--space", "3d", "--delta-max", delta, "--steps", "2"];
        for (solver, sflags) in solvers(python.as_ref()) {
            // A flat top is in full contact at first touch: the periodic half-space refuses any δ.
            if *kind == "flat" && (solver == "bem" || solver == "tamaas") {
                continue;
            }
            let sflags: Vec<&str> = sflags.iter().map(String::as_str).collect();
            let gen_args: Vec<&str> = flags.iter().copied().chain(case).chain(sflags.iter().copied()).collect();
            let want = force_curve(&gen_args, &dir.path().join(format!("{kind}-{solver}-gen")));
            assert!(want.last().unwrap()[1] > 0.0, "{kind} {solver}: no force");
            for (name, file) in files(&d) {
                let f = file.to_str().unwrap();
                let args: Vec<&str> = ["--surface", f].into_iter().chain(case).chain(sflags.iter().copied()).collect();
                let got = force_curve(&args, &dir.path().join(format!("{kind}-{solver}-{name}")));
                assert_eq!(got.len(), want.len(), "{kind} {solver} {name}");
                for (a, b) in got.iter().zip(&want) {
                    for (x, y) in a.iter().zip(b) {
                        if name == "surface.gsf" {
                            // float32 heights: a relative 2^-24 of the relief, through the force.
                            assert!(
                                (x - y).abs() <= 1e-5 * y.abs().max(1e-300),
                                "{kind} {solver} {name}: {x:e} vs {y:e}"
                            );
                        } else {
                            assert_eq!(x.to_bits(), y.to_bits(), "{kind} {solver} {name}: {x:e} vs {y:e}");
                        }
                    }
                }
            }
        }
    }
}

/// Issue 25, item 2: the tool's own W-M surface through a file is solved as it is (no plane
/// removed by default): 1.919e-4 N at δ = 10 nm, as `static --ridges 10 --grid 50`.
#[test]
fn the_tools_own_surface_file_gives_the_generators_force() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("S");
    let o = bin().args(["surface", "--ridges", "10", "--grid", "50", "--json", "-o"]).arg(&s).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let case = ["--space", "3d", "--delta-max", "1e-8", "--steps", "10"];
    let csv = s.join("surface.csv");
    let from_file: Vec<&str> = ["--surface", csv.to_str().unwrap()].into_iter().chain(case).collect();
    let got = force_curve(&from_file, &dir.path().join("file"));
    let gen: Vec<&str> = ["--ridges", "10", "--grid", "50"].into_iter().chain(case).collect();
    let want = force_curve(&gen, &dir.path().join("gen"));
    assert_eq!(got, want);
    let last = got.last().unwrap();
    assert_eq!(last[0], 1e-8);
    assert!((last[1] / 1.919e-4 - 1.0).abs() < 5e-4, "P(10 nm) = {:e} N", last[1]);
}
