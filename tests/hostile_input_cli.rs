//! Hostile input, round two (issue 28): the readers, the statistics, the surface generator,
//! `map` and `frc`, the fit window, a study's map stage. Each bad input ends in one `error:`
//! line naming the field or flag with its value in short form (exit 1, nothing written), or
//! in a correct result; never a panic, a hang or an allocation abort.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run_in(out: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roughcontact")).args(args).arg("-o").arg(out).output().unwrap()
}

/// The one-line error of a refused command, after checking it wrote nothing.
fn refused(args: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = run_in(&out, args);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(), "{args:?} wrote files");
    // No number in its 309-digit plain form.
    assert!(!err.contains("0000000000000000"), "{args:?}: {err}");
    err
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// An X3P archive with this main.xml's sizes and increments and the given point data.
fn x3p(sx: &str, sy: &str, inc: &str, data: &[u8]) -> Vec<u8> {
    let xml = format!(
        "<?xml version=\"1.0\"?><p:ISO5436_2 xmlns:p=\"x\"><Record1><Axes>\
         <CX><AxisType>I</AxisType><Increment>{inc}</Increment></CX>\
         <CY><AxisType>I</AxisType><Increment>{inc}</Increment></CY>\
         <CZ><AxisType>A</AxisType><DataType>D</DataType></CZ></Axes></Record1>\
         <Record3><MatrixDimension><SizeX>{sx}</SizeX><SizeY>{sy}</SizeY><SizeZ>1</SizeZ></MatrixDimension>\
         <DataLink><PointDataLink>bindata/data.bin</PointDataLink></DataLink></Record3></p:ISO5436_2>"
    );
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("main.xml", opts).unwrap();
    zip.write_all(xml.as_bytes()).unwrap();
    zip.start_file("bindata/data.bin", opts).unwrap();
    zip.write_all(data).unwrap();
    zip.finish().unwrap().into_inner()
}

fn heights(n: usize) -> Vec<u8> {
    (0..n).flat_map(|k| ((k as f64 * 0.37).sin() * 1e-6).to_le_bytes()).collect()
}

