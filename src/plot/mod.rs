//! Figures as SVG files (plotters' SVG backend: no system fonts needed).
//!
//! Two kinds cover the toolkit: [`LinePlot`] (curves on linear or log axes, solid or dashed,
//! with markers and arrows) and [`heatmap`] (a height map with a colour bar). Files are
//! written atomically through [`crate::report::write_atomic`]. Contact-plane fields (pressure,
//! gap, contact mask) with a log colour bar: [`field_map`].

pub mod field_map;
pub mod height_png;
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

    /// Render to an SVG string. The axis ranges are checked first ([`check_axis`]): a figure
    /// whose data cannot be drawn is an error, never a hang or a panic in the plotting code.
    pub fn to_svg(&self) -> Result<String> {
        let (w, h) = self.size.unwrap_or((900, 600));
        let xr = self.x_range.unwrap_or_else(|| self.range(|p| p.0, self.log_x));
        let yr = self.y_range.unwrap_or_else(|| self.range(|p| p.1, self.log_y));
        check_axis(&self.title, "x", xr, self.log_x)?;
        check_axis(&self.title, "y", yr, self.log_y)?;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_err)?;
            let mut builder = ChartBuilder::on(&root);
            builder.caption(&self.title, ("sans-serif", 22)).margin(15).x_label_area_size(45).y_label_area_size(68);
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
                        .x_label_formatter(&|v| log_label(*v, xr))
                        .y_label_formatter(&|v| log_label(*v, yr))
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
                        .x_label_formatter(&|v| log_label(*v, xr))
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
                        .y_label_formatter(&|v| log_label(*v, yr))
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
                        let a = a.label(s.label.clone());
                        match s.style {
                            Style::Solid => {
                                a.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
                            }
                            Style::Dashed => {
                                a.legend(move |(x, y)| {
                                    EmptyElement::at((x, y))
                                        + PathElement::new(vec![(0, 0), (7, 0)], c.stroke_width(2))
                                        + PathElement::new(vec![(13, 0), (20, 0)], c.stroke_width(2))
                                });
                            }
                            Style::Points => {
                                a.legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
                            }
                            Style::LinePoints => {
                                a.legend(move |(x, y)| {
                                    EmptyElement::at((x, y))
                                        + PathElement::new(vec![(0, 0), (20, 0)], c.stroke_width(2))
                                        + Circle::new((10, 0), 3, c.filled())
                                });
                            }
                        }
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

/// Tick label on a log axis spanning `range`: only decades when the axis spans more than about
/// one and a half decades (every k-th decade so that at most 8 are labelled), else the ticks
/// with mantissa 1, 2 or 5; other ticks get no label, so that labels never run into each other.
pub fn log_label(v: f64, range: (f64, f64)) -> String {
    if !(v > 0.0) || !(range.0 > 0.0) || !(range.1 > range.0) {
        return String::new();
    }
    let decades = (range.1 / range.0).log10();
    let e = v.log10().round();
    let is_decade = (v.log10() - e).abs() < 1e-9;
    if decades > 1.5 {
        let every = (decades / 8.0).ceil().max(1.0) as i64;
        return if is_decade && (e as i64).rem_euclid(every) == 0 { format!("1e{}", e as i64) } else { String::new() };
    }
    let m = v / 10f64.powf(v.log10().floor());
    let mr = m.round();
    if (m - mr).abs() < 1e-6 && [1.0, 2.0, 5.0].contains(&mr) {
        format!("{v:.1e}")
    } else {
        String::new()
    }
}

/// The largest magnitude an axis may reach, and the smallest span (linear) or lowest value
/// (log) it may have: beyond them the tick computation of the plotting library loops for
/// ever or overflows. Data outside is refused with an error naming the figure.
pub const AXIS_LIMIT: f64 = 1e250;
/// The most decades a log axis may span.
pub const MAX_DECADES: f64 = 100.0;

/// Check that the range `(lo, hi)` of axis `axis` of figure `title` can be drawn: finite,
/// increasing, within [`AXIS_LIMIT`], a span the ticks can resolve and, on a log axis,
/// positive and at most [`MAX_DECADES`] decades.
pub fn check_axis(title: &str, axis: &str, (lo, hi): (f64, f64), log: bool) -> Result<()> {
    let fail = |why: &str| {
        Err(Error::Numerical {
            context: format!("figure '{title}'"),
            detail: format!("the {axis} values span [{lo:e}, {hi:e}]: {why}; nothing was written"),
        })
    };
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return fail("not a finite increasing range");
    }
    let big = lo.abs().max(hi.abs());
    if big > AXIS_LIMIT {
        return fail(&format!("magnitudes above {AXIS_LIMIT:e} cannot be plotted"));
    }
    if log {
        if lo < 1.0 / AXIS_LIMIT {
            return fail(&format!("values below {:e} cannot be plotted on a log axis", 1.0 / AXIS_LIMIT));
        }
        if (hi / lo).log10() > MAX_DECADES {
            return fail(&format!("more than {MAX_DECADES} decades on a log axis"));
        }
    } else if !(hi - lo > 1e-12 * big && hi - lo > 1.0 / AXIS_LIMIT) {
        return fail("a span too small to resolve in double precision");
    }
    Ok(())
}

