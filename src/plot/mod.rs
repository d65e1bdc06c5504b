//! Figures as SVG files (plotters' SVG backend: no system fonts needed).
//!
//! Two kinds cover the toolkit: [`LinePlot`] (curves on linear or log axes, solid or dashed,
//! with markers and arrows) and [`heatmap`] (a height map with a colour bar). Files are
//! written atomically through [`crate::report::write_atomic`].

pub mod map;
pub mod png_map;

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

/// Line style of a series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    Solid,
    Dashed,
    /// Markers only.
    Points,
    /// Line with markers.
    LinePoints,
}

/// One curve of a [`LinePlot`].
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Index into the palette; series with the same colour index share a colour.
    pub colour: usize,
}

/// An arrow from one point to another (e.g. a jump in a frequency-response curve).
#[derive(Debug, Clone)]
pub struct Arrow {
    pub from: (f64, f64),
    pub to: (f64, f64),
    pub colour: usize,
}

/// A 2D line plot.
#[derive(Debug, Clone, Default)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
    pub arrows: Vec<Arrow>,
    /// Fixed axis ranges; computed from the data when `None`.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Canvas size in pixels (default 900 × 600).
    pub size: Option<(u32, u32)>,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The palette colour with index `i` (wraps around).
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

impl LinePlot {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> LinePlot {
        LinePlot { title: title.into(), x_label: x_label.into(), y_label: y_label.into(), ..Default::default() }
    }

    pub fn log_log(mut self) -> Self {
        self.log_x = true;
        self.log_y = true;
        self
    }

    /// Add a series; returns `self` for chaining.
    pub fn with(mut self, label: &str, points: Vec<(f64, f64)>, style: Style, colour: usize) -> Self {
        self.add(label, points, style, colour);
        self
    }

    pub fn add(&mut self, label: &str, points: Vec<(f64, f64)>, style: Style, colour: usize) {
        self.series.push(Series { label: label.into(), points, style, colour });
    }

    fn usable(&self, p: &(f64, f64)) -> bool {
        p.0.is_finite() && p.1.is_finite() && (!self.log_x || p.0 > 0.0) && (!self.log_y || p.1 > 0.0)
    }

    fn range(&self, pick: impl Fn(&(f64, f64)) -> f64, log: bool) -> (f64, f64) {
        let vals: Vec<f64> =
            self.series.iter().flat_map(|s| s.points.iter()).filter(|p| self.usable(p)).map(&pick).collect();
        let (mut lo, mut hi) = vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        if !lo.is_finite() {
            return if log { (1e-3, 1.0) } else { (0.0, 1.0) };
        }
        if log {
            if hi <= lo * 1.0001 {
                lo /= 2.0;
                hi *= 2.0;
            }
            (lo / 1.1, hi * 1.1)
        } else {
            if hi - lo <= 1e-300 + 1e-12 * hi.abs() {
                let d = if hi.abs() > 0.0 { 0.1 * hi.abs() } else { 1.0 };
                lo -= d;
                hi += d;
            }
            let pad = 0.04 * (hi - lo);
            (lo - pad, hi + pad)
        }
    }

