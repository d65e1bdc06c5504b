//! Readable maps of a field on the contact plane (the half-space solvers' pressure and gap at a
//! step, and the contact mask): SVG figures with axes in µm, a title that carries the load and
//! a labelled colour bar, on a log scale where the positive values span more than two decades
//! (zeros, e.g. the pressure outside the contact, are then drawn white and the bar says so).
//! The raster is one PNG pixel per grid point embedded in the SVG, as [`super::heatmap_svg`]
//! does for heights; [`mask_png`] writes the mask alone. Nothing here is numerical beyond the
//! colour scale.

use super::height_png::base64;
use super::png_map::{encode_rgb, viridis};
use super::{plot_err, AXIS_LIMIT};
use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

/// Most decades a log colour bar shows: values below max · 10^-LOG_DECADES take its bottom colour.
pub const LOG_DECADES: f64 = 6.0;

/// How values map to colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// Linear over [lo, hi].
    Linear { lo: f64, hi: f64 },
    /// log10 over [lo, hi] (lo > 0); values ≤ 0 are drawn white.
    Log { lo: f64, hi: f64 },
}

impl Scale {
    /// Log when every value is ≥ 0 and the positive ones span more than two decades (the
    /// bottom at most [`LOG_DECADES`] below the top); otherwise linear over the finite values.
    pub fn for_values(values: &[f64]) -> Scale {
        let finite = || values.iter().copied().filter(|v| v.is_finite());
        let lo = finite().fold(f64::INFINITY, f64::min);
        let hi = finite().fold(f64::NEG_INFINITY, f64::max);
        let lo_pos = finite().filter(|v| *v > 0.0).fold(f64::INFINITY, f64::min);
        if lo >= 0.0 && hi > 0.0 && hi / lo_pos > 100.0 {
            Scale::Log { lo: lo_pos.max(hi * 10f64.powf(-LOG_DECADES)), hi }
        } else if hi > lo {
            Scale::Linear { lo, hi }
        } else {
            // One value (or none): a range around it.
            let v = if lo.is_finite() { lo } else { 0.0 };
            let d = if v == 0.0 { 1.0 } else { v.abs() * 0.5 };
            Scale::Linear { lo: v - d, hi: v + d }
        }
    }

    /// The colour of `v`: viridis over the scale, white for v ≤ 0 on a log scale, grey for
    /// a value that is not finite.
    pub fn colour(&self, v: f64) -> [u8; 3] {
        if !v.is_finite() {
            return [128; 3];
        }
        match *self {
            Scale::Linear { lo, hi } => viridis((v - lo) / (hi - lo)),
            Scale::Log { .. } if v <= 0.0 => [255; 3],
            Scale::Log { lo, hi } => viridis((v.log10() - lo.log10()) / (hi.log10() - lo.log10())),
        }
    }
}

/// A field on the rows × cols grid (row-major, row i along x at x = i · spacing, column j
/// along y), to be drawn by [`field_map_svg`].
#[derive(Debug, Clone, Copy)]
pub struct FieldMap<'a> {
    pub title: &'a str,
    pub values: &'a [f64],
    pub rows: usize,
    pub cols: usize,
    /// Grid spacing (m).
    pub spacing: f64,
    /// Caption of the colour bar with its unit, e.g. "p (Pa)".
    pub label: &'a str,
    /// Displayed value = value × factor (e.g. 1e9 for a length in nm).
    pub factor: f64,
}

/// `text` for a PNG text chunk (ISO 8859-1): δ spelled out, other characters beyond it as '?'.
fn latin1(text: &str) -> String {
    text.replace('δ', "delta").chars().map(|c| if (c as u32) < 256 { c } else { '?' }).collect()
}

/// RGB rows of `values` (row i along x to the right, column j along y upwards).
fn raster(rows: usize, cols: usize, colour: impl Fn(usize) -> [u8; 3]) -> Vec<u8> {
    let mut rgb = Vec::with_capacity(rows * cols * 3);
    for line in 0..cols {
        let j = cols - 1 - line;
        for i in 0..rows {
            rgb.extend_from_slice(&colour(i * cols + j));
        }
    }
    rgb
}

fn check(title: &str, len: usize, rows: usize, cols: usize, spacing: f64) -> Result<()> {
    let fail = |detail: String| Error::Numerical { context: format!("figure '{title}'"), detail };
    if rows < 2 || cols < 2 || len != rows * cols {
        return Err(fail(format!("a map needs at least 2 x 2 points, got {len} values for {rows} x {cols}")));
    }
    let extent = spacing * rows.max(cols) as f64 * 1e6;
    if !(spacing > 0.0 && extent.is_finite() && extent <= AXIS_LIMIT) {
        return Err(fail(format!("a grid spacing of {spacing:e} m cannot be plotted; nothing was written")));
    }
    Ok(())
}

