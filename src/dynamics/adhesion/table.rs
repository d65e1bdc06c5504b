//! A tabulated two-branch restoring law: the approach and retract curves P(δ) of a force curve
//! that `static` wrote (columns `delta`, `force` and, for an adhesive run, `branch` =
//! `approach` | `retract`), normalised as the oscillator's law (`docs/theory.md` §3.1):
//!
//! ```text
//! u = δ/δ_s - 1,   g(u) = (P(δ) - W) / (n W),   δ_s: P_retract(δ_s) = W
//! ```
//!
//! so a power-law table P = W (δ/δ_s)^n gives g = (1/n)[(1+u)^n - 1] exactly. The attached branch
//! is the retract curve (down to its last row, the pull-off u_off), the detached branch the
//! approach curve; the jump-in u_in is the first approach row from which on the approach and
//! retract curves agree to 1e-6 of the largest |P| (where the retract curve meets the approach
//! curve in contact), or the approach curve's last row when they never meet there (the loop
//! then spans the whole table). So the force is continuous at both switches up to the table's
//! own jumps. Below a branch's first row the surfaces are apart: P = 0 (a curve starting at
//! δ > 0 is joined to P(0) = 0). A curve without `branch` is one branch, never switched: the
//! non-adhesive law. Both branches are interpolated by monotone PCHIP
//! ([`crate::dynamics::adhesion::pchip`], error O(h³) for smooth curves, the size of the jump on
//! the one interval of a jump-in or pull-off). Above the last row the table has no data: an
//! orbit that reaches it stops with an error.
//!
//! Bad tables are errors naming the file and line: δ not strictly increasing along the approach
//! rows or decreasing along the retract rows (the schedule `static` writes), non-finite values,
//! an unknown branch, a retract curve that never reaches the load W.

use crate::dynamics::adhesion::law::Contact;
use crate::dynamics::adhesion::pchip::Pchip;
use crate::error::{require, Error, Result};
use std::path::{Path, PathBuf};

/// A tabulated law (normalised: u, g).
#[derive(Debug, Clone, PartialEq)]
pub struct TableLaw {
    /// The file it came from.
    pub path: PathBuf,
    pub exponent: f64,
    /// W (N).
    pub load: f64,
    /// δ_s (m), where the attached branch carries W.
    pub static_approach: f64,
    /// P(δ) of the attached (retract) branch.
    attached: Pchip,
    /// P(δ) of the detached (approach) branch; `None`: one curve, no hysteresis.
    detached: Option<Pchip>,
    /// δ of the jump-in and pull-off (m).
    delta_in: f64,
    delta_off: f64,
}

/// Rows of one branch in file order: (line, δ, P).
type Rows = Vec<(usize, f64, f64)>;

fn read_rows(path: &Path) -> Result<(Rows, Rows, bool)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read restoring table", path, e))?;
    let perr = |line: usize, message: String| Error::Parse { path: path.to_path_buf(), line, message };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let line_of = |r: &csv::StringRecord| r.position().map_or(1, |p| p.line() as usize);
    let csv_error = |e: csv::Error| perr(e.position().map_or(1, |p| p.line() as usize), e.to_string());
    let header = records.next().ok_or_else(|| perr(1, "empty file".into()))?.map_err(csv_error)?;
    let cols: Vec<String> = header.iter().map(str::to_lowercase).collect();
    let find = |name: &str| cols.iter().position(|c| c == name);
    let missing = |name: &str| perr(1, format!("missing column '{name}' in header '{}'", cols.join(",")));
    let (id, ip) = (find("delta").ok_or_else(|| missing("delta"))?, find("force").ok_or_else(|| missing("force"))?);
    let ib = find("branch");
    let (mut approach, mut retract) = (Vec::new(), Vec::new());
    for record in records {
        let record = record.map_err(csv_error)?;
        let line = line_of(&record);
        if record.len() != cols.len() {
            return Err(perr(line, format!("expected {} columns, found {}", cols.len(), record.len())));
        }
        let get = |c: usize| -> Result<f64> {
            let s = &record[c];
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(perr(line, format!("'{s}' in column '{}' is not a finite number", cols[c]))),
            }
        };
        let row = (line, get(id)?, get(ip)?);
        match ib.map(|i| record[i].to_lowercase()) {
            None => approach.push(row),
            Some(b) if b == "approach" => approach.push(row),
            Some(b) if b == "retract" => retract.push(row),
            Some(b) => return Err(perr(line, format!("branch '{b}' is neither 'approach' nor 'retract'"))),
        }
    }
    Ok((approach, retract, ib.is_some()))
}

