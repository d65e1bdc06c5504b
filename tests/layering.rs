//! The import layers of docs/architecture.md, checked on the source: a room may use only rooms
//! of a lower rank (imports only downward, hence no cycles). A room is a top-level module of
//! the library (`src/<room>/` or `src/<room>.rs`); a use is any `crate::<room>` outside a
//! comment.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Rank of each room: a room may import only rooms of strictly lower rank.
const RANKS: &[(&str, u32)] = &[
    ("error", 0),
    ("budget", 0),
    ("input", 1),
    ("runctl", 1),
    ("docs", 0),
    ("fit", 1),
    ("reference", 1),
    ("surface", 2),
    ("dynamics", 2),
    ("mesh", 3),
    ("topography", 3),
    ("fe", 4),
    ("bem", 5),
    ("report", 6),
    ("plot", 7),
    ("external", 8),
    ("solvers", 9),
    ("study", 10),
    ("bench", 11),
];

fn rank(room: &str) -> Option<u32> {
    RANKS.iter().find(|(r, _)| *r == room).map(|&(_, k)| k)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The rooms a source text uses through `crate::<room>`, comments excluded.
fn used_rooms(text: &str) -> BTreeSet<String> {
    let mut rooms = BTreeSet::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            let tail = &rest[i + 7..];
            let name: String = tail.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
            rooms.insert(name);
            rest = tail;
        }
    }
    rooms
}

#[test]
fn every_room_has_a_rank_and_imports_only_downward() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut violations = Vec::new();
    let mut rooms_seen = BTreeSet::new();
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        let first = rel.components().next().unwrap().as_os_str().to_string_lossy().to_string();
        let room = first.trim_end_matches(".rs").to_string();
        if ["lib", "main", "cli"].contains(&room.as_str()) {
            continue;
        }
        rooms_seen.insert(room.clone());
        let Some(own) = rank(&room) else {
            violations.push(format!("{}: room `{room}` has no rank in tests/layering.rs", rel.display()));
            continue;
        };
        let text = std::fs::read_to_string(f).unwrap();
        for used in used_rooms(&text) {
            if used == room || used.is_empty() {
                continue;
            }
            match rank(&used) {
                Some(k) if k < own => {}
                Some(k) => violations.push(format!(
                    "{}: `{room}` (rank {own}) uses `{used}` (rank {k}): imports must go downward",
                    rel.display()
                )),
                None => violations.push(format!("{}: uses unknown room `{used}`", rel.display())),
            }
        }
    }
    // The rooms the layers name and the rooms of the source are the same set (less future ones).
    assert!(rooms_seen.len() >= 12, "expected the library's rooms, found {rooms_seen:?}");
    assert!(violations.is_empty(), "layering violations:\n{}", violations.join("\n"));
}

#[test]
fn the_checker_sees_uses_and_skips_comments() {
    let text = "use crate::fe::case::X; // crate::study\n/// see [`crate::bench`]\nlet a = crate::mesh::f();";
    let rooms = used_rooms(text);
    assert_eq!(rooms.into_iter().collect::<Vec<_>>(), vec!["fe".to_string(), "mesh".to_string()]);
}
