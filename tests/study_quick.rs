//! `roughcontact study fixtures/thesis.toml --quick` (what CI runs): the whole pipeline with
//! the built-in FE solver at reduced resolution; the report holds the thesis tables with the
//! thesis's values beside ours, and every figure and table it links exists.

use std::process::Command;

#[test]
fn quick_thesis_study_writes_tables_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let fixture = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/thesis.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["study", fixture, "--quick", "-o", out.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cases"].as_array().unwrap().len(), 14);
    assert_eq!(v["solver"], "builtin");
    for c in v["cases"].as_array().unwrap() {
        let n = c["n"].as_f64().unwrap();
        assert!(n.is_finite() && n > 0.0, "{c}");
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    // Thesis values printed beside ours: Table 2.1 (D = 2.4: n = 1.5372), Table 2.2 (E_t = 10 GPa,
    // Y = 250 MPa: k = 0.06957), Table 3.1 (u_max = 0.8325).
    for needle in [
        "Table 2.1",
        "Table 2.2",
        "Table 3.1",
        "1.5372",
        "0.06957",
        "0.8325",
        "Model I",
        "Model II",
        "Phase portraits",
        "n_loc",
    ] {
        assert!(report.contains(needle), "report.md lacks '{needle}'");
    }
    // Every linked figure and table exists.
    let mut links = 0;
    for part in report.split("](").skip(1) {
        let target = &part[..part.find(')').unwrap()];
        assert!(out.join(target).is_file(), "report links missing {target}");
        links += 1;
    }
    assert!(links > 30, "only {links} links");
    // Issue 9 on a built-in FE curve of a rough surface: the fit JSON carries the window, n_loc,
    // the piecewise law and the warnings, and the figure shows n_loc beside the log-log fit.
    let fit: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("cases/D2.4-r0-fit.json")).unwrap()).unwrap();
    for key in ["window", "local_exponent", "segments", "warnings", "k", "n", "k_ci", "n_ci", "r2"] {
        assert!(fit.get(key).is_some(), "fit.json lacks {key}");
    }
    // n_loc at every usable step, at least the window's.
    assert!(fit["local_exponent"].as_array().unwrap().len() >= fit["residuals"].as_array().unwrap().len());
    assert_eq!(fit["segments"].as_array().unwrap().len(), 2);
    assert!(std::fs::read_to_string(out.join("cases/D2.4-r0-fit.svg")).unwrap().contains("local exponent"));
    for f in [
        "figures/nloc_2_1.svg",
        "figures/contact_2_2.svg",
        "figures/free_2_1.svg",
        "figures/phase.svg",
        "tables/table_2_2.csv",
        "tables/frc_model1.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
}