/// The SVG of a map: the raster `rgb` (rows × cols pixels) on axes in µm, the title, and a
/// colour bar drawn by `bar` on the right.
fn frame(
    title: &str,
    rows: usize,
    cols: usize,
    spacing: f64,
    rgb: &[u8],
    bar: impl FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> Result<()>,
) -> Result<String> {
    let png = encode_rgb(rgb, rows, cols, &[("Title", latin1(title))], None)
        .map_err(|e| Error::Other(format!("PNG encoding failed: {e}")))?;
    let (x1, y1) = (rows as f64 * spacing * 1e6, cols as f64 * spacing * 1e6);
    let mut svg = String::new();
    let image;
    {
        let root = SVGBackend::with_string(&mut svg, (860, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (main, side) = root.split_horizontally(680);
        let mut chart = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..x1, 0.0..y1)
            .map_err(plot_err)?;
        chart.configure_mesh().disable_mesh().x_desc("x (µm)").y_desc("y (µm)").draw().map_err(plot_err)?;
        let (px, py) = chart.plotting_area().get_pixel_range();
        image = format!(
            "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" href=\"data:image/png;base64,{}\"/>\n",
            px.start,
            py.start,
            px.end - px.start,
            py.end - py.start,
            base64(&png)
        );
        bar(&side)?;
        root.present().map_err(plot_err)?;
    }
    match svg.rfind("</svg>") {
        Some(k) => svg.insert_str(k, &image),
        None => return Err(Error::Other("plotting failed: no </svg> element".into())),
    }
    Ok(svg)
}

/// The SVG text of a field map: axes in µm, `title`, and a colour bar captioned `label` on the
/// scale of [`Scale::for_values`] (log: ticks at decades, "white: 0" below it).
pub fn field_map_svg(m: &FieldMap) -> Result<String> {
    check(m.title, m.values.len(), m.rows, m.cols, m.spacing)?;
    if !(m.factor.is_finite() && m.factor > 0.0) {
        return Err(Error::param("factor", m.factor, "must be finite and > 0"));
    }
    let scale = Scale::for_values(m.values);
    let rgb = raster(m.rows, m.cols, |k| scale.colour(m.values[k]));
    let f = m.factor;
    frame(m.title, m.rows, m.cols, m.spacing, &rgb, |side| {
        let (bar_area, note) = side.split_vertically(640);
        let steps = 100;
        match scale {
            Scale::Linear { lo, hi } => {
                let mut cb = ChartBuilder::on(&bar_area)
                    .margin_top(50)
                    .margin_bottom(20)
                    .margin_right(10)
                    .y_label_area_size(95)
                    .caption(m.label, ("sans-serif", 16))
                    .build_cartesian_2d(0.0..1.0, lo * f..hi * f)
                    .map_err(plot_err)?;
                cb.configure_mesh()
                    .disable_mesh()
                    .disable_x_axis()
                    .y_label_style(("sans-serif", 14))
                    .y_label_formatter(&|v| format!("{v:.3}"))
                    .draw()
                    .map_err(plot_err)?;
                cb.draw_series((0..steps).map(|k| {
                    let (a, b) =
                        (lo + (hi - lo) * k as f64 / steps as f64, lo + (hi - lo) * (k + 1) as f64 / steps as f64);
                    let c = scale.colour(0.5 * (a + b));
                    Rectangle::new([(0.0, a * f), (1.0, b * f)], RGBColor(c[0], c[1], c[2]).filled())
                }))
                .map_err(plot_err)?;
            }
            Scale::Log { lo, hi } => {
                let mut cb = ChartBuilder::on(&bar_area)
                    .margin_top(50)
                    .margin_bottom(20)
                    .margin_right(10)
                    .y_label_area_size(95)
                    .caption(format!("{} (log)", m.label), ("sans-serif", 16))
                    .build_cartesian_2d(0.0..1.0, (lo * f..hi * f).log_scale())
                    .map_err(plot_err)?;
                cb.configure_mesh()
                    .disable_mesh()
                    .disable_x_axis()
                    .y_label_style(("sans-serif", 14))
                    .y_label_formatter(&|v| format!("{v:.1e}"))
                    .draw()
                    .map_err(plot_err)?;
                let (la, lb) = (lo.log10(), hi.log10());
                cb.draw_series((0..steps).map(|k| {
                    let a = 10f64.powf(la + (lb - la) * k as f64 / steps as f64);
                    let b = 10f64.powf(la + (lb - la) * (k + 1) as f64 / steps as f64);
                    let c = scale.colour((a * b).sqrt());
                    Rectangle::new([(0.0, a * f), (1.0, b * f)], RGBColor(c[0], c[1], c[2]).filled())
                }))
                .map_err(plot_err)?;
                note.draw_text("white: 0", &("sans-serif", 14).into_font().color(&BLACK), (20, 10))
                    .map_err(plot_err)?;
            }
        }
        Ok(())
    })
}

/// The SVG text of a contact mask (`mask[k]`: grid point k in contact): black in contact,
/// white elsewhere, axes in µm, a two-entry legend.
pub fn mask_svg(title: &str, mask: &[bool], rows: usize, cols: usize, spacing: f64) -> Result<String> {
    check(title, mask.len(), rows, cols, spacing)?;
    let rgb = raster(rows, cols, |k| if mask[k] { [0; 3] } else { [255; 3] });
    frame(title, rows, cols, spacing, &rgb, |side| {
        let font = ("sans-serif", 15).into_font().color(&BLACK);
        for (k, (fill, text)) in [(BLACK, "in contact"), (WHITE, "not in contact")].into_iter().enumerate() {
            let y = 80 + 40 * k as i32;
            side.draw(&Rectangle::new([(10, y), (34, y + 24)], fill.filled())).map_err(plot_err)?;
            side.draw(&Rectangle::new([(10, y), (34, y + 24)], BLACK.stroke_width(1))).map_err(plot_err)?;
            side.draw_text(text, &font, (42, y + 4)).map_err(plot_err)?;
        }
        Ok(())
    })
}

/// The contact mask as a PNG (one pixel per grid point, black in contact), written atomically.
pub fn mask_png(path: &Path, title: &str, mask: &[bool], rows: usize, cols: usize) -> Result<()> {
    if rows == 0 || cols == 0 || mask.len() != rows * cols {
        return Err(Error::param("contact mask", mask.len(), &format!("needs {rows} x {cols} values")));
    }
    let rgb = raster(rows, cols, |k| if mask[k] { [0; 3] } else { [255; 3] });
    let in_contact = mask.iter().filter(|m| **m).count();
    let texts = [("Title", latin1(title)), ("In contact", format!("{in_contact} of {}", mask.len()))];
    let bytes = encode_rgb(&rgb, rows, cols, &texts, None)
        .map_err(|e| Error::Other(format!("PNG encoding of {}: {e}", path.display())))?;
    crate::report::write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_is_log_where_positive_values_span_decades_and_zeros_are_white() {
        // A pressure: zero outside the contact, 1e6..1e9 Pa inside.
        let p = [0.0, 1e6, 1e7, 1e9];
        let s = Scale::for_values(&p);
        assert_eq!(s, Scale::Log { lo: 1e6, hi: 1e9 });
        assert_eq!(s.colour(0.0), [255; 3]);
        assert_eq!(s.colour(1e9), viridis(1.0));
        // The middle decade is the middle colour.
        assert_eq!(s.colour(10f64.powf(7.5)), viridis(0.5));
        // More than LOG_DECADES: the bottom is 1e-6 of the top.
        assert_eq!(Scale::for_values(&[1e-20, 1.0]), Scale::Log { lo: 1e-6, hi: 1.0 });
        // One decade, or negative values: linear.
        assert_eq!(Scale::for_values(&[1.0, 5.0]), Scale::Linear { lo: 1.0, hi: 5.0 });
        assert_eq!(Scale::for_values(&[-1.0, 1e3]), Scale::Linear { lo: -1.0, hi: 1e3 });
    }

    #[test]
    fn maps_carry_axes_title_and_a_labelled_bar() {
        let (rows, cols) = (8, 6);
        let values: Vec<f64> =
            (0..rows * cols).map(|k| if k % 3 == 0 { 0.0 } else { 10f64.powi(k as i32 % 7 + 3) }).collect();
        let m = FieldMap {
            title: "pressure at δ = 2e-9 m, P = 1e-3 N",
            values: &values,
            rows,
            cols,
            spacing: 1e-7,
            label: "p (Pa)",
            factor: 1.0,
        };
        let svg = field_map_svg(&m).unwrap();
        for text in ["x (µm)", "y (µm)", "p (Pa) (log)", "P = 1e-3 N", "white: 0", "data:image/png;base64,"] {
            assert!(svg.contains(text), "{text} missing");
        }
        let mask: Vec<bool> = values.iter().map(|v| *v > 0.0).collect();
        let svg = mask_svg("contact", &mask, rows, cols, 1e-7).unwrap();
        assert!(svg.contains("in contact") && svg.contains("x (µm)"));
        assert!(field_map_svg(&FieldMap { rows: 7, ..m }).is_err());
    }
}
