//! The (Ω, F̂) map figure: regions shaded (bistable between fold curves, contact loss beyond
//! the grazing curve, Taylor adequate below the Taylor boundary), the curves drawn and the
//! cusps marked. A curve that ends on the box is closed along the box edge on the side its
//! region lies (contact loss: towards high F̂; Taylor adequate: towards low F̂).

use super::{colour, plot_err};
use crate::dynamics::map::{Map, MapCurve};
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

/// The box [Ω_min, Ω_max] × [F̂_min, F̂_max].
#[derive(Debug, Clone, Copy)]
pub struct MapBox {
    pub omega: (f64, f64),
    pub force: (f64, f64),
}

impl MapBox {
    /// Perimeter coordinate in [0, 4), counter-clockwise from (Ω_min, F̂_min).
    fn perimeter(&self, p: (f64, f64)) -> f64 {
        let (x, y) = (
            (p.0 - self.omega.0) / (self.omega.1 - self.omega.0),
            (p.1 - self.force.0) / (self.force.1 - self.force.0),
        );
        let d = [y.abs(), (1.0 - x).abs(), (1.0 - y).abs(), x.abs()];
        let edge = (0..4).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap();
        match edge {
            0 => x.clamp(0.0, 1.0),
            1 => 1.0 + y.clamp(0.0, 1.0),
            2 => 2.0 + (1.0 - x).clamp(0.0, 1.0),
            _ => 3.0 + (1.0 - y).clamp(0.0, 1.0),
        }
    }

    fn corner(&self, k: usize) -> (f64, f64) {
        [
            (self.omega.0, self.force.0),
            (self.omega.1, self.force.0),
            (self.omega.1, self.force.1),
            (self.omega.0, self.force.1),
        ][k % 4]
    }

    /// The corners passed going from perimeter coordinate a to b, counter-clockwise or not.
    fn corners_between(&self, a: f64, b: f64, ccw: bool) -> Vec<(f64, f64)> {
        let mut out = vec![];
        if ccw {
            let end = if b >= a { b } else { b + 4.0 };
            let mut k = a.floor() as usize + 1;
            while (k as f64) < end {
                out.push(self.corner(k));
                k += 1;
            }
        } else {
            let end = if b <= a { b } else { b - 4.0 };
            let mut k = a.ceil() as i64 - 1;
            while (k as f64) > end {
                out.push(self.corner(k.rem_euclid(4) as usize));
                k -= 1;
            }
        }
        out
    }

    /// The region bounded by `points` (ends on the box) and the box edge on the high-F̂
    /// (`upper`) or low-F̂ side.
    pub fn close(&self, points: &[(f64, f64)], upper: bool) -> Vec<(f64, f64)> {
        let (Some(&first), Some(&last)) = (points.first(), points.last()) else { return vec![] };
        let (a, b) = (self.perimeter(last), self.perimeter(first));
        let mean = |c: &[(f64, f64)]| c.iter().map(|p| p.1).sum::<f64>() / c.len().max(1) as f64;
        let (ccw, cw) = (self.corners_between(a, b, true), self.corners_between(a, b, false));
        let pick_ccw = if ccw.is_empty() || cw.is_empty() {
            let mid = |c: &[(f64, f64)]| if c.is_empty() { 0.5 * (first.1 + last.1) } else { mean(c) };
            (mid(&ccw) > mid(&cw)) == upper
        } else {
            (mean(&ccw) > mean(&cw)) == upper
        };
        let mut poly = points.to_vec();
        poly.extend(if pick_ccw { ccw } else { cw });
        poly
    }
}

fn xy(c: &MapCurve) -> Vec<(f64, f64)> {
    c.points.iter().map(|p| (p.omega, p.force)).collect()
}

/// Draw the map to an SVG string.
pub fn map_svg(map: &Map, bx: MapBox, title: &str, force_label: &str) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 650)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(bx.omega.0..bx.omega.1, bx.force.0..bx.force.1)
            .map_err(plot_err)?;
        chart.configure_mesh().x_desc("Ω").y_desc(force_label).draw().map_err(plot_err)?;
        let shade = |c: RGBColor| c.mix(0.18).filled();
        for c in &map.taylor_boundary {
            let poly = if c.closed() { xy(c) } else { bx.close(&xy(c), false) };
            chart.draw_series(std::iter::once(Polygon::new(poly, shade(colour(2))))).map_err(plot_err)?;
        }
        for c in &map.contact_loss_curve {
            let poly = if c.closed() { xy(c) } else { bx.close(&xy(c), true) };
            chart.draw_series(std::iter::once(Polygon::new(poly, shade(colour(1))))).map_err(plot_err)?;
        }
        for poly in map.bistable_polygons() {
            chart.draw_series(std::iter::once(Polygon::new(poly, colour(0).mix(0.35).filled()))).map_err(plot_err)?;
        }
        let groups: [(&[MapCurve], usize, &str); 4] = [
            (&map.fold_curves, 0, "fold curves (bistable inside)"),
            (&map.contact_loss_curve, 1, "contact loss: min u = -1 (loss above)"),
            (&map.taylor_boundary, 2, "Taylor boundary (adequate below)"),
            (&map.period_doubling_curves, 4, "period doubling"),
        ];
        for (curves, ci, label) in groups {
            for (k, c) in curves.iter().enumerate() {
                let col = colour(ci);
                let a = chart.draw_series(LineSeries::new(xy(c), col.stroke_width(2))).map_err(plot_err)?;
                if k == 0 {
                    a.label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
                }
            }
        }
        if !map.cusps.is_empty() {
            let col = colour(5);
            chart
                .draw_series(map.cusps.iter().map(|c| TriangleMarker::new((c.omega, c.force), 7, col.filled())))
                .map_err(plot_err)?
                .label("cusps")
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, col.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// Render and write atomically to `path`.
pub fn save_map(path: &Path, map: &Map, bx: MapBox, title: &str, force_label: &str) -> Result<()> {
    crate::report::write_atomic(path, map_svg(map, bx, title, force_label)?.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_takes_the_requested_side() {
        let bx = MapBox { omega: (0.0, 1.0), force: (0.0, 1.0) };
        // a U from the top edge down and back to the top edge
        let u = [(0.2, 1.0), (0.5, 0.3), (0.8, 1.0)];
        assert_eq!(bx.close(&u, true).len(), 3, "upper side: no corner needed");
        let low = bx.close(&u, false);
        // exact: the lower side goes round the two top-right/top-left... corners (1,1),(1,0),(0,0),(0,1)
        assert_eq!(&low[3..], &[(1.0, 1.0), (1.0, 0.0), (0.0, 0.0), (0.0, 1.0)]);
    }
}
