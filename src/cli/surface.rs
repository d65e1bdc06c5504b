//! `roughcontact surface`: generate a height map, write surface.csv, surface.vtk and
//! surface.svg, print its statistics.

use super::{OutputArgs, SurfaceArgs};
use anyhow::Result;
use clap::Args;
use roughcontact::surface::SurfaceKind;
use serde_json::json;

#[derive(Args, Debug)]
pub struct SurfaceCmd {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

pub fn run(a: SurfaceCmd) -> Result<()> {
    a.out.check()?;
    let map = a.surface.height_map()?;
    let st = map.stats();
    let f_max = match &map.source {
        Some(SurfaceKind::Wm(p)) => Some(p.f_max()),
        _ => None,
    };
    let dir = a.out.create()?;
    let csv = dir.write("surface.csv", map.to_csv().as_bytes())?;
    let vtk = dir.write("surface.vtk", map.to_vtk().as_bytes())?;
    let svg = dir.file("surface.svg");
    let xs = map.coords();
    let rows: Vec<Vec<f64>> = (0..map.n).map(|i| (0..map.n).map(|j| map.at(i, j)).collect()).collect();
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
    roughcontact::plot::heatmap(&svg, &title, &xs, &xs, &rows)?;
    let files: Vec<String> = [csv, vtk, svg].iter().map(|p| p.display().to_string()).collect();
    let v = json!({
        "kind": format!("{:?}", a.surface.kind).to_lowercase(),
        "grid": map.n,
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
    });
    let human = format!(
        "surface: {} grid {n} x {n}, L = {:e} m{}\n  mean   {:.6e} m\n  Rq     {:.6e} m\n  Ra     {:.6e} m\n  peak   {:.6e} m (above mean)\n  valley {:.6e} m (below mean)\n  rms slope {:.6e}\n  varies in x only: {}\nwrote {}\n",
        v["kind"].as_str().unwrap(),
        map.length,
        f_max.map(|f| format!(", f_max = {f}")).unwrap_or_default(),
        st.mean, st.rq, st.ra, st.peak, st.valley, st.rms_slope,
        map.is_extruded_in_y(),
        files.join(", "),
        n = map.n,
    );
    a.out.emit(&v, &human);
    Ok(())
}