    /// Render to an SVG string.
    pub fn to_svg(&self) -> Result<String> {
        let (w, h) = self.size.unwrap_or((900, 600));
        let xr = self.x_range.unwrap_or_else(|| self.range(|p| p.0, self.log_x));
        let yr = self.y_range.unwrap_or_else(|| self.range(|p| p.1, self.log_y));
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_err)?;
            let mut builder = ChartBuilder::on(&root);
            builder.caption(&self.title, ("sans-serif", 22)).margin(15).x_label_area_size(50).y_label_area_size(80);
            match (self.log_x, self.log_y) {
                (false, false) => {
                    let mut chart = builder.build_cartesian_2d(xr.0..xr.1, yr.0..yr.1).map_err(plot_err)?;
                    chart.configure_mesh().x_desc(&self.x_label).y_desc(&self.y_label).draw().map_err(plot_err)?;
                    self.draw_series(&mut chart)?;
                }
                (true, true) => {
                    let mut chart = builder
                        .build_cartesian_2d((xr.0..xr.1).log_scale(), (yr.0..yr.1).log_scale())
                        .map_err(plot_err)?;
                    chart
                        .configure_mesh()
                        .x_desc(&self.x_label)
                        .y_desc(&self.y_label)
                        .x_label_formatter(&|v| format!("{v:.1e}"))
                        .y_label_formatter(&|v| format!("{v:.1e}"))
                        .draw()
                        .map_err(plot_err)?;
                    self.draw_series(&mut chart)?;
                }
                (true, false) => {
                    let mut chart =
                        builder.build_cartesian_2d((xr.0..xr.1).log_scale(), yr.0..yr.1).map_err(plot_err)?;
                    chart
                        .configure_mesh()
                        .x_desc(&self.x_label)
                        .y_desc(&self.y_label)
                        .x_label_formatter(&|v| format!("{v:.1e}"))
                        .draw()
                        .map_err(plot_err)?;
                    self.draw_series(&mut chart)?;
                }
                (false, true) => {
                    let mut chart =
                        builder.build_cartesian_2d(xr.0..xr.1, (yr.0..yr.1).log_scale()).map_err(plot_err)?;
                    chart
                        .configure_mesh()
                        .x_desc(&self.x_label)
                        .y_desc(&self.y_label)
                        .y_label_formatter(&|v| format!("{v:.1e}"))
                        .draw()
                        .map_err(plot_err)?;
                    self.draw_series(&mut chart)?;
                }
            }
            root.present().map_err(plot_err)?;
        }
        Ok(svg)
    }

    fn draw_series<'a, X, Y>(&self, chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>) -> Result<()>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let mut any_label = false;
        for s in &self.series {
            let c = colour(s.colour);
            // Split at unusable points (NaN, non-positive on log axes) so gaps stay gaps.
            let mut segments: Vec<Vec<(f64, f64)>> = vec![vec![]];
            for p in &s.points {
                if self.usable(p) {
                    segments.last_mut().unwrap().push(*p);
                } else if !segments.last().unwrap().is_empty() {
                    segments.push(vec![]);
                }
            }
            let mut first = true;
            for seg in segments.iter().filter(|s| !s.is_empty()) {
                let line = matches!(s.style, Style::Solid | Style::LinePoints);
                let anno = if line {
                    Some(chart.draw_series(LineSeries::new(seg.clone(), c.stroke_width(2))).map_err(plot_err)?)
                } else if s.style == Style::Dashed {
                    Some(
                        chart
                            .draw_series(DashedLineSeries::new(seg.clone(), 8, 5, c.stroke_width(2)))
                            .map_err(plot_err)?,
                    )
                } else {
                    None
                };
                let anno = if matches!(s.style, Style::Points | Style::LinePoints) {
                    Some(chart.draw_series(seg.iter().map(|&p| Circle::new(p, 3, c.filled()))).map_err(plot_err)?)
                } else {
                    anno
                };
                if first && !s.label.is_empty() {
                    if let Some(a) = anno {
                        any_label = true;
                        a.label(s.label.clone())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
                    }
                }
                first = false;
            }
        }
        for a in &self.arrows {
            let c = colour(a.colour);
            chart
                .draw_series(std::iter::once(PathElement::new(vec![a.from, a.to], c.stroke_width(2))))
                .map_err(plot_err)?;
            chart.draw_series(std::iter::once(TriangleMarker::new(a.to, 6, c.filled()))).map_err(plot_err)?;
        }
        if any_label {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(plot_err)?;
        }
        Ok(())
    }

    /// Render and write atomically to `path`.
    pub fn save(&self, path: &Path) -> Result<()> {
        crate::report::write_atomic(path, self.to_svg()?.as_bytes())
    }
}