pub(crate) fn plot_err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Other(format!("plotting failed: {e:?}"))
}

/// A height map `z[i][j]` at `x[i]`, `y[j]` as a colour image with a colour bar; axes in µm,
/// heights in nm. Written atomically to `path` as SVG.
pub fn heatmap(path: &Path, title: &str, x: &[f64], y: &[f64], z: &[Vec<f64>]) -> Result<()> {
    crate::report::write_atomic(path, heatmap_svg(title, x, y, z)?.as_bytes())
}

/// The SVG text of [`heatmap`]; its data are checked first ([`check_axis`]; every height
/// finite), so an error comes before anything is drawn or written.
pub fn heatmap_svg(title: &str, x: &[f64], y: &[f64], z: &[Vec<f64>]) -> Result<String> {
    let fail = |detail: String| Error::Numerical { context: format!("figure '{title}'"), detail };
    if x.len() < 2 || y.len() < 2 || z.len() != x.len() || z.iter().any(|r| r.len() != y.len()) {
        return Err(fail(format!(
            "a height map needs at least 2 x 2 points and one z per (x, y), got {} x {}",
            x.len(),
            y.len()
        )));
    }
    if let Some(v) = z.iter().flatten().find(|v| !v.is_finite()) {
        return Err(fail(format!("a height is {v}; nothing was written")));
    }
    let zmin = z.iter().flatten().cloned().fold(f64::INFINITY, f64::min);
    let zmax = z.iter().flatten().cloned().fold(f64::NEG_INFINITY, f64::max);
    let (xb, zb) = (x.iter().chain(y).fold(0.0, |m: f64, v| m.max(v.abs())), zmin.abs().max(zmax.abs()));
    if !(xb <= AXIS_LIMIT * 1e-6 && zb <= AXIS_LIMIT * 1e-9) {
        return Err(fail(format!(
            "coordinates up to {xb:e} m and heights up to {zb:e} m cannot be plotted; nothing was written"
        )));
    }
    let flat = !(zmax - zmin > 1e-12 * zmax.abs().max(zmin.abs()) && zmax - zmin > 1.0 / AXIS_LIMIT);
    let span = if flat { zmax.abs().max(1e-9) } else { zmax - zmin };
    check_axis(title, "x (µm)", (x[0] * 1e6, x[x.len() - 1] * 1e6), false)?;
    check_axis(title, "y (µm)", (y[0] * 1e6, y[y.len() - 1] * 1e6), false)?;
    check_axis(title, "z (nm)", (zmin * 1e9, (zmin + span) * 1e9), false)?;
    let mut svg = String::new();
    let image;
    {
        let root = SVGBackend::with_string(&mut svg, (820, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (main, bar) = root.split_horizontally(680);
        let (x0, x1) = (x[0] * 1e6, x[x.len() - 1] * 1e6);
        let (y0, y1) = (y[0] * 1e6, y[y.len() - 1] * 1e6);
        let cmap = |v: f64| ViridisRGB::get_color(((v - zmin) / span).clamp(0.0, 1.0));
        let mut chart = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_err)?;
        chart.configure_mesh().disable_mesh().x_desc("x (µm)").y_desc("y (µm)").draw().map_err(plot_err)?;
        // The map itself: one PNG pixel per grid point, embedded below as an <image>.
        let (nx, ny) = (x.len(), y.len());
        let flat: Vec<f64> = z.iter().flat_map(|row| row.iter().cloned()).collect();
        let (dx, dy) = ((x[nx - 1] - x[0]) / (nx.max(2) - 1) as f64, (y[ny - 1] - y[0]) / (ny.max(2) - 1) as f64);
        let png =
            height_png::height_png(&flat, nx, ny, dx.abs().max(f64::MIN_POSITIVE), dy.abs().max(f64::MIN_POSITIVE))?;
        let (px, py) = chart.plotting_area().get_pixel_range();
        image = format!(
            "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" href=\"data:image/png;base64,{}\"/>\n",
            px.start,
            py.start,
            px.end - px.start,
            py.end - py.start,
            height_png::base64(&png)
        );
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
    match svg.rfind("</svg>") {
        Some(k) => svg.insert_str(k, &image),
        None => return Err(Error::Other("plotting failed: no </svg> element".into())),
    }
    Ok(svg)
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
