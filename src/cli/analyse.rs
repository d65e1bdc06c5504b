//! `roughcontact analyse FILE`: statistics of a measured (or generated) topography: moments,
//! rms slope and curvature, PSDs, Hurst exponent and dimension, structure function, histogram;
//! figures and tables in the output directory.

use super::OutputArgs;
use anyhow::{Context, Result};
use clap::Args;
use roughcontact::plot::{LinePlot, Style};
use roughcontact::report::OutputDir;
use roughcontact::topography::analysis::{analyse, Analysis, Options};
use roughcontact::topography::detrend::Detrend;
use roughcontact::topography::format::{self, Format, ReadOptions};
use roughcontact::topography::missing::FillRule;
use roughcontact::topography::psd::Window;
use roughcontact::topography::Topography;
use serde_json::json;
use std::path::PathBuf;

/// How to read a topography file (shared by every command that takes `--surface FILE`).
#[derive(Args, Debug, Clone, Default)]
pub struct TopographyReadArgs {
    /// File format: x3p, gsf, matrix, xyz (default: from the file's first bytes and extension).
    #[arg(long = "format", value_name = "FORMAT")]
    pub input_format: Option<String>,
    /// Pixel size (m) for files that do not give it: S, or DX,DY for non-square pixels.
    #[arg(long, value_name = "S")]
    pub pixel_size: Option<String>,
    /// Unit of the numbers in files that do not give it (m, mm, µm or um, nm, Å, pm).
    #[arg(long, value_name = "U")]
    pub unit: Option<String>,
    /// Missing points (NaN, invalid): refuse, mean, or neighbours (filled from their neighbours).
    #[arg(long, default_value = "neighbours", value_name = "RULE")]
    pub missing: String,
}

impl TopographyReadArgs {
    pub fn options(&self) -> Result<ReadOptions> {
        let format = self.input_format.as_deref().map(Format::parse).transpose()?;
        let pixel_size = match &self.pixel_size {
            None => None,
            Some(s) => {
                let v: Vec<f64> = s
                    .split(',')
                    .map(|p| p.trim().parse::<f64>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|_| roughcontact::Error::param("pixel-size", s, "give S or DX,DY in metres"))?;
                let (dx, dy) = match v[..] {
                    [d] => (d, d),
                    [a, b] => (a, b),
                    _ => return Err(roughcontact::Error::param("pixel-size", s, "give S or DX,DY in metres").into()),
                };
                use roughcontact::topography::{pixel_in_range, PIXEL_RANGE};
                if !(pixel_in_range(dx) && pixel_in_range(dy)) {
                    return Err(roughcontact::Error::param("pixel-size", s, PIXEL_RANGE).into());
                }
                Some((dx, dy))
            }
        };
        Ok(ReadOptions { format, pixel_size, unit: self.unit.clone() })
    }
    pub fn fill_rule(&self) -> Result<FillRule> {
        Ok(FillRule::parse(&self.missing)?)
    }
    /// Read `file` (errors name it).
    pub fn read(&self, file: &std::path::Path) -> Result<format::Loaded> {
        let opts = self.options()?;
        Ok(format::read(file, &opts)?)
    }
}

