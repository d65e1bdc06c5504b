//! `roughcontact surface`: generate a height map, write it in the formats asked for
//! (`--format`; default csv, vti, png, svg, and the ASCII legacy vtk up to 256²), print its
//! statistics, and with `--analyse` its full analysis (PSD, Hurst exponent, ...). The height
//! files (csv, x3p, gsf, matrix, xyz) carry the grid tag (`roughcontact grid=... periodic=...
//! length=...`, see `roughcontact::topography::convention`), so that `--surface FILE` reads
//! back the same map.

use super::{OutputArgs, SurfaceArgs};
use anyhow::Result;
use clap::Args;
use roughcontact::plot::height_png::height_png;
use roughcontact::surface::tag::Tag;
use roughcontact::surface::SurfaceKind;
use roughcontact::topography::analysis::{analyse, Options};
use roughcontact::topography::detrend::Detrend;
use roughcontact::topography::format::{self, Format};
use roughcontact::topography::Topography;
use roughcontact::topography::{convention, x3p};
use serde_json::json;

#[derive(Args, Debug)]
pub struct SurfaceCmd {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    /// Files to write, comma separated: csv, vtk (legacy ASCII), vti (VTK XML image data,
    /// binary), png, svg (axes and colour bar around the PNG raster), x3p, gsf, matrix (.txt),
    /// xyz (.xyz); the height files carry the grid tag;
    /// `auto` = csv,vti,png,svg, plus vtk for grids up to 256²; `none` writes no surface file.
    #[arg(long, default_value = "auto", value_name = "LIST")]
    pub format: String,
    /// Also analyse the surface (mean removed, Hann window): moments, PSD, H and D, structure
    /// function, histogram, with the figures and tables of `roughcontact analyse`.
    #[arg(long)]
    pub analyse: bool,
    #[command(flatten)]
    pub out: OutputArgs,
}

const FORMATS: [&str; 9] = ["csv", "vtk", "vti", "png", "svg", "x3p", "gsf", "matrix", "xyz"];

/// The output formats of `--format`, checked.
fn formats(list: &str, n: usize) -> Result<Vec<String>> {
    let mut out: Vec<String> = Vec::new();
    for f in list.split(',').map(|f| f.trim().to_lowercase()).filter(|f| !f.is_empty()) {
        match f.as_str() {
            "auto" => {
                out.extend(["csv", "vti", "png", "svg"].map(String::from));
                if n <= 256 {
                    out.push("vtk".into());
                }
            }
            "none" => {}
            f if FORMATS.contains(&f) => out.push(f.to_string()),
            f => {
                return Err(roughcontact::Error::param(
                    "format",
                    f,
                    &format!("output formats are auto, none, {}", FORMATS.join(", ")),
                )
                .into())
            }
        }
    }
    out.dedup();
    Ok(out)
}

pub fn run(a: SurfaceCmd) -> Result<()> {
    a.out.check()?;
    let map = a.surface.height_map()?;
    let st = map.stats();
    let f_max = match &map.source {
        Some(SurfaceKind::Wm(p)) => Some(p.f_max()),
        _ => None,
    };
    let formats = formats(&a.format, a.surface.grid)?;
    let title = match a.surface.kind {
        super::KindArg::Wm => format!(
            "WM surface D = {}, G = {:e} m, M = {}, seed {}",
            a.surface.dimension, a.surface.roughness, a.surface.ridges, a.surface.seed
        ),
        super::KindArg::Paraboloid => format!("paraboloid R = {:e} m", a.surface.radius),
        super::KindArg::Flat => "flat surface".to_string(),
        super::KindArg::Spectral => format!(
            "spectral surface H = {}, Rq = {:e} m, seed {}",
            a.surface.hurst.unwrap_or(3.0 - a.surface.dimension),
            a.surface.rq,
            a.surface.seed
        ),
    };
    // The figure first (its data checked), then every file.
    let svg_text = if formats.iter().any(|f| f == "svg") {
        let xs = map.coords();
        let rows: Vec<Vec<f64>> = map.z.chunks(map.n).map(|r| r.to_vec()).collect();
        Some(roughcontact::plot::heatmap_svg(&title, &xs, &xs, &rows)?)
    } else {
        None
    };
    let dir = a.out.create()?;
    let topo = Topography::from_height_map(&map);
    let tag = Tag::of(&map);
    let mut files = Vec::new();
    for f in &formats {
        let path = match f.as_str() {
            "csv" => dir.write("surface.csv", &map.csv_bytes())?,
            "vtk" => dir.write("surface.vtk", map.to_vtk().as_bytes())?,
            "vti" => dir.write("surface.vti", &roughcontact::topography::vti::write(&topo))?,
            "png" => dir.write("surface.png", &height_png(&map.z, map.n, map.n, map.spacing(), map.spacing())?)?,
            "svg" => dir.write("surface.svg", svg_text.as_deref().unwrap_or_default().as_bytes())?,
            other => {
                let fmt = Format::parse(other)?;
                let bytes = match fmt {
                    Format::X3p => x3p::write_with_comment(&topo, &format!("written by roughcontact; {}", tag.text()))?,
                    _ => convention::tagged(format::write(&topo, fmt)?, fmt, &tag),
                };
                // The x y z table as surface.xyz, so that it does not replace the csv.
                let ext = if fmt == Format::Xyz { "xyz" } else { fmt.extension() };
                dir.write(&format!("surface.{ext}"), &bytes)?
            }
        };
        files.push(path);
    }
    let analysis = if a.analyse {
        let opts = Options { detrend: Detrend::Mean, ..Options::default() };
        let an = analyse(&topo, &opts)?;
        files.extend(super::analyse::write_outputs(&dir, &topo, &an, "analysis_")?);
        Some(an)
    } else {
        None
    };
    let files: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    let v = json!({
        "kind": format!("{:?}", a.surface.kind).to_lowercase(),
        "grid": map.n,
        "grid_convention": map.grid.name(),
        "periodic": map.periodic,
        "spacing": map.spacing(),
        "length": map.length,
        "f_max": f_max,
        "mean": st.mean,
        "rq": st.rq,
        "ra": st.ra,
        "peak": st.peak,
        "valley": st.valley,
        "z_max": st.z_max,
        "z_min": st.z_min,
        "rms_slope": st.rms_slope,
        "extruded_in_y": map.is_extruded_in_y(),
        "files": files,
        "formats": formats,
    });
    let mut v = v;
    if let Some(an) = &analysis {
        v["analysis"] = serde_json::to_value(an)?;
    }
    let human = format!(
        "surface: {} {} grid {n} x {n} ({}), L = {:e} m{}\n  mean   {:.6e} m\n  Rq     {:.6e} m\n  Ra     {:.6e} m\n  peak   {:.6e} m (above mean)\n  valley {:.6e} m (below mean)\n  rms slope {:.6e}\n  varies in x only: {}\nwrote {}\n",
        v["kind"].as_str().unwrap(),
        map.grid.name(),
        if map.periodic { format!("periodic, spacing L/{}", map.intervals()) } else { format!("spacing L/{}", map.intervals()) },
        map.length,
        f_max.map(|f| format!(", f_max = {f}")).unwrap_or_default(),
        st.mean, st.rq, st.ra, st.peak, st.valley, st.rms_slope,
        map.is_extruded_in_y(),
        files.join(", "),
        n = map.n,
    );
    let human = match &analysis {
        Some(an) => format!("{human}analysis (mean removed, Hann window):\n{}", super::analyse::human(an)),
        None => human,
    };
    a.out.emit(&v, &human);
    Ok(())
}
