//! The cell tensions of the Maugis-Dugdale law integrated over the bilinear interpolant of the
//! gaps, instead of taken at the cell centres.
//!
//! Equation. With ĝ(x) the bilinear interpolant of the cell-centre gaps g_j (contact cells
//! taken at g = 0) and N_j its shape functions, the interaction energy of the grid is
//!
//!   E(g) = ∫ φ(ĝ(x)) dx,   φ(g) = -σ₀ (h₀ - g)₊,
//!
//! and the tension of cell i is its gradient over the cell area A,
//!
//!   σ_i = (1/A) ∂E/∂g_i = (σ₀/A) ∫_{ĝ(x) ≤ h₀} N_i(x) dx.
//!
//! ĝ is linear in g and φ concave, so E is concave in g: the convex-concave iteration of
//! [`super::adhesive`] stays monotone with σ_i in place of σ(g_i). Why: with the tension taken
//! at the cell centres a cell's tension is σ₀ or 0, so the edge of the cohesive zone moves a
//! whole cell at a time; when that zone (c - a of Maugis 1992) spans only a few cells, the
//! discrete problem has stationary states with the contact edge trapped cells away from its
//! place (lattice trapping), and the force error falls only as the cell size (measured in
//! docs/solvers.md, adhesion). Integrated, σ_i moves with the fraction of the cell's
//! neighbourhood within reach, a sub-cell position of the cohesive edge.
//!
//! Quadrature: the interpolant lives on the patches between four cell centres. A patch whose
//! four corner gaps are all within h₀ gives each corner its exact share ∫N_j; one with all four
//! beyond h₀ gives nothing (a bilinear function lies between its corner values); only the
//! patches the edge crosses are sampled, on [`POINTS`]² midpoints. On a periodic grid the
//! patches wrap around; on a free one the half patches at the border use the border cell's
//! gap on both sides (the interpolant is constant across the last half cell). Where every gap
//! is within reach, σ_i = σ₀ exactly.

/// Midpoints per direction of a patch the cohesive edge crosses.
pub const POINTS: usize = 16;

/// The shape of the grid of cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellGrid {
    pub rows: usize,
    pub cols: usize,
    pub periodic: bool,
}