/// δ must move one way along a branch: `sign` +1 increasing, -1 decreasing.
fn check_monotone(path: &Path, rows: &Rows, sign: f64, what: &str) -> Result<()> {
    for w in rows.windows(2) {
        if (w[1].1 - w[0].1) * sign <= 0.0 {
            return Err(Error::Parse {
                path: path.to_path_buf(),
                line: w[1].0,
                message: format!(
                    "the {what} rows are not monotone: delta = {:e} after {:e} (it must {} strictly)",
                    w[1].1,
                    w[0].1,
                    if sign > 0.0 { "increase" } else { "decrease" }
                ),
            });
        }
    }
    Ok(())
}

/// The interpolant of rows sorted by δ, joined to P(0) = 0 when the curve starts at δ > 0.
fn branch(mut rows: Vec<(f64, f64)>) -> Result<Pchip> {
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    if rows[0].0 > 0.0 {
        rows.insert(0, (0.0, 0.0));
    }
    Pchip::new(rows.iter().map(|r| r.0).collect(), rows.iter().map(|r| r.1).collect())
}

impl TableLaw {
    /// Read `path` and normalise it by the exponent n and the static load W (module doc).
    pub fn read(path: &Path, exponent: f64, load: f64) -> Result<TableLaw> {
        require(exponent.is_finite() && exponent > 0.0, "exponent", exponent, "the exponent n must be finite and > 0")?;
        require(
            load.is_finite() && load > 0.0,
            "load",
            crate::error::number(load),
            "the static load W of the table must be finite and > 0 (N)",
        )?;
        let (approach, retract, has_branch) = read_rows(path)?;
        TableLaw::from_rows(path, approach, retract, has_branch, exponent, load)
    }

    /// The law of curves held in memory (a study's static stage): `approach` rows in δ
    /// ascending, `retract` rows in δ descending (None: one curve, the non-adhesive law), as
    /// [`TableLaw::read`] takes them from a file; `name` stands for the file in errors (the
    /// row numbers are 1-based within the approach rows, then the retract rows).
    pub fn from_curves(
        name: &str,
        approach: &[(f64, f64)],
        retract: Option<&[(f64, f64)]>,
        exponent: f64,
        load: f64,
    ) -> Result<TableLaw> {
        require(exponent.is_finite() && exponent > 0.0, "exponent", exponent, "the exponent n must be finite and > 0")?;
        let rows = |r: &[(f64, f64)], first: usize| -> Result<Rows> {
            r.iter()
                .enumerate()
                .map(|(i, &(d, p))| {
                    require(
                        d.is_finite() && p.is_finite(),
                        "table",
                        format!("{name} row {}", first + i),
                        "delta and force must be finite",
                    )?;
                    Ok((first + i, d, p))
                })
                .collect()
        };
        let a = rows(approach, 1)?;
        let r = rows(retract.unwrap_or(&[]), approach.len() + 1)?;
        TableLaw::from_rows(Path::new(name), a, r, retract.is_some(), exponent, load)
    }

