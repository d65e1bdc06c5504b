//! The grid tag of the height files roughcontact writes: one line
//!
//! ```text
//! roughcontact grid=open periodic=yes length=0.0001
//! ```
//!
//! giving a [`HeightMap`]'s grid convention ([`Grid`]), periodicity and edge L (m, shortest
//! round-trip form, so that L reads back bit for bit). Where it sits in each format and what a
//! file without it is taken to be: `crate::topography::convention`. No equation.

use super::{Grid, HeightMap};

/// The tag's first word.
const MARK: &str = "roughcontact grid=";

/// What a file's tag says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tag {
    pub grid: Grid,
    pub periodic: bool,
    /// Edge L (m).
    pub length: f64,
}

impl Tag {
    /// The tag of `map`.
    pub fn of(map: &HeightMap) -> Tag {
        Tag { grid: map.grid, periodic: map.periodic, length: map.length }
    }

    /// The tag's text (one line, no comment marker).
    pub fn text(&self) -> String {
        let mut buf = ryu::Buffer::new();
        format!(
            "{MARK}{} periodic={} length={}",
            self.grid.name(),
            if self.periodic { "yes" } else { "no" },
            buf.format(self.length)
        )
    }

    /// The tag in `text`, if any (None: no tag; an unreadable tag is an error).
    pub fn find(text: &str) -> std::result::Result<Option<Tag>, String> {
        let Some(at) = text.find(MARK) else { return Ok(None) };
        let line = text[at..].lines().next().unwrap_or("");
        let line = line.split('<').next().unwrap_or(line);
        let (mut grid, mut periodic, mut length) = (None, None, None);
        for word in line.trim_start_matches("roughcontact").split_whitespace() {
            match word.split_once('=') {
                Some(("grid", v)) => grid = Grid::parse(v).ok(),
                Some(("periodic", "yes")) => periodic = Some(true),
                Some(("periodic", "no")) => periodic = Some(false),
                Some(("length", v)) => length = v.parse::<f64>().ok().filter(|l| l.is_finite() && *l > 0.0),
                _ => {}
            }
        }
        match (grid, periodic, length) {
            (Some(grid), Some(periodic), Some(length)) => Ok(Some(Tag { grid, periodic, length })),
            _ => Err(format!("the grid tag '{}' is not 'grid=closed|open periodic=yes|no length=L'", line.trim())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tag's text reads back to the same tag, L bit for bit.
    #[test]
    fn tag_round_trips() {
        let tag = Tag { grid: Grid::Open, periodic: true, length: 1e-4 / 3.0 };
        let back = Tag::find(&format!("x\n# {}\nx,y,z\n", tag.text())).unwrap().unwrap();
        assert_eq!(back, tag);
        assert_eq!(back.length.to_bits(), tag.length.to_bits());
        assert_eq!(Tag::find("# Width: 1 m\n").unwrap(), None);
        assert!(Tag::find("roughcontact grid=square periodic=yes length=1").is_err());
    }
}
