//! Height-map files: `surface.csv` (a first comment line with the grid tag, [`super::tag`],
//! then the header `x,y,z`, metres, one grid point a line, x the slow index), legacy VTK
//! structured grid (opens in ParaView), and reading a CSV back with checks.

use super::HeightMap;
use crate::error::{Error, Result};
use std::path::Path;

/// CSV bytes: header `x,y,z`, then one line per point `x_i,y_j,z[i * ny + j]`, x the slow index.
/// Numbers in shortest round-trip form (`ryu`; each coordinate formatted once), lines built in
/// parallel blocks of rows on the available cores; NaN heights are written as `NaN`.
pub fn xyz_csv(xs: &[f64], ys: &[f64], z: &[f64]) -> Vec<u8> {
    fn num(v: f64, buf: &mut ryu::Buffer) -> String {
        if v.is_finite() {
            buf.format_finite(v).to_string()
        } else {
            "NaN".to_string()
        }
    }
    let mut buf = ryu::Buffer::new();
    let xt: Vec<String> = xs.iter().map(|&v| num(v, &mut buf) + ",").collect();
    let yt: Vec<String> = ys.iter().map(|&v| num(v, &mut buf) + ",").collect();
    let ny = ys.len();
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1).clamp(1, xs.len().max(1));
    let rows_per = xs.len().div_ceil(threads).max(1);
    let blocks: Vec<Vec<u8>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..xs.len())
            .step_by(rows_per)
            .map(|start| {
                let (xt, yt) = (&xt, &yt);
                scope.spawn(move || {
                    let end = (start + rows_per).min(xs.len());
                    let mut out = Vec::with_capacity((end - start) * ny * 36);
                    let mut buf = ryu::Buffer::new();
                    for i in start..end {
                        for (j, y) in yt.iter().enumerate() {
                            out.extend_from_slice(xt[i].as_bytes());
                            out.extend_from_slice(y.as_bytes());
                            let v = z[i * ny + j];
                            out.extend_from_slice(if v.is_finite() { buf.format_finite(v) } else { "NaN" }.as_bytes());
                            out.push(b'\n');
                        }
                    }
                    out
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("CSV block")).collect()
    });
    let mut out = Vec::with_capacity(blocks.iter().map(|b| b.len()).sum::<usize>() + 6);
    out.extend_from_slice(b"x,y,z\n");
    blocks.iter().for_each(|b| out.extend_from_slice(b));
    out
}

impl HeightMap {
    /// CSV bytes: the grid tag as a comment line `# roughcontact grid=...`, the header
    /// `x,y,z`, then N² lines (see [`xyz_csv`]).
    pub fn csv_bytes(&self) -> Vec<u8> {
        let xs = self.coords();
        let mut out = format!("# {}\n", super::tag::Tag::of(self).text()).into_bytes();
        out.extend_from_slice(&xyz_csv(&xs, &xs, &self.z));
        out
    }

    /// [`HeightMap::csv_bytes`] as text.
    pub fn to_csv(&self) -> String {
        // The bytes are ASCII by construction.
        String::from_utf8(self.csv_bytes()).unwrap_or_default()
    }

    /// Legacy VTK STRUCTURED_GRID with point data `height` (m).
    pub fn to_vtk(&self) -> String {
        let xs = self.coords();
        let n = self.n;
        let mut s = format!(
            "# vtk DataFile Version 3.0\nroughcontact height map (m)\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS {n} {n} 1\nPOINTS {} double\n",
            n * n
        );
        // VTK wants x fastest.
        for j in 0..n {
            for i in 0..n {
                s.push_str(&format!("{:e} {:e} {:e}\n", xs[i], xs[j], self.at(i, j)));
            }
        }
        s.push_str(&format!("POINT_DATA {}\nSCALARS height double 1\nLOOKUP_TABLE default\n", n * n));
        for j in 0..n {
            for i in 0..n {
                s.push_str(&format!("{:e}\n", self.at(i, j)));
            }
        }
        s
    }

