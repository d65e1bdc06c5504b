//! `roughcontact bench --quick`: the report is produced and internally consistent (error falls
//! as work grows within every method; every row has finite numbers). Timings are not asserted.

use std::process::Command;

#[test]
fn quick_bench_report_is_consistent() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["bench", "--quick", "--json", "-o", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["cores"].as_u64().unwrap() >= 1);
    let rows = v["rows"].as_array().unwrap();
    assert!(rows.len() >= 15, "{} rows", rows.len());
    for r in rows {
        for key in ["case", "method", "parameter", "error", "seconds"] {
            assert!(r.get(key).is_some(), "row without {key}: {r}");
        }
        let e = r["error"].as_f64().unwrap();
        assert!(e.is_finite() && e >= 0.0, "{r}");
        assert!(r["seconds"].as_f64().unwrap() >= 0.0);
    }
    // Every section contributed rows.
    for method in ["separable plane waves", "dopri5", "continuation", "builtin-3d-hex8"] {
        assert!(rows.iter().any(|r| r["method"].as_str().unwrap().starts_with(method)), "no {method} rows");
    }
    assert_eq!(v["inconsistent"].as_array().unwrap().len(), 0, "error does not fall with work: {}", v["inconsistent"]);
    let md = std::fs::read_to_string(dir.path().join("bench.md")).unwrap();
    assert!(md.contains("| case | method |") && md.contains("cores"));
    let csv = std::fs::read_to_string(dir.path().join("bench.csv")).unwrap();
    assert_eq!(csv.lines().count(), rows.len() + 1);
    for p in v["plots"].as_array().unwrap() {
        assert!(std::fs::read_to_string(p.as_str().unwrap()).unwrap().contains("<svg"));
    }
}
