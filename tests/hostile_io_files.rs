//! Hostile files (issue 14): names that would become paths outside `-o`, study values that
//! used to fail only inside report.md, and inconsistent Gmsh meshes. Every one is an error
//! naming file, line and key (or the node tag), and nothing is written outside `-o`.

use roughcontact::mesh::msh::parse_msh;
use roughcontact::study::StudyConfig;
use std::path::{Path, PathBuf};
use std::process::Command;

const STUDY: &str = r#"[study]
name = "small"

[[surface]]
name = "D2.4"
dimension = 2.4
roughness = 1.36e-11
grid = 8

[[material]]
name = "elastic"
kind = "elastic"
young = 200e9
poisson = 0.3

[[case]]
name = "D2.4"
surface = "D2.4"
material = "elastic"

[static]
solver = "winkler"
space = "2d"
steps = 5
delta_max = 1e-8

[dynamics]
damping_ratio = 0.05

[dynamics.model1]
forcing = [0.1]
omega = [0.8, 1.2]
points = 20

[dynamics.model2]
form = "consistent"
omega = [0.8, 1.2]
points = 20

[[dynamics.model2.run]]
z = 0.1
exponents = [1.5]

[dynamics.phase]
exponents = [1.5]
u0 = [0.5]

[quick]
grid = 6
omega_points = 10
"#;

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
fn the_base_study_is_valid() {
    StudyConfig::parse(STUDY, Path::new("good.toml")).unwrap();
}

#[test]
fn values_that_failed_in_the_report_are_named_with_file_line_and_key() {
    // (replace, by, key named, text on the line named)
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "omega = [0.8, 1.2]\npoints = 20\n\n[dynamics.model2]",
            "omega = [0.8, inf]\npoints = 20\n\n[dynamics.model2]",
            "model1.omega",
            "inf",
        ),
        ("forcing = [0.1]", "forcing = [inf]", "forcing", "forcing = [inf]"),
        ("exponents = [1.5]\n\n[dynamics.phase]", "exponents = [-1.5, 0]\n\n[dynamics.phase]", "exponents", "-1.5"),
        ("points = 20\n\n[dynamics.model2]", "points = 0\n\n[dynamics.model2]", "model1.points", "points = 0"),
        ("omega_points = 10", "omega_points = 1", "omega_points", "omega_points = 1"),
        ("grid = 6\n", "grid = 0\n", "quick.grid", "grid = 0"),
        ("grid = 8\n", "grid = 8\nridge_start = 5\n", "ridge_start", "ridge_start = 5"),
        ("delta_max = 1e-8", "delta_max = 2e-6", "delta_max", "delta_max = 2e-6"),
        ("grid = 8\n", "grid = 8\nridges = 3\n", "static.space", "space = \"2d\""),
    ];
    for (from, to, key, on_line) in cases {
        assert!(STUDY.contains(from), "{from}");
        let text = STUDY.replacen(from, to, 1);
        let e = error_of(&text);
        let line = line_of(&text, on_line);
        assert!(e.contains(key) && e.contains(&format!("bad.toml:{line}")), "{to}: expected {key} at line {line}: {e}");
    }
}

#[test]
fn names_that_become_paths_are_refused() {
    for bad in ["../../../../tmp/x", "a/b", "..", ".hidden", ""] {
        let text = STUDY
            .replace("name = \"D2.4\"\ndimension", &format!("name = \"{bad}\"\ndimension"))
            .replace("surface = \"D2.4\"", &format!("surface = \"{bad}\""));
        let e = error_of(&text);
        assert!(e.contains("surface[0]") && e.contains("bad.toml:"), "{bad}: {e}");
    }
}

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            files_under(&p, out);
        } else {
            out.push(p);
        }
    }
}

