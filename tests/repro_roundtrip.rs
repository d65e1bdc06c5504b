//! Issue 19: every number we store as text comes back with the same bits. JSON (serde_json with
//! `float_roundtrip`: shortest round-trip output, correctly rounded parsing), the CSV writer
//! (`{:e}`, shortest round-trip) with the readers we use on it (`fit::read_curve_csv`,
//! `HeightMap::read_csv`), the stage cache's types and fit.json. Random f64 over all bit
//! patterns, plus subnormals and the extremes ±MAX, ±MIN_POSITIVE, the smallest subnormal and
//! -0.0. JSON cannot carry NaN or ±inf (serde_json writes null): those are excluded from the
//! JSON properties and covered by the CSV ones.

use proptest::prelude::*;
use roughcontact::fe::{ForceCurve, ForcePoint};
use roughcontact::fit::{analyse, read_curve_csv, read_fit, FitOptions};
use roughcontact::report::{csv_string, OutputDir};
use roughcontact::surface::HeightMap;

const EXTREMES: [f64; 10] = [
    f64::MAX,
    -f64::MAX,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    2.225_073_858_507_201e-308, // the largest subnormal
    -0.0,
    0.0,
    2.500_000_000_000_000_5e-3, // issue 19's example
];

/// Any f64: all bit patterns, subnormals of either sign, or an extreme.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => any::<u64>().prop_map(f64::from_bits),
        2 => (any::<bool>(), 1u64..(1u64 << 52)).prop_map(|(neg, m)| f64::from_bits(m | ((neg as u64) << 63))),
        1 => proptest::sample::select(EXTREMES.to_vec()),
    ]
}

fn finite_f64() -> impl Strategy<Value = f64> {
    any_f64().prop_filter("JSON carries finite numbers", |v| v.is_finite())
}

fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn json_f64_round_trips(v in finite_f64()) {
        for text in [serde_json::to_string(&v).unwrap(), serde_json::to_string_pretty(&vec![v]).unwrap()] {
            let back: serde_json::Value = serde_json::from_str(&text).unwrap();
            let b = if back.is_array() { back[0].as_f64().unwrap() } else { back.as_f64().unwrap() };
            prop_assert!(same_bits(v, b), "{v:e} -> {text} -> {b:e}");
        }
        let o: Option<f64> = serde_json::from_str(&serde_json::to_string(&Some(v)).unwrap()).unwrap();
        prop_assert!(same_bits(v, o.unwrap()));
    }

    /// The static stage's stored type, as the stage cache writes and reads it.
    #[test]
    fn stored_force_curve_round_trips(d in finite_f64(), f in finite_f64(), a in finite_f64(), e in finite_f64()) {
        let curve = ForceCurve {
            solver: "x".into(),
            points: vec![ForcePoint { delta: d, force: f, contact_nodes: Some(3), contact_area: Some(a) }],
            length: e,
            nominal_area: d,
            e_star: f,
            dofs: 1,
            seconds: a,
            peak_memory_bytes: None,
        };
        let back: ForceCurve = serde_json::from_str(&serde_json::to_string(&curve).unwrap()).unwrap();
        let p = &back.points[0];
        for (x, y) in [(d, p.delta), (f, p.force), (a, p.contact_area.unwrap()), (e, back.length), (f, back.e_star)] {
            prop_assert!(same_bits(x, y), "{x:e} came back as {y:e}");
        }
    }

    #[test]
    fn csv_numbers_round_trip(row in proptest::collection::vec(any_f64(), 1..8)) {
        let header: Vec<String> = (0..row.len()).map(|i| format!("c{i}")).collect();
        let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
        let text = csv_string(&h, std::slice::from_ref(&row));
        let line = text.lines().nth(1).unwrap();
        for (v, cell) in row.iter().zip(line.split(',')) {
            let b: f64 = cell.parse().unwrap();
            prop_assert!(same_bits(*v, b), "{v:e} written as '{cell}' read as {b:e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// force.csv / fit_points.csv → `roughcontact fit`'s reader (finite values only: it refuses
    /// the others by design).
    #[test]
    fn force_csv_reader_gets_the_written_bits(pts in proptest::collection::vec((finite_f64(), finite_f64()), 1..20)) {
        let dir = tempfile::tempdir().unwrap();
        let out = OutputDir::create(dir.path()).unwrap();
        let rows: Vec<Vec<f64>> = pts.iter().map(|&(x, y)| vec![x, y]).collect();
        let path = out.write_csv("force.csv", &["delta_star", "force_star"], &rows).unwrap();
        let back = read_curve_csv(&path).unwrap();
        prop_assert_eq!(back.len(), pts.len());
        for (a, b) in pts.iter().zip(&back) {
            prop_assert!(same_bits(a.0, b.0) && same_bits(a.1, b.1), "{a:?} read back as {b:?}");
        }
    }

    /// surface.csv (`roughcontact surface`) → `--surface FILE.csv`.
    #[test]
    fn surface_csv_round_trips(z in proptest::collection::vec(finite_f64(), 4)) {
        let map = HeightMap::closed(1e-6, 2, z.clone());
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("surface.csv");
        std::fs::write(&path, map.to_csv()).unwrap();
        let back = HeightMap::read_csv(&path).unwrap();
        for (a, b) in z.iter().zip(&back.z) {
            prop_assert!(same_bits(*a, *b), "{a:e} read back as {b:e}");
        }
    }

    /// fit.json as written for `--from-fit` and read back by it.
    #[test]
    fn fit_json_round_trips(k in finite_f64(), n in finite_f64()) {
        let curve: Vec<(f64, f64)> = (1..=20).map(|i| { let x = i as f64 * 1e-3; (x, 2.0 * x.powf(1.5)) }).collect();
        let mut report = analyse(&curve, &FitOptions::default()).unwrap();
        report.single.k = k;
        report.single.n = n;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fit.json");
        let text = serde_json::to_string_pretty(&report).unwrap();
        std::fs::write(&path, &text).unwrap();
        let back = read_fit(&path).unwrap();
        prop_assert!(same_bits(back.k, k) && same_bits(back.n, n));
        // Every other number in it too: written again, the text is the same.
        prop_assert_eq!(serde_json::to_string_pretty(&back).unwrap(), text);
    }
}