/// The tension σ_i (Pa) of every cell into `out`, from the gaps `g` (m), with the cells where
/// `contact` holds at gap 0: the law σ₀ over 0 ≤ g ≤ h₀ (`stress`, `range`).
pub fn dugdale_tension(
    grid: CellGrid,
    g: &[f64],
    contact: impl Fn(usize) -> bool,
    stress: f64,
    range: f64,
    out: &mut [f64],
) {
    let (rows, cols) = (grid.rows, grid.cols);
    out.iter_mut().for_each(|v| *v = 0.0);
    let gap = |i: usize| if contact(i) { 0.0 } else { g[i] };
    // Patch k of a direction with n cells spans the centres k and k + 1 (local t ∈ [0, 1]);
    // free: k from -1 to n - 1, the corners clamped and the span clipped to the grid.
    let spans = |n: usize| -> Vec<(usize, usize, f64, f64)> {
        if grid.periodic {
            (0..n).map(|k| (k, (k + 1) % n, 0.0, 1.0)).collect()
        } else {
            let mut v = vec![(0, 0, 0.5, 1.0)];
            for k in 0..n.saturating_sub(1) {
                v.push((k, k + 1, 0.0, 1.0));
            }
            v.push((n - 1, n - 1, 0.0, 0.5));
            v
        }
    };
    let (rs, cs) = (spans(rows), spans(cols));
    // ∫ (1 - t) and ∫ t over [t0, t1].
    let shares = |t0: f64, t1: f64| ((t1 - t0) - 0.5 * (t1 * t1 - t0 * t0), 0.5 * (t1 * t1 - t0 * t0));
    for &(r0, r1, a0, a1) in &rs {
        let (ra, rb) = shares(a0, a1);
        for &(c0, c1, b0, b1) in &cs {
            let idx = [r0 * cols + c0, r0 * cols + c1, r1 * cols + c0, r1 * cols + c1];
            let v = [gap(idx[0]), gap(idx[1]), gap(idx[2]), gap(idx[3])];
            let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
            if lo > range {
                continue;
            }
            let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            if hi <= range {
                let (ca, cb) = shares(b0, b1);
                out[idx[0]] += stress * ra * ca;
                out[idx[1]] += stress * ra * cb;
                out[idx[2]] += stress * rb * ca;
                out[idx[3]] += stress * rb * cb;
                continue;
            }
            let (dt, ds) = ((a1 - a0) / POINTS as f64, (b1 - b0) / POINTS as f64);
            let mut w = [0.0f64; 4];
            for p in 0..POINTS {
                let t = a0 + (p as f64 + 0.5) * dt;
                for q in 0..POINTS {
                    let s = b0 + (q as f64 + 0.5) * ds;
                    let n = [(1.0 - t) * (1.0 - s), (1.0 - t) * s, t * (1.0 - s), t * s];
                    let value = n[0] * v[0] + n[1] * v[1] + n[2] * v[2] + n[3] * v[3];
                    if value <= range {
                        for k in 0..4 {
                            w[k] += n[k];
                        }
                    }
                }
            }
            for k in 0..4 {
                out[idx[k]] += stress * w[k] * dt * ds;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_reach_everywhere_every_cell_carries_the_stress() {
        for periodic in [false, true] {
            for (rows, cols) in [(1, 7), (5, 4)] {
                let grid = CellGrid { rows, cols, periodic };
                let g = vec![0.3; rows * cols];
                let mut out = vec![0.0; rows * cols];
                dugdale_tension(grid, &g, |_| false, 2.0, 0.5, &mut out);
                assert!(out.iter().all(|&v| (v - 2.0).abs() < 1e-12), "{grid:?}: {out:?}");
                dugdale_tension(grid, &g, |_| false, 2.0, 0.1, &mut out);
                assert!(out.iter().all(|&v| v == 0.0), "{grid:?}: {out:?}");
            }
        }
    }

    #[test]
    fn a_straight_edge_carries_the_area_within_reach() {
        // A free 3 x 8 grid with g = the column index (centres at x = column + 1/2, in
        // cells) and h₀ = 2.5: the interpolant x - 1/2 is within reach up to x = 3, so the
        // total tension over σ₀ is 3 x 3 cells, columns 0 and 1 carry σ₀ in full, 2 and 3 a
        // part (2 more), 4 on nothing.
        let grid = CellGrid { rows: 3, cols: 8, periodic: false };
        let g: Vec<f64> = (0..24).map(|i| (i % 8) as f64).collect();
        let mut out = vec![0.0; 24];
        dugdale_tension(grid, &g, |_| false, 1.0, 2.5, &mut out);
        let total: f64 = out.iter().sum();
        assert!((total - 9.0).abs() < 1e-9, "{total}");
        for r in 0..3 {
            assert!((out[r * 8] - 1.0).abs() < 1e-12 && (out[r * 8 + 1] - 1.0).abs() < 1e-12);
            assert!(out[r * 8 + 4] == 0.0 && out[r * 8 + 2] > out[r * 8 + 3] && out[r * 8 + 3] > 0.0);
        }
        // Moving the edge by a quarter cell moves the total by a quarter cell per row.
        dugdale_tension(grid, &g, |_| false, 1.0, 2.75, &mut out);
        let moved: f64 = out.iter().sum();
        assert!((moved - 9.75).abs() < 1e-9, "{moved}");
        // A contact cell counts at gap 0.
        let mut far = vec![10.0; 24];
        far[9] = 5.0;
        dugdale_tension(grid, &far, |i| i == 9, 1.0, 2.5, &mut out);
        assert!(out[9] > 0.0 && out.iter().sum::<f64>() > 0.0);
    }
}