pub(crate) fn plot_err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Other(format!("plotting failed: {e:?}"))
}

/// A height map `z[i][j]` at `x[i]`, `y[j]` as a colour image with a colour bar; axes in µm,
/// heights in nm. Written atomically to `path` as SVG.
pub fn heatmap(path: &Path, title: &str, x: &[f64], y: &[f64], z: &[Vec<f64>]) -> Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (main, bar) = root.split_horizontally(680);
        let (x0, x1) = (x[0] * 1e6, x[x.len() - 1] * 1e6);
        let (y0, y1) = (y[0] * 1e6, y[y.len() - 1] * 1e6);
        let zmin = z.iter().flatten().cloned().fold(f64::INFINITY, f64::min);
        let zmax = z.iter().flatten().cloned().fold(f64::NEG_INFINITY, f64::max);
        let span = if zmax > zmin { zmax - zmin } else { 1.0 };
        let cmap = |v: f64| ViridisRGB::get_color(((v - zmin) / span).clamp(0.0, 1.0));
        let mut chart = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_err)?;
        chart.configure_mesh().disable_mesh().x_desc("x (µm)").y_desc("y (µm)").draw().map_err(plot_err)?;
        let nx = x.len();
        let ny = y.len();
        let half = |v: &[f64], i: usize, n: usize| -> (f64, f64) {
            let lo = if i == 0 { v[0] } else { 0.5 * (v[i - 1] + v[i]) };
            let hi = if i + 1 == n { v[n - 1] } else { 0.5 * (v[i] + v[i + 1]) };
            // Overlap neighbours slightly so anti-aliasing leaves no seams.
            let pad = 0.02 * (hi - lo);
            ((lo - pad) * 1e6, (hi + pad) * 1e6)
        };
        chart
            .draw_series((0..nx).flat_map(|i| (0..ny).map(move |j| (i, j))).map(|(i, j)| {
                let (xa, xb) = half(x, i, nx);
                let (ya, yb) = half(y, j, ny);
                Rectangle::new([(xa, ya), (xb, yb)], cmap(z[i][j]).filled())
            }))
            .map_err(plot_err)?;
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(50)
            .margin_bottom(60)
            .margin_right(10)
            .y_label_area_size(70)
            .caption("z (nm)", ("sans-serif", 16))
            .build_cartesian_2d(0.0..1.0, zmin * 1e9..(zmin + span) * 1e9)
            .map_err(plot_err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_style(("sans-serif", 14))
            .y_label_formatter(&|v| format!("{v:.2}"))
            .draw()
            .map_err(plot_err)?;
        let steps = 100;
        cb.draw_series((0..steps).map(|k| {
            let a = zmin + span * k as f64 / steps as f64;
            let b = zmin + span * (k + 1) as f64 / steps as f64;
            Rectangle::new([(0.0, a * 1e9), (1.0, b * 1e9)], cmap(0.5 * (a + b)).filled())
        }))
        .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    crate::report::write_atomic(path, svg.as_bytes())
}

/// Several [`LinePlot`]s side by side in one SVG (left to right), e.g. a log-log fit with its
/// local exponent beside it. Each panel keeps its own size.
pub fn side_by_side(plots: &[&LinePlot]) -> Result<String> {
    let mut body = String::new();
    let (mut x, mut height) = (0u32, 0u32);
    for p in plots {
        let (w, h) = p.size.unwrap_or((900, 600));
        let svg = p.to_svg()?;
        let start = svg.find("<svg").ok_or_else(|| Error::Other("plotting failed: no <svg> element".into()))?;
        body.push_str(&format!("<svg x=\"{x}\" y=\"0\" {}", &svg[start + 5..]));
        body.push('\n');
        x += w;
        height = height.max(h);
    }
    Ok(format!(
        "<svg width=\"{x}\" height=\"{height}\" viewBox=\"0 0 {x} {height}\" xmlns=\"http://www.w3.org/2000/svg\">\n{body}</svg>\n"
    ))
}