    fn from_rows(
        path: &Path,
        approach: Rows,
        retract: Rows,
        has_branch: bool,
        exponent: f64,
        load: f64,
    ) -> Result<TableLaw> {
        require(
            load.is_finite() && load > 0.0,
            "load",
            crate::error::number(load),
            "the static load W of the table must be finite and > 0 (N)",
        )?;
        let bad = |m: String| Error::bad_file(path, m);
        check_monotone(path, &approach, 1.0, if has_branch { "approach" } else { "force-curve" })?;
        check_monotone(path, &retract, -1.0, "retract")?;
        if approach.len() < 2 {
            return Err(bad(format!("{} approach rows: the table needs at least 2", approach.len())));
        }
        let pairs = |r: &Rows| r.iter().map(|x| (x.1, x.2)).collect::<Vec<_>>();
        let (attached, detached) = if has_branch {
            if retract.len() < 2 {
                return Err(bad(format!(
                    "{} retract rows: an adhesive table needs the retract branch (static --retract)",
                    retract.len()
                )));
            }
            (branch(pairs(&retract))?, Some(branch(pairs(&approach))?))
        } else {
            (branch(pairs(&approach))?, None)
        };
        let (lo, hi) = attached.range();
        let p_hi = attached.eval(hi).0;
        if p_hi < load {
            return Err(bad(format!("the curve reaches {p_hi:e} N at most, below the static load W = {load:e} N")));
        }
        // δ_s: the last crossing of P = W (on the stable, rising part), by bisection.
        let knots = attached.knots();
        let k = (0..knots.len())
            .rev()
            .find(|&k| attached.eval(knots[k]).0 < load)
            .ok_or_else(|| bad(format!("the curve carries more than the static load W = {load:e} N at every row")))?;
        let (mut a, mut b) = (knots[k], knots[k + 1]);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if attached.eval(m).0 < load {
                a = m;
            } else {
                b = m;
            }
        }
        let ds = 0.5 * (a + b);
        require(ds > 0.0, "table", path.display(), "the static approach δ_s of the table is not > 0")?;
        let (delta_in, delta_off) = match &detached {
            None => (f64::INFINITY, f64::NEG_INFINITY),
            Some(d) => {
                let scale = approach.iter().chain(&retract).map(|r| r.2.abs()).fold(0.0, f64::max);
                let meets = |x: f64| x >= lo && (d.eval(x).0 - attached.eval(x).0).abs() <= 1e-6 * scale;
                let ak = d.knots();
                let mut first = ak.len() - 1;
                for j in (0..ak.len()).rev() {
                    if meets(ak[j]) {
                        first = j;
                    } else {
                        break;
                    }
                }
                (ak[first].max(lo), lo)
            }
        };
        if delta_in <= delta_off {
            return Err(bad(format!(
                "the approach curve meets the retract curve only at or below its pull-off (delta = {delta_off:e})"
            )));
        }
        Ok(TableLaw {
            path: path.to_path_buf(),
            exponent,
            load,
            static_approach: ds,
            attached,
            detached,
            delta_in,
            delta_off,
        })
    }

    fn delta(&self, u: f64) -> f64 {
        (1.0 + u) * self.static_approach
    }

    fn u_of(&self, delta: f64) -> f64 {
        delta / self.static_approach - 1.0
    }

    /// P on a branch (0 below its first row).
    fn pressure(&self, p: &Pchip, delta: f64) -> f64 {
        if delta < p.range().0 {
            0.0
        } else {
            p.eval(delta).0
        }
    }

    /// g_s(u).
    pub fn force(&self, s: Contact, u: f64) -> f64 {
        let p = match (s, &self.detached) {
            (Contact::Detached, Some(d)) => d,
            _ => &self.attached,
        };
        (self.pressure(p, self.delta(u)) - self.load) / (self.exponent * self.load)
    }

    /// g_s'(u) = P'(δ) δ_s / (n W) (0 below the branch's first row).
    pub fn stiffness(&self, s: Contact, u: f64) -> f64 {
        let p = match (s, &self.detached) {
            (Contact::Detached, Some(d)) => d,
            _ => &self.attached,
        };
        let delta = self.delta(u);
        if delta < p.range().0 {
            0.0
        } else {
            p.eval(delta).1 * self.static_approach / (self.exponent * self.load)
        }
    }

    pub fn jump_in(&self) -> f64 {
        self.u_of(self.delta_in)
    }

    pub fn pull_off(&self) -> f64 {
        self.u_of(self.delta_off)
    }

    /// The largest u with data.
    pub fn u_max(&self) -> f64 {
        self.u_of(self.attached.range().1)
    }

    /// ∫_{u_off}^{u_in} (g_det - g_att) du = ∫ (P_A - P_R) dδ / (n W δ_s).
    pub fn loop_energy(&self) -> f64 {
        let Some(d) = &self.detached else { return 0.0 };
        let (a, b) = (self.delta_off, self.delta_in);
        let d0 = d.range().0;
        let approach = if d0 >= b { 0.0 } else { d.integral(d0.max(a), b) };
        (approach - self.attached.integral(a, b)) / (self.exponent * self.load * self.static_approach)
    }

    /// The dissipated energy of one loop in J: ∫ (P_A - P_R) dδ over [δ_off, δ_in].
    pub fn loop_energy_joules(&self) -> f64 {
        self.loop_energy() * self.exponent * self.load * self.static_approach
    }

    /// An estimate of the interpolation error of g: the largest difference, at the knots left
    /// out, between the interpolant and the PCHIP of every other row (O(h³): the error of the
    /// full table is about 1/8 of it on smooth parts).
    pub fn interpolation_error_estimate(&self) -> f64 {
        let est = |p: &Pchip| -> f64 {
            let k = p.knots();
            if k.len() < 5 {
                return f64::NAN;
            }
            let xs: Vec<f64> = k.iter().step_by(2).copied().collect();
            let ys: Vec<f64> = xs.iter().map(|&x| p.eval(x).0).collect();
            let Ok(coarse) = Pchip::new(xs, ys) else { return f64::NAN };
            k.iter().skip(1).step_by(2).map(|&x| (coarse.eval(x).0 - p.eval(x).0).abs()).fold(0.0, f64::max)
        };
        let e = self.detached.as_ref().map_or(0.0, est).max(est(&self.attached));
        e / (self.exponent * self.load)
    }

    /// Whether the table has two branches.
    pub fn is_hysteretic(&self) -> bool {
        self.detached.is_some()
    }
}
