//! Study files: the thesis fixture parses; bad files get errors naming the key and the line;
//! a small study runs end to end (Winkler solver: seconds), writes its tables and figures, and
//! a rerun reuses every stage.

use roughcontact::study::StudyConfig;
use std::path::Path;
use std::process::Command;

const GOOD: &str = r#"[study]
name = "small"

[[surface]]
name = "D2.4"
dimension = 2.4
roughness = 1.36e-11
grid = 16

[[surface]]
name = "D2.6"
dimension = 2.6
roughness = 1.36e-11
grid = 16

[[material]]
name = "elastic"
kind = "elastic"
young = 200e9
poisson = 0.3

[[case]]
name = "D2.4"
surface = "D2.4"
material = "elastic"
tables = ["2.1", "3.1"]
thesis_k = 2.7927
thesis_n = 1.5372
thesis_u_max = 0.8325

[[case]]
name = "D2.6"
surface = "D2.6"
material = "elastic"
tables = ["2.1", "3.1"]
thesis_k = 1.5275
thesis_n = 1.1421
thesis_u_max = 0.9484

[static]
solver = "winkler"
space = "3d"
steps = 20
delta_max = 1e-8
"#;

/// Parse `text` and return the error message (the test fails if it parses).
fn error_of(text: &str) -> String {
    match StudyConfig::parse(text, Path::new("bad.toml")) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle in text") + 1
}

#[test]
fn the_thesis_fixture_parses() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/thesis.toml");
    let cfg = StudyConfig::read(&path).unwrap();
    // Tables 2.1 (7 rows) and 2.2 (8 rows, the elastic one shared): 14 cases.
    assert_eq!(cfg.case.len(), 14);
    assert_eq!(cfg.case.iter().filter(|c| c.tables.iter().any(|t| t == "2.1")).count(), 7);
    assert_eq!(cfg.case.iter().filter(|c| c.tables.iter().any(|t| t == "2.2")).count(), 8);
    StudyConfig::parse(GOOD, Path::new("good.toml")).unwrap();
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let text = GOOD.replace(
        "roughness = 1.36e-11\ngrid = 16\n\n[[surface]]",
        "roughness = 1.36e-11\ngrid = 16\nroughnes = 3\n\n[[surface]]",
    );
    let e = error_of(&text);
    assert!(e.contains("roughnes") && e.contains(&format!("bad.toml:{}", line_of(&text, "roughnes = 3"))), "{e}");
}

#[test]
fn wrong_type_is_named_with_its_line() {
    let text = GOOD.replace("steps = 20", "steps = \"twenty\"");
    let e = error_of(&text);
    assert!(e.contains("steps") && e.contains(&format!("bad.toml:{}", line_of(&text, "twenty"))), "{e}");
}

#[test]
fn missing_values_are_named_with_their_line() {
    // A required key of the file format.
    let text = GOOD.replace("delta_max = 1e-8\n", "");
    let e = error_of(&text);
    assert!(e.contains("delta_max") && e.contains(&format!("bad.toml:{}", line_of(&text, "[static]"))), "{e}");
    // A value required by the surface kind.
    let text = GOOD.replacen("dimension = 2.4\n", "", 1);
    let e = error_of(&text);
    assert!(e.contains("dimension") && e.contains(&format!("bad.toml:{}", line_of(&text, "[[surface]]"))), "{e}");
}

#[test]
fn out_of_range_parameters_are_named_with_their_line() {
    let text = GOOD.replace("dimension = 2.6", "dimension = 3.6");
    let e = error_of(&text);
    assert!(
        e.contains("surface[1].dimension")
            && e.contains("3.6")
            && e.contains(&format!("bad.toml:{}", line_of(&text, "3.6"))),
        "{e}"
    );
    let text = GOOD.replace("poisson = 0.3", "poisson = 0.7");
    let e = error_of(&text);
    assert!(e.contains("material[0].poisson") && e.contains(&format!("bad.toml:{}", line_of(&text, "0.7"))), "{e}");
    let text = GOOD.replace("delta_max = 1e-8", "delta_max = -1e-8");
    let e = error_of(&text);
    assert!(e.contains("static.delta_max") && e.contains(&format!("bad.toml:{}", line_of(&text, "-1e-8"))), "{e}");
    let text = GOOD.replacen("surface = \"D2.6\"", "surface = \"D9\"", 1);
    let e = error_of(&text);
    assert!(e.contains("case[1].surface") && e.contains(&format!("bad.toml:{}", line_of(&text, "D9"))), "{e}");
}

#[test]
fn a_small_study_runs_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("small.toml");
    std::fs::write(&cfg, GOOD).unwrap();
    let out = dir.path().join("out");
    let run = || {
        let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
            .args(["study", cfg.to_str().unwrap(), "-o", out.to_str().unwrap(), "--json", "--seeds", "2"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let first = run();
    // 2 surfaces × 2 seeds + 2 cases × 2 seeds stages.
    assert_eq!(first["stages_computed"], 8);
    assert_eq!(first["stages_reused"], 0);
    let second = run();
    assert_eq!(second["stages_computed"], 0);
    assert_eq!(second["stages_reused"], 8);
    // The Winkler estimate has P ∝ Σ (δ - g_i)_+: the local exponent starts at 1 (one column)
    // and rises; every n must be >= 1 (less 0.05 for the finite-difference n_loc).
    for c in first["cases"].as_array().unwrap() {
        assert!(c["n"].as_f64().unwrap() >= 0.95, "{c}");
        assert!(c["n_std"].as_f64().unwrap() >= 0.0);
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in
        ["Table 2.1", "Table 3.1", "thesis n", "1.5372", "figures/nloc_2_1.svg", "figures/contact_2_1.svg", "fit.svg"]
    {
        assert!(report.contains(needle), "report.md lacks {needle}");
    }
    for f in [
        "tables/table_2_1.csv",
        "tables/table_2_1.md",
        "tables/table_3_1.csv",
        "tables/fits.csv",
        "tables/ensemble.csv",
        "figures/force_2_1.svg",
        "figures/nloc_2_1.svg",
        "figures/contact_2_1.svg",
        "cases/D2.4-r0-fit.json",
        "cases/D2.4-r1-fit.json",
    ] {
        assert!(out.join(f).is_file(), "{f} not written");
    }
    // Table 3.1's "u_max from thesis n" reproduces the thesis's own column: (1.5372+1)^(1/1.5372) - 1 = 0.8325.
    let t31 = std::fs::read_to_string(out.join("tables/table_3_1.csv")).unwrap();
    assert!(t31.lines().any(|l| l.starts_with("D2.4,") && l.ends_with(",0.8325,0.8325")), "{t31}");
}
