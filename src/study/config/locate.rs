//! Errors in a TOML file located to their line: serde's errors through the spans `toml`
//! reports, validation errors through the span of the offending key (found with
//! `toml::de::DeTable`).

use crate::error::{Error, Result};
use std::path::Path;

/// A path to a key in the study file, e.g. `surface[2].dimension`.
#[derive(Debug, Clone, PartialEq)]
pub enum KeyPart {
    Key(String),
    Index(usize),
}

/// `a.b[2].c` of a key path.
pub fn path_string(path: &[KeyPart]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            KeyPart::Key(k) if s.is_empty() => s.push_str(k),
            KeyPart::Key(k) => s.push_str(&format!(".{k}")),
            KeyPart::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// The path of nested keys `parts`.
pub fn key(parts: &[&str]) -> Vec<KeyPart> {
    parts.iter().map(|p| KeyPart::Key(p.to_string())).collect()
}

/// The path `table[i]`.
pub fn item(table: &str, i: usize) -> Vec<KeyPart> {
    vec![KeyPart::Key(table.into()), KeyPart::Index(i)]
}

/// The path `table[i].field`.
pub fn at(table: &str, i: usize, field: &str) -> Vec<KeyPart> {
    child(&item(table, i), field)
}

/// The path `parent.field`.
pub fn child(parent: &[KeyPart], field: &str) -> Vec<KeyPart> {
    let mut p = parent.to_vec();
    p.push(KeyPart::Key(field.into()));
    p
}

/// 1-based line of byte offset `pos` in `text`.
pub fn line_of(text: &str, pos: usize) -> usize {
    text[..pos.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

/// Line of the key at `path` (or of the deepest enclosing table that exists).
pub fn locate(text: &str, path: &[KeyPart]) -> usize {
    walk(text, path).0
}

/// Whether the key at `path` is written in the file (not only defaulted).
pub fn present(text: &str, path: &[KeyPart]) -> bool {
    walk(text, path).1
}

/// The line of the deepest part of `path` found, and whether all of it was.
fn walk(text: &str, path: &[KeyPart]) -> (usize, bool) {
    let Ok(root) = toml::de::DeTable::parse(text) else { return (1, false) };
    let mut line = 1;
    let mut table = root.get_ref();
    let mut array: Option<&toml::de::DeArray> = None;
    for part in path {
        let next = match (part, array) {
            (KeyPart::Key(k), None) => {
                table.iter().find(|(key, _)| key.get_ref().as_ref() == k.as_str()).map(|(key, v)| {
                    line = line_of(text, key.span().start);
                    v
                })
            }
            (KeyPart::Index(i), Some(a)) => a.get(*i).inspect(|v| line = line_of(text, v.span().start)),
            _ => None,
        };
        let Some(v) = next else { return (line, false) };
        array = None;
        match v.get_ref() {
            toml::de::DeValue::Table(t) => table = t,
            toml::de::DeValue::Array(a) => array = Some(a),
            _ => {}
        }
    }
    (line, true)
}

/// Builds the errors of one file: `key path, message` → an error at the key's line.
pub struct Locator<'a> {
    pub file: &'a Path,
    pub text: &'a str,
}

impl Locator<'_> {
    /// An error at `path`, located to its line.
    pub fn error(&self, path: &[KeyPart], message: &str) -> Error {
        Error::Parse {
            path: self.file.to_path_buf(),
            line: locate(self.text, path),
            message: format!("key `{}`: {message}", path_string(path)),
        }
    }

    /// A library validation error (which names the library field) at key `parent.field`;
    /// `file_key` maps a library field to the file's key where they differ.
    pub fn relay(&self, e: Error, parent: &[KeyPart], file_key: &dyn Fn(&str) -> String) -> Error {
        match e {
            Error::InvalidParameter { name, value, reason } => {
                self.error(&child(parent, &file_key(&name)), &format!("{value}: {reason}"))
            }
            e => e,
        }
    }
}

/// Deserialise a TOML file strictly; errors carry the line and, where the line has one, the key.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, file: &Path) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let line = e.span().map_or(1, |s| line_of(text, s.start));
        let src = text.lines().nth(line - 1).unwrap_or("");
        let key = src.split_once('=').map(|(k, _)| k.trim()).filter(|k| !k.is_empty() && !k.starts_with('['));
        let message = match key {
            Some(k) if !e.message().contains(&format!("`{k}`")) => format!("key `{k}`: {}", e.message()),
            _ => e.message().to_string(),
        };
        Error::Parse { path: file.to_path_buf(), line, message }
    })
}