    /// Read a CSV with columns `x,y,z` (any order, more columns allowed) on a square regular
    /// grid; `#` lines are comments. The grid tag, when there is one, gives the convention and
    /// L; without it the grid is closed over the coordinates' span and not periodic.
    pub fn read_csv(path: &Path) -> Result<HeightMap> {
        let text = crate::input::read_text(path, "cannot read surface file", 6.0)?;
        let perr = |line: usize, message: String| Error::Parse { path: path.to_path_buf(), line, message };
        let tag = super::tag::Tag::find(&text).map_err(|m| perr(1, m))?;
        let (pts, lines) = read_points(&text, path)?;
        let m = pts.len();
        let n = (m as f64).sqrt().round() as usize;
        if n < 2 || n * n != m {
            return Err(perr(1, format!("{m} points do not form a square N x N grid (N >= 2)")));
        }
        let mut xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
        xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        xs.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * (a.abs() + b.abs() + 1e-300));
        let x0 = xs[0];
        let span = xs[xs.len() - 1] - x0;
        if xs.len() != n || !span.is_finite() || span <= 0.0 {
            return Err(perr(1, format!("x takes {} distinct values, expected N = {n}", xs.len())));
        }
        let h = span / (n - 1) as f64;
        let mut z = vec![f64::NAN; m];
        for (k, p) in pts.iter().enumerate() {
            let fi = (p.0 - x0) / h;
            let fj = (p.1 - x0) / h;
            let (i, j) = (fi.round(), fj.round());
            if (fi - i).abs() > 1e-6
                || (fj - j).abs() > 1e-6
                || i < 0.0
                || j < 0.0
                || i as usize >= n
                || j as usize >= n
            {
                return Err(perr(lines[k], format!("point ({:e}, {:e}) is not on the regular grid", p.0, p.1)));
            }
            z[i as usize * n + j as usize] = p.2;
        }
        if z.iter().any(|v| v.is_nan()) {
            return Err(perr(1, "grid has missing or duplicated points".into()));
        }
        let mut map = HeightMap::closed(span, n, z);
        if let Some(tag) = tag {
            map.grid = tag.grid;
            map.periodic = tag.periodic;
            map.length = tag.length;
            if (map.spacing() - h).abs() > 1e-6 * h {
                return Err(perr(
                    1,
                    format!("the grid tag's L = {:e} m does not match the points' spacing {h:e} m", tag.length),
                ));
            }
        }
        Ok(map)
    }
}

/// (x, y, z) rows and the line of each.
type PointsAndLines = (Vec<(f64, f64, f64)>, Vec<usize>);

/// The (x, y, z) rows of a surface CSV and their lines, through the `csv` crate; errors name
/// file and line.
fn read_points(text: &str, path: &Path) -> Result<PointsAndLines> {
    let perr = |line: u64, message: String| Error::Parse { path: path.to_path_buf(), line: line as usize, message };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .flexible(true)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let csv_error = |e: csv::Error| perr(e.position().map_or(1, |p| p.line()), e.to_string());
    let header = records.next().ok_or_else(|| perr(1, "empty file".into()))?.map_err(csv_error)?;
    let cols: Vec<String> = header.iter().map(str::to_lowercase).collect();
    let find = |name: &str| {
        cols.iter().position(|c| c == name).ok_or_else(|| {
            perr(1, format!("missing column '{name}' in header '{}'", header.iter().collect::<Vec<_>>().join(",")))
        })
    };
    let (ix, iy, iz) = (find("x")?, find("y")?, find("z")?);
    let (mut pts, mut lines) = (Vec::new(), Vec::new());
    for record in records {
        let record = record.map_err(csv_error)?;
        let line = record.position().map_or(1, |p| p.line());
        let get = |c: usize| -> Result<f64> {
            let s = record
                .get(c)
                .ok_or_else(|| perr(line, format!("expected {} columns, found {}", cols.len(), record.len())))?;
            let v: f64 = s.parse().map_err(|_| perr(line, format!("'{s}' is not a number")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(perr(line, format!("non-finite value '{s}'")))
            }
        };
        pts.push((get(ix)?, get(iy)?, get(iz)?));
        lines.push(line as usize);
    }
    Ok((pts, lines))
}