#[test]
fn a_study_writes_only_inside_its_output_directory() {
    let root = tempfile::tempdir().unwrap();
    let study = root.path().join("study.toml");
    let out = root.path().join("deep/out");
    std::fs::create_dir_all(root.path().join("deep")).unwrap();
    // The hostile name: refused, nothing written anywhere.
    std::fs::write(&study, STUDY.replace("\"D2.4\"", "\"../../../../tmp/x\"")).unwrap();
    let bin = env!("CARGO_BIN_EXE_roughcontact");
    let o = Command::new(bin).arg("study").arg(&study).args(["--quick", "--no-dynamics", "-o"]).arg(&out).output();
    let o = o.unwrap();
    assert_eq!(o.status.code(), Some(1));
    let mut files = Vec::new();
    files_under(root.path(), &mut files);
    assert_eq!(files, vec![study.clone()], "{}", String::from_utf8_lossy(&o.stderr));
    // A valid study: every file it writes is under -o.
    std::fs::write(&study, STUDY).unwrap();
    let o = Command::new(bin).arg("study").arg(&study).args(["--quick", "--no-dynamics", "-o"]).arg(&out).output();
    let o = o.unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut files = Vec::new();
    files_under(root.path(), &mut files);
    assert!(files.len() > 3);
    assert!(files.iter().all(|f| f == &study || f.starts_with(&out)), "{files:?}");
}

/// One tetrahedron (4 nodes), its face z = 0 in group 1 ("bottom") and y = 0 in group 2
/// ("top"); `tags` are the node tags (as written in $Nodes).
fn one_tet(tags: [u64; 4], bottom: [u64; 3], top: [u64; 3]) -> String {
    let [a, b, c, d] = tags;
    let (min, max) = (tags.iter().min().unwrap(), tags.iter().max().unwrap());
    format!(
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 2 1\n\
1 0 0 0 1 1 0 1 1 0\n2 0 0 0 1 0 1 1 2 0\n1 0 0 0 1 1 1 1 10 2 1 2\n$EndEntities\n\
$Nodes\n1 4 {min} {max}\n3 1 0 4\n{a}\n{b}\n{c}\n{d}\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n\
$Elements\n3 3 1 3\n2 1 2 1\n1 {} {} {}\n2 2 2 1\n2 {} {} {}\n3 1 4 1\n3 {a} {b} {c} {d}\n$EndElements\n",
        bottom[0], bottom[1], bottom[2], top[0], top[1], top[2]
    )
}

#[test]
fn inconsistent_meshes_are_errors() {
    let p = Path::new("m.msh");
    // Consistent, contiguous tags: reads.
    let m = parse_msh(one_tet([1, 2, 3, 4], [1, 3, 2], [1, 2, 4]).as_bytes(), p).unwrap();
    assert_eq!(m.node_set("bottom"), &[0, 1, 2]);
    // A boundary element on a node that does not exist: an error, never silently dropped.
    let e = parse_msh(one_tet([1, 2, 3, 4], [1, 3, 9], [1, 2, 4]).as_bytes(), p).unwrap_err().to_string();
    assert!(e.contains("m.msh") && e.contains("node tag 9") && e.contains("bottom"), "{e}");
    // A duplicate tag, contiguous range (mshio drops such tags) and sparse range.
    let e = parse_msh(one_tet([1, 2, 2, 4], [1, 2, 4], [1, 2, 4]).as_bytes(), p).unwrap_err().to_string();
    assert!(e.contains("node tag 2 appears twice"), "{e}");
    let e = parse_msh(one_tet([10, 20, 20, 40], [10, 20, 40], [10, 20, 40]).as_bytes(), p).unwrap_err().to_string();
    assert!(e.contains("twice"), "{e}");
}

#[test]
fn a_failed_stage_is_a_failure_and_a_partial_curve_a_warning() {
    use roughcontact::study::dynamics::{DynamicsResults, FrcCurve, FreeCurve};
    let free = |points: Vec<(f64, f64)>| FreeCurve {
        label: "D2.4".into(),
        n: 1.5,
        u_max: 0.8,
        points,
        failures: vec!["u0 = 1e-5: did not converge".into()],
    };
    let frc = FrcCurve {
        model: "I".into(),
        label: "D2.4 F̂=0.1".into(),
        n: 1.5,
        level: 0.1,
        points: vec![],
        jump_up: None,
        jump_down: None,
        notes: vec!["FRC failed: no convergence".into()],
    };
    let d =
        DynamicsResults { free: vec![free(vec![]), free(vec![(0.5, 1.0)])], model1: vec![frc], ..Default::default() };
    let failures = d.failures();
    assert_eq!(failures.len(), 2, "{failures:?}");
    assert!(failures[0].contains("no point computed") && failures[1].contains("FRC failed"), "{failures:?}");
    assert_eq!(d.partial_failures().len(), 1);
}
