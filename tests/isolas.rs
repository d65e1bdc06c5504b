//! `frc --isolas`: detached branches from the (Ω, F̂) map, or "none" with the reason. The
//! thesis case (n = 1.5372, ζ = 0.05, Model I) has a single hardening/softening primary
//! resonance: at F̂ = 0.2 (above the cusp, F̂ ≈ 0.142) the map's fold curve crosses F̂ = 0.2 at
//! exactly the two folds of the main FRC, so no isola exists in the range.

use std::process::Command;

#[test]
fn frc_isolas_reports_none_on_the_thesis_case_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["frc", "--exponent", "1.5372", "--damping", "0.05", "--force", "0.2"])
        .args(["--omega-min", "0.5", "--omega-max", "1.5", "--isolas", "--isola-force-max", "0.3", "--json"])
        .args(["-o", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = &v["isolas"];
    assert_eq!(s["isolas"].as_array().unwrap().len(), 0, "{s}");
    // The map's fold points at F̂ = 0.2 are the main curve's two folds (matched within
    // |ΔΩ| ≤ 1e-4, relative amplitude 1e-3: the map traces the same folds as frc).
    assert_eq!(v["folds"].as_array().unwrap().len(), 2);
    assert_eq!(s["map_fold_points"], 2);
    assert_eq!(s["on_main_curve"], 2);
    let note = s["note"].as_str().unwrap();
    assert!(note.contains("no isola") && note.contains("all folds of the main curve"), "{note}");
}
