//! The study file's `[map]` section: out-of-range values are one error naming file, line and key.

use roughcontact::study::StudyConfig;
use std::path::Path;

#[test]
fn map_section_errors_name_the_line_and_key() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/thesis.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let cfg = StudyConfig::parse(&text, Path::new(path)).unwrap();
    let m = cfg.map.as_ref().unwrap();
    assert_eq!(m.quick_cases.as_deref(), Some(&["D2.4".to_string()][..]));
    let start = text.find("[map]").unwrap();
    for (from, to, key) in [
        ("tolerance = 0.01", "tolerance = -1.0", "map.tolerance"),
        ("quick_force = [0.05, 0.3]", "quick_force = [0.3, 0.05]", "map.quick_force"),
        ("quick_cases = [\"D2.4\"]", "quick_cases = [\"nope\"]", "map.quick_cases"),
    ] {
        let bad = format!("{}{}", &text[..start], text[start..].replacen(from, to, 1));
        let line = bad[..start].lines().count() + bad[start..].lines().position(|l| l.starts_with(to)).unwrap() + 1;
        let e = StudyConfig::parse(&bad, Path::new(path)).unwrap_err().to_string();
        assert!(e.contains(key) && e.contains(&format!(":{line}")), "{e} (want {key} at line {line})");
    }
}
