//! A run's results as bytes: what "the same run, byte for byte" compares (the resumed, sharded
//! and SLURM studies against a single uninterrupted one).

use std::collections::BTreeMap;
use std::path::Path;

/// report.md and every file under `dir`'s result folders (`tables`, `cases`, `figures`), by
/// relative path, with its bytes.
pub fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    m.insert("report.md".to_string(), std::fs::read(dir.join("report.md")).unwrap());
    for sub in ["tables", "cases", "figures"] {
        let d = dir.join(sub);
        for e in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let p = e.unwrap().path();
            m.insert(format!("{sub}/{}", p.file_name().unwrap().to_string_lossy()), std::fs::read(&p).unwrap());
        }
    }
    m
}

/// The same files with the same bytes (`what` names the comparison in a failure).
pub fn assert_same(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>, what: &str) {
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "{what}: different files");
    for (k, v) in a {
        assert!(v == &b[k], "{what}: {k} differs");
    }
}