#[derive(Args, Debug)]
pub struct AnalyseCmd {
    /// Topography file: X3P, GSF, height matrix (text, optional Gwyddion `#` header), x y z table.
    pub file: PathBuf,
    #[command(flatten)]
    pub read: TopographyReadArgs,
    /// Detrending before the analysis: none, mean, plane (removes the tilt; analyse's default,
    /// unlike `static --surface-detrend`, whose default is none).
    #[arg(long, default_value = "plane")]
    pub detrend: String,
    /// Window before the Fourier transforms: hann (SurfaceTopography's default for
    /// non-periodic data) or none.
    #[arg(long, default_value = "hann")]
    pub window: String,
    /// Wavevector range of the Hurst fit to the PSD, LO,HI in 1/m (default: 8π/L to π/(2 dx)).
    #[arg(long, value_name = "LO,HI")]
    pub q_range: Option<String>,
    /// Bins of the height histogram.
    #[arg(long, default_value_t = 50)]
    pub bins: usize,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Parse analysis options from their flag strings.
pub fn options(detrend: &str, window: &str, q_range: Option<&str>, bins: usize, missing: FillRule) -> Result<Options> {
    let window = match window {
        "hann" => Window::Hann,
        "none" => Window::None,
        w => return Err(roughcontact::Error::param("window", w, "the window is hann or none").into()),
    };
    let q_range = match q_range {
        None => None,
        Some(s) => {
            let v: Vec<f64> = s.split(',').filter_map(|p| p.trim().parse().ok()).collect();
            if v.len() != 2 || !(v[0] > 0.0 && v[1] > v[0]) {
                return Err(roughcontact::Error::param("q-range", s, "give LO,HI in 1/m with 0 < LO < HI").into());
            }
            Some([v[0], v[1]])
        }
    };
    if bins == 0 {
        return Err(roughcontact::Error::param("bins", bins, "the histogram needs at least 1 bin").into());
    }
    Ok(Options { detrend: Detrend::parse(detrend)?, missing, window, q_range, bins })
}

fn table(pairs: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<f64>> {
    pairs.map(|(a, b)| vec![a, b]).collect()
}

/// Write the analysis tables and figures of `a` (of `t`, the topography as read) into `dir`.
pub fn write_outputs(dir: &OutputDir, t: &Topography, a: &Analysis, prefix: &str) -> Result<Vec<PathBuf>> {
    let name = |s: &str| format!("{prefix}{s}");
    let mut files = Vec::new();
    let zip = |q: &[f64], c: &[f64]| table(q.iter().cloned().zip(c.iter().cloned()));
    files.push(dir.write_csv(&name("psd.csv"), &["q", "c"], &zip(&a.psd.q, &a.psd.c))?);
    files.push(dir.write_csv(&name("psd_x.csv"), &["q", "c"], &zip(&a.psd_x.q, &a.psd_x.c))?);
    files.push(dir.write_csv(&name("psd_y.csv"), &["q", "c"], &zip(&a.psd_y.q, &a.psd_y.c))?);
    let sf = &a.structure_function;
    files.push(dir.write_csv(&name("structure.csv"), &["tau", "s"], &zip(&sf.tau, &sf.s))?);
    let h = &a.histogram;
    let rows: Vec<Vec<f64>> = (0..h.z.len()).map(|k| vec![h.z[k], h.count[k] as f64, h.density[k]]).collect();
    files.push(dir.write_csv(&name("histogram.csv"), &["z", "count", "density"], &rows)?);
    let mut psd = LinePlot::new("isotropic PSD", "q (1/m)", "C (m⁴)").log_log();
    psd.add(
        "C(q), radial average",
        zip(&a.psd.q, &a.psd.c).into_iter().map(|r| (r[0], r[1])).collect(),
        Style::Points,
        0,
    );
    if let Some(f) = &a.hurst_fit {
        let line: Vec<(f64, f64)> =
            [f.range[0], f.range[1]].iter().map(|&q| (q, f.prefactor * q.powf(f.exponent))).collect();
        psd.add(&format!("fit q^{:.3}: H = {:.3}, D = {:.3}", f.exponent, f.hurst, f.dimension), line, Style::Solid, 1);
    }
    let path = dir.file(&name("psd.svg"));
    psd.save(&path)?;
    files.push(path);
    let mut sfp = LinePlot::new("structure function", "τ (m)", "S (m²)").log_log();
    sfp.add("S(τ), x and y", sf.tau.iter().cloned().zip(sf.s.iter().cloned()).collect(), Style::Points, 0);
    if let Some(f) = &a.hurst_structure {
        let line: Vec<(f64, f64)> =
            [f.range[0], f.range[1]].iter().map(|&x| (x, f.prefactor * x.powf(f.exponent))).collect();
        sfp.add(&format!("fit τ^{:.3}: H = {:.3}", f.exponent, f.hurst), line, Style::Solid, 1);
    }
    let path = dir.file(&name("structure.svg"));
    sfp.save(&path)?;
    files.push(path);
    let hist = LinePlot::new("height histogram", "z (m)", "density (1/m)").with(
        "p(z)",
        h.z.iter().cloned().zip(h.density.iter().cloned()).collect(),
        Style::LinePoints,
        0,
    );
    let path = dir.file(&name("histogram.svg"));
    hist.save(&path)?;
    files.push(path);
    let png = roughcontact::plot::height_png::height_png(&t.z, t.nx, t.ny, t.dx, t.dy)?;
    files.push(dir.write(&name("height.png"), &png)?);
    Ok(files)
}

/// Said when `analyse` detrends by its own default (the plane).
const DETREND_NOTE: &str = "the statistics are of the surface with its least-squares plane removed (analyse's default --detrend plane); static, compare and study solve a surface file as it is (--surface-detrend none)";

/// The human summary of an analysis.
pub fn human(a: &Analysis) -> String {
    let m = &a.moments;
    let mut s = format!(
        "grid {} x {}, pixel {:e} x {:e} m; {} missing points ({}); detrend {:?}, window {:?}\n  Rq {:.6e} m  Ra {:.6e} m  Rsk {:.4}  Rku {:.4}\n  peak {:.6e} m  valley {:.6e} m\n  rms slope {:.6e}  rms curvature {:.6e} 1/m\n",
        a.nx, a.ny, a.dx, a.dy, a.missing_points, a.missing_rule.describe(), a.detrend, a.window,
        m.rq, m.ra, m.rsk, m.rku, m.peak, m.valley, m.rms_slope, m.rms_curvature
    );
    match &a.hurst_fit {
        Some(f) => s.push_str(&format!(
            "  PSD fit q in [{:.3e}, {:.3e}] 1/m ({} bins): H = {:.4} [{:.4}, {:.4}], D = {:.4}\n",
            f.range[0], f.range[1], f.points, f.hurst, f.hurst_ci[0], f.hurst_ci[1], f.dimension
        )),
        None => s.push_str("  PSD fit: fewer than 3 bins in the range, no H\n"),
    }
    if let Some(f) = &a.hurst_structure {
        s.push_str(&format!(
            "  structure function τ in [{:.3e}, {:.3e}] m: H = {:.4}\n",
            f.range[0], f.range[1], f.hurst
        ));
    }
    s
}

pub fn run(a: AnalyseCmd) -> Result<()> {
    a.out.check()?;
    let opts = options(&a.detrend, &a.window, a.q_range.as_deref(), a.bins, a.read.fill_rule()?)?;
    let loaded = a.read.read(&a.file)?;
    let t = loaded.topography;
    let an = analyse(&t, &opts).with_context(|| format!("{}", a.file.display()))?;
    let dir = a.out.create()?;
    let mut files = write_outputs(&dir, &t, &an, "")?;
    let mut v = serde_json::to_value(&an)?;
    v["file"] = json!(a.file.display().to_string());
    v["format"] = json!(loaded.format.name());
    let default_note = if a.detrend == "plane" {
        v["detrend_note"] = json!(DETREND_NOTE);
        format!("  note: {DETREND_NOTE}\n")
    } else {
        String::new()
    };
    let json_path = dir.file("analysis.json");
    files.push(json_path.clone());
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    v["files"] = json!(names);
    dir.write("analysis.json", serde_json::to_string_pretty(&v)?.as_bytes())?;
    let text = format!(
        "{} ({}): {}{default_note}wrote {}\n",
        a.file.display(),
        loaded.format.name(),
        human(&an),
        names.join(", ")
    );
    a.out.emit(&v, &text);
    Ok(())
}
