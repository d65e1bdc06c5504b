//! The grid convention of a height file: which [`Grid`] its samples are on and whether the
//! surface is periodic, as the file says it or, when it does not, as its samples show it.
//!
//! Files roughcontact writes carry one tag (the same text in every format):
//!
//! ```text
//! roughcontact grid=open periodic=yes length=0.0001
//! ```
//!
//! as a comment line `# ...` of a CSV, x y z table or height matrix, a `Comment = ...` line of
//! a GSF header, or in the `<Comment>` of an X3P's main.xml. `length` is the edge L (m) in
//! shortest round-trip form, so a map read back has the same L bit for bit. A file without
//! the tag is open (N distinct samples of its pixel size, the instruments' and
//! SurfaceTopography's convention) and not periodic, unless its last row and column repeat
//! its first exactly: then it is closed and periodic (the thesis's grid of a periodic
//! surface). `--surface-periodic yes|no` ([`PeriodicRule`]) overrides the periodicity.
//! No equation: bookkeeping only.

use super::format::Format;
use super::Topography;
use crate::error::{Error, Result};
use crate::surface::tag::Tag;
use crate::surface::Grid;
use std::io::Read;
use std::path::Path;

/// `--surface-periodic`: from the file (auto), or imposed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PeriodicRule {
    #[default]
    Auto,
    Yes,
    No,
}

impl PeriodicRule {
    pub fn parse(s: &str) -> Result<PeriodicRule> {
        match s {
            "auto" => Ok(PeriodicRule::Auto),
            "yes" => Ok(PeriodicRule::Yes),
            "no" => Ok(PeriodicRule::No),
            _ => Err(Error::param("surface-periodic", s, "periodicity is one of yes, no, auto")),
        }
    }
}

/// The grid a file's samples are on, decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convention {
    pub grid: Grid,
    pub periodic: bool,
    /// The tag's L, when the file has a tag.
    pub length: Option<f64>,
    /// How it was decided, for the note.
    pub how: &'static str,
}

impl Convention {
    /// From the file's tag (if any), its samples and the rule.
    pub fn decide(tag: Option<Tag>, t: &Topography, rule: PeriodicRule) -> Convention {
        let (grid, periodic, length, how) = match tag {
            Some(tag) => (tag.grid, tag.periodic, Some(tag.length), "as the file's grid tag says"),
            None if edges_repeat(t) => (Grid::Closed, true, None, "last row and column repeat the first"),
            None => (Grid::Open, false, None, "no grid tag, edges do not repeat"),
        };
        match rule {
            PeriodicRule::Auto => Convention { grid, periodic, length, how },
            PeriodicRule::Yes => Convention { grid, periodic: true, length, how: "periodic by --surface-periodic yes" },
            PeriodicRule::No => {
                Convention { grid, periodic: false, length, how: "not periodic by --surface-periodic no" }
            }
        }
    }

    /// One phrase for the note.
    pub fn describe(&self) -> String {
        format!("{} grid, {} ({})", self.grid.name(), if self.periodic { "periodic" } else { "not periodic" }, self.how)
    }
}

/// True when the last row and column of `t` repeat its first, bit for bit (no missing point).
pub fn edges_repeat(t: &Topography) -> bool {
    let (nx, ny) = (t.nx, t.ny);
    let same = |a: f64, b: f64| a.is_finite() && a.to_bits() == b.to_bits();
    (0..ny).all(|j| same(t.at(nx - 1, j), t.at(0, j))) && (0..nx).all(|i| same(t.at(i, ny - 1), t.at(i, 0)))
}

/// The tag of the file at `path` in `format` (None: it has none).
pub fn read_tag(path: &Path, format: Format) -> Result<Option<Tag>> {
    let bad = |m: String| Error::bad_file(path, m);
    let text = match format {
        Format::X3p => {
            let file = std::fs::File::open(path).map_err(|e| Error::io("cannot read surface file", path, e))?;
            let Ok(mut zip) = zip::ZipArchive::new(file) else { return Ok(None) };
            let Ok(mut main) = zip.by_name("main.xml") else { return Ok(None) };
            let mut text = String::new();
            if main.read_to_string(&mut text).is_err() {
                return Ok(None);
            }
            text
        }
        _ => {
            // The tag sits in the header: the first 64 KiB are enough.
            let mut head = Vec::new();
            std::fs::File::open(path)
                .and_then(|f| f.take(1 << 16).read_to_end(&mut head))
                .map_err(|e| Error::io("cannot read surface file", path, e))?;
            String::from_utf8_lossy(&head).into_owned()
        }
    };
    Tag::find(&text).map_err(bad)
}

/// `bytes` of a file in `format` with `tag` added: a first comment line (csv, xyz, matrix),
/// a `Comment` header line (GSF). X3P carries it in its writer's comment
/// ([`super::x3p::write_with_comment`]).
pub fn tagged(bytes: Vec<u8>, format: Format, tag: &Tag) -> Vec<u8> {
    match format {
        Format::Gsf => {
            // Header text up to the NUL, padded with NULs to a multiple of 4, then the data.
            let nul = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
            let start = (nul / 4 + 1) * 4;
            let mut out = bytes[..nul].to_vec();
            out.extend_from_slice(format!("Comment = {}\n", tag.text()).as_bytes());
            let pad = 4 - out.len() % 4;
            out.extend(std::iter::repeat_n(0u8, pad));
            out.extend_from_slice(&bytes[start.min(bytes.len())..]);
            out
        }
        _ => {
            let mut out = format!("# {}\n", tag.text()).into_bytes();
            out.extend_from_slice(&bytes);
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without a tag: a repeated edge is closed periodic, else open and not periodic; the rule
    /// overrides the periodicity only.
    #[test]
    fn untagged_files_are_open_unless_the_edge_repeats() {
        let z: Vec<f64> = (0..9).map(|k| [1.0, 2.0, 1.0][k % 3] * [3.0, 5.0, 3.0][k / 3]).collect();
        let t = Topography::new(3, 3, 1.0, 1.0, z).unwrap();
        let c = Convention::decide(None, &t, PeriodicRule::Auto);
        assert_eq!((c.grid, c.periodic), (Grid::Closed, true));
        let mut t2 = t.clone();
        t2.z[8] = 4.0;
        let c = Convention::decide(None, &t2, PeriodicRule::Auto);
        assert_eq!((c.grid, c.periodic), (Grid::Open, false));
        let c = Convention::decide(None, &t2, PeriodicRule::Yes);
        assert_eq!((c.grid, c.periodic), (Grid::Open, true));
    }
}
