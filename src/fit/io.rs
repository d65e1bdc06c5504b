//! Fit input and output files: the force curve (CSV with columns `delta_star`, `force_star`)
//! and the fit report (`fit.json`).

use super::report::FitReport;
use crate::error::{Error, Result};
use std::path::Path;

/// Read (δ*, P*) rows from a CSV with (at least) columns `delta_star` and `force_star`, such as
/// the `force.csv` written by `roughcontact static`. Blank lines and lines starting with `#`
/// are skipped. A malformed row is an error naming its line.
pub fn read_curve_csv(path: &Path) -> Result<Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read force curve", path, e))?;
    let perr = |line: u64, message: String| Error::Parse { path: path.to_path_buf(), line: line as usize, message };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let line_of = |r: &csv::StringRecord| r.position().map_or(1, |p| p.line());
    let csv_error = |e: csv::Error| perr(e.position().map_or(1, |p| p.line()), e.to_string());
    let header = records.next().ok_or_else(|| perr(1, "empty file".into()))?.map_err(csv_error)?;
    let cols: Vec<String> = header.iter().map(str::to_lowercase).collect();
    let find = |name: &str| {
        cols.iter().position(|c| c == name).ok_or_else(|| {
            perr(
                line_of(&header),
                format!("missing column '{name}' in header '{}'", header.iter().collect::<Vec<_>>().join(",")),
            )
        })
    };
    let (ix, iy) = (find("delta_star")?, find("force_star")?);
    let mut rows = Vec::new();
    for record in records {
        let record = record.map_err(csv_error)?;
        let line = line_of(&record);
        if record.len() != cols.len() {
            return Err(perr(line, format!("expected {} columns, found {}", cols.len(), record.len())));
        }
        let get = |c: usize| -> Result<f64> {
            let s = &record[c];
            let v: f64 = s.parse().map_err(|_| perr(line, format!("'{s}' in column '{}' is not a number", cols[c])))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(perr(line, format!("non-finite value '{s}' in column '{}'", cols[c])))
            }
        };
        rows.push((get(ix)?, get(iy)?));
    }
    if rows.is_empty() {
        return Err(perr(line_of(&header), "no data rows".into()));
    }
    Ok(rows)
}

/// Read a fit report written by `roughcontact fit` (fit.json).
pub fn read_fit(path: impl AsRef<Path>) -> Result<FitReport> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read fit file", path, e))?;
    serde_json::from_str(&text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        line: e.line(),
        message: format!("not a fit report: {e}"),
    })
}