#[test]
fn readers_refuse_sizes_that_overflow_or_exceed_the_budget() {
    let d = tempfile::tempdir().unwrap();
    // 2^32 x 2^32 points wrap to 0 in 64-bit arithmetic: an empty data member must not pass.
    let f = write(d.path(), "wrap.x3p", &x3p("4294967296", "4294967296", "1e-6", &[]));
    let e = refused(&["analyse", f.to_str().unwrap()]);
    assert!(e.contains("overflows") || e.contains("memory limit"), "{e}");
    // A data member that inflates to 64 MiB of zeros, read with --max-memory 8M.
    let big = x3p("2896", "2896", "1e-6", &vec![0u8; 2896 * 2896 * 8]);
    assert!(big.len() < 1 << 20, "the test member compresses: {}", big.len());
    let f = write(d.path(), "bomb.x3p", &big);
    let e = refused(&["--max-memory", "8M", "analyse", f.to_str().unwrap()]);
    assert!(e.contains("memory limit") && e.contains("--max-memory"), "{e}");
    // Declared 4 x 4, holding 5 x 5 (inflated) or 3 x 3 (truncated).
    for k in [25, 9] {
        let f = write(d.path(), &format!("m{k}.x3p"), &x3p("4", "4", "1e-6", &heights(k)));
        let e = refused(&["analyse", f.to_str().unwrap()]);
        assert!(e.contains("4 x 4") && e.contains("bindata/data.bin"), "{e}");
    }
    // The same archive with the right size is read.
    let f = write(d.path(), "ok.x3p", &x3p("4", "4", "1e-6", &heights(16)));
    let o = run_in(&d.path().join("ok"), &["analyse", f.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // `analyse --bins 1e9` is refused by the budget before anything is allocated.
    let e = refused(&["analyse", f.to_str().unwrap(), "--bins", "1000000000"]);
    assert!(e.contains("--max-memory"), "{e}");
}

#[test]
fn pixel_sizes_whose_squares_or_inverses_do_not_stay_finite_are_refused_where_they_enter() {
    let d = tempfile::tempdir().unwrap();
    for inc in ["1e308", "1e-320"] {
        let f = write(d.path(), &format!("i{inc}.x3p"), &x3p("4", "4", inc, &heights(16)));
        let e = refused(&["analyse", f.to_str().unwrap()]);
        assert!(e.contains("Increment") && e.contains(inc) && e.contains("pixel size"), "{e}");
        // GSF XReal over 4 points.
        let mut gsf =
            format!("Gwyddion Simple Field 1.0\nXRes = 4\nYRes = 4\nXReal = {inc}\nYReal = 1e-6\n").into_bytes();
        gsf.extend(std::iter::repeat_n(0u8, 4 - gsf.len() % 4));
        gsf.extend((0..16).flat_map(|k| (k as f32).to_le_bytes()));
        let f = write(d.path(), &format!("g{inc}.gsf"), &gsf);
        let e = refused(&["analyse", f.to_str().unwrap()]);
        assert!(e.contains("XReal") && e.contains("pixel size"), "{e}");
        // A matrix's '# Width:' line.
        let text = format!("# Width: {inc} m\n# Height: 1e-6 m\n1 2 3\n4 5 6\n7 8 9\n");
        let f = write(d.path(), &format!("w{inc}.txt"), text.as_bytes());
        let e = refused(&["analyse", f.to_str().unwrap()]);
        assert!(e.contains(":1:") && e.contains("Width"), "{e}");
        // --pixel-size.
        let f = write(d.path(), "plain.txt", b"1 2 3\n4 5 6\n7 8 9\n");
        let e = refused(&["analyse", f.to_str().unwrap(), "--pixel-size", inc]);
        assert!(e.contains("pixel-size") && e.contains(inc), "{e}");
    }
    // The smallest grid (2 x 2) at the extremes of the range is analysed without a panic.
    for s in ["1e-30", "1e29"] {
        let f = write(d.path(), "two.txt", b"1e-9 2e-9\n-3e-9 5e-9\n");
        let o = run_in(&d.path().join(format!("two{s}")), &["analyse", f.to_str().unwrap(), "--pixel-size", s]);
        assert!(o.status.success(), "{s}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn header_conflicts_and_infinite_heights_are_errors_naming_the_line() {
    let d = tempfile::tempdir().unwrap();
    let f = write(d.path(), "two.txt", b"# Width: 10 um\n# Height: 10 um\n# Width: 20 um\n1 2\n3 4\n");
    let e = refused(&["analyse", f.to_str().unwrap()]);
    assert!(e.contains(":3:") && e.contains("line 1") && e.contains("Width"), "{e}");
    // The same value twice is no conflict.
    let f = write(d.path(), "same.txt", b"# Width: 10 um\n# Height: 10 um\n# Width: 10 um\n1 2\n3 4\n");
    assert!(run_in(&d.path().join("same"), &["analyse", f.to_str().unwrap()]).status.success());
    for inf in ["inf", "-inf", "infinity"] {
        let f = write(d.path(), "inf.txt", format!("1 2\n3 {inf}\n").as_bytes());
        let e = refused(&["analyse", f.to_str().unwrap(), "--pixel-size", "1e-6"]);
        assert!(e.contains(":2:") && e.contains("finite") && e.contains("NaN"), "{e}");
    }
    let mut gsf = b"Gwyddion Simple Field 1.0\nXRes = 2\nYRes = 2\nXRes = 3\n".to_vec();
    gsf.extend(std::iter::repeat_n(0u8, 4 - gsf.len() % 4));
    let f = write(d.path(), "c.gsf", &gsf);
    let e = refused(&["analyse", f.to_str().unwrap()]);
    assert!(e.contains("line 4") && e.contains("XRes"), "{e}");
}

#[test]
fn only_regular_files_are_read_as_surfaces() {
    let d = tempfile::tempdir().unwrap();
    let fifo = d.path().join("fifo.txt");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for p in [fifo.to_str().unwrap(), "/dev/zero", d.path().to_str().unwrap()] {
        let e = refused(&["analyse", p, "--pixel-size", "1e-6"]);
        assert!(e.contains("not a regular file") && !e.contains("does not exist"), "{e}");
        let e = refused(&["static", "--surface", p, "--solver", "bem", "--steps", "2", "--delta-max", "1e-8"]);
        assert!(e.contains("not a regular file"), "{e}");
    }
}

#[test]
fn missing_points_beside_huge_heights_are_filled_or_refused_never_looped_on() {
    let d = tempfile::tempdir().unwrap();
    // Heights near the largest f64: refused at reading (|z| <= 1e30 m), no fill loop.
    let f = write(d.path(), "big.txt", b"1.7e308 NaN 1.7e308\nNaN NaN NaN\n1.7e308 NaN 1.7e308\n");
    let e = refused(&["analyse", f.to_str().unwrap(), "--pixel-size", "1e-6"]);
    assert!(e.contains("height") && e.contains("1.7e308"), "{e}");
    // At the top of the range the layered fill gives every missing point a finite value.
    let f = write(d.path(), "top.txt", b"1e30 NaN 1e30\nNaN NaN NaN\n-1e30 NaN 1e30\n");
    let o = run_in(&d.path().join("top"), &["analyse", f.to_str().unwrap(), "--pixel-size", "1e-6", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["missing_points"], 5);
    assert!(v["rq"].as_f64().is_some_and(|r| r.is_finite() && r > 0.0), "{v}");
}

#[test]
fn generated_surfaces_keep_their_rq_or_are_refused_naming_rq() {
    for rq in ["1e-300", "1e308", "1e-101"] {
        let e = refused(&["surface", "--kind", "spectral", "--rq", rq, "--grid", "9"]);
        assert!(e.contains(&format!("rq = {rq}")) && !e.contains("length"), "{e}");
    }
    // At the ends of the range the realised Rq is the one asked for (to rounding).
    let d = tempfile::tempdir().unwrap();
    for rq in [1e-100, 1e100, 1e-9] {
        let o = run_in(
            &d.path().join(format!("s{rq:e}")),
            &["surface", "--kind", "spectral", "--rq", &format!("{rq:e}"), "--grid", "9", "--json"],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let got = v["stats"]["rq"].as_f64().or(v["rq"].as_f64()).unwrap_or(f64::NAN);
        // The 9 x 9 grid repeats its first row and column, which the 8 x 8 period does not hold.
        assert!(got > 0.8 * rq && got < 1.2 * rq, "Rq {rq:e}: got {got:e} ({v})");
    }
}

#[test]
fn map_and_frc_with_degenerate_steps_bounds_and_damping_end_with_an_error() {
    let base = ["map", "--exponent", "1.5"];
    fn with<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [base, extra].concat()
    }
    for (extra, needle) in [
        (&["--damping", "0.05", "--taylor-lines", "100000000"][..], "map would need"),
        (&["--damping", "1e6"][..], "--max-work"),
        (&["--damping", "0.05", "--omega-min", "1e-300", "--omega-max", "2e-300"][..], "--max-work"),
        (&["--damping", "0.05", "--max-step", "1e-300"][..], "--max-step = 1e-300"),
        (&["--damping", "0.05", "--max-step", "1e-6"][..], "--max-step = 1e-6"),
        (&["--damping", "0.05", "--omega-max", "1e5"][..], "omega_max = 100000"),
    ] {
        let e = refused(&with(&base, extra));
        assert!(e.contains(needle), "{extra:?}: {e}");
    }
    // The seeding FRC fails: the map fails (no empty map reading "no fold").
    let e = refused(&with(&base, &["--damping", "0.05", "--force-max", "1e308", "--taylor-lines", "0"]));
    assert!(e.contains("seeding FRC at F̂ = 1e308"), "{e}");
    let frc = ["frc", "--exponent", "1.5", "--damping", "0.05"];
    let force = [&frc[..], &["--continue", "force", "--omega", "1.2"]].concat();
    let e = refused(&[&force[..], &["--force-max", "1e308"]].concat());
    assert!(e.contains("[0.01, 1e308]") && e.contains("--max-step"), "{e}");
    let e = refused(&[&force[..], &["--max-step", "1e-300"]].concat());
    assert!(e.contains("--max-step = 1e-300") && e.contains("smallest step"), "{e}");
    let e = refused(&[&frc[..], &["--force", "0.1", "--max-step", "1e-300"]].concat());
    assert!(e.contains("--max-step = 1e-300"), "{e}");
    let e = refused(&[&frc[..], &["--force", "0.1", "--omega-min", "1e-300", "--omega-max", "2e-300"]].concat());
    assert!(e.contains("--max-work"), "{e}");
}

#[test]
fn a_fit_window_wider_than_the_data_names_both() {
    let d = tempfile::tempdir().unwrap();
    let rows: String =
        (1..=20).map(|i| format!("{},{}\n", 1e-3 * i as f64, 2.0 * (1e-3 * i as f64).powf(1.5))).collect();
    let f = write(d.path(), "curve.csv", format!("delta_star,force_star\n{rows}").as_bytes());
    let e = refused(&["fit", f.to_str().unwrap(), "--window", "steps:1,1000000"]);
    assert!(e.contains("steps:1,1000000") && e.contains("1 to 20"), "{e}");
    let o = run_in(&d.path().join("ok"), &["fit", f.to_str().unwrap(), "--window", "steps:1,20"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The same for δ* bounds, at either end: both ranges are named.
    for w in ["delta:0.001,5", "delta:0.0001,0.01"] {
        let e = refused(&["fit", f.to_str().unwrap(), "--window", w]);
        assert!(e.contains(w) && e.contains("δ* = 1e-3 to 0.02"), "{e}");
    }
    let o = run_in(&d.path().join("ok2"), &["fit", f.to_str().unwrap(), "--window", "delta:2e-3,1.9e-2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn unknown_header_fields_are_errors_naming_the_line() {
    let d = tempfile::tempdir().unwrap();
    // A misspelt '# Width:' would otherwise leave the size to a default.
    let m = write(d.path(), "m.txt", b"# Channel: Height\n# Widht: 10 um\n# Height: 10 um\n1 2\n3 4\n");
    let e = refused(&["analyse", m.to_str().unwrap()]);
    assert!(e.contains("m.txt:2:") && e.contains("Widht") && e.contains("known: Channel, Width"), "{e}");
    // GSF: a misspelt XReal would fall back to 1.
    let mut g = b"Gwyddion Simple Field 1.0\nXRes = 2\nYRes = 2\nXReel = 1e-6\n".to_vec();
    g.resize(g.len().div_ceil(4) * 4 + if g.len().is_multiple_of(4) { 4 } else { 0 }, 0);
    g.extend((0..4).flat_map(|i| (i as f32).to_le_bytes()));
    let f = write(d.path(), "g.gsf", &g);
    let e = refused(&["analyse", f.to_str().unwrap()]);
    assert!(e.contains("header line 4") && e.contains("'XReel' is not a GSF field"), "{e}");
    // x y z: a header that does not name the three columns could swap a coordinate and z.
    let t = write(d.path(), "t.xyz", b"height,x,y\n0,0,0\n1,1e-6,0\n2,0,1e-6\n3,1e-6,1e-6\n");
    let e = refused(&["analyse", t.to_str().unwrap()]);
    assert!(e.contains("t.xyz:1:") && e.contains("does not name the x, y and z columns"), "{e}");
    // Named with units, in any order, it is read.
    let t = write(d.path(), "u.xyz", b"z(m) X [m] y(m)\n0 0 0\n1 1e-6 0\n2 0 1e-6\n3 1e-6 1e-6\n");
    let o = run_in(&d.path().join("ok"), &["analyse", t.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_study_whose_map_stage_failed_exits_non_zero_with_the_failure_in_the_report() {
    let d = tempfile::tempdir().unwrap();
    let toml = "[study]\nname = \"s\"\n\n[[surface]]\nname = \"a\"\ndimension = 2.4\nroughness = 1.36e-11\ngrid = 6\n\n\
[[material]]\nname = \"m\"\nkind = \"elastic\"\nyoung = 200e9\npoisson = 0.3\n\n\
[[case]]\nname = \"c\"\nsurface = \"a\"\nmaterial = \"m\"\n\n\
[static]\nsolver = \"winkler\"\nspace = \"2d\"\nsteps = 8\ndelta_max = 1e-8\n\n\
[map]\nomega = [0.5, 1.5]\nforce = [0.01, 1e308]\ndamping_ratio = 0.05\ntaylor_lines = 0\ncases = [\"c\"]\nquick = true\nquick_cases = [\"c\"]\nquick_omega = [0.7, 1.3]\nquick_force = [0.05, 1e308]\nquick_taylor_lines = 0\n";
    let f = write(d.path(), "s.toml", toml.as_bytes());
    let out = d.path().join("out");
    let o = run_in(&out, &["study", f.to_str().unwrap(), "--quick"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("map stage(s) failed") && err.contains("1e308"), "{err}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("**Failed:** map of case c"), "{report}");
    assert!(!report.contains("none in the box"), "{report}");
}
