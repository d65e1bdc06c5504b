//! The plane-strain variant: a surface that varies in x only (an extruded profile), pressed by
//! a rigid flat, as a half-plane with the same spectral (periodic) or DC-FFT (free) method on
//! one row of cells of unit depth. Forces per unit depth are multiplied by the depth L for
//! curves that compare with 3D, as the FE's plane-strain model does.
//! Kernels: ũ = 2 p̃ / (E* |q|) (periodic), Flamant's log kernel with a datum at depth L (free);
//! Johnson, Contact Mechanics (1985), eqs. 2.19b and 13.2.

use super::drivers::Problem;
use super::Boundary;
use crate::error::Result;
use crate::surface::HeightMap;

/// The profile z(x_i) along the section y = L/2 (the FE's plane-strain section): the middle
/// column of the grid, or the mean of the two middle columns when N is even.
pub fn mid_profile(map: &HeightMap) -> Vec<f64> {
    let n = map.n;
    let (a, b) = ((n - 1) / 2, n / 2);
    (0..n).map(|i| 0.5 * (map.at(i, a) + map.at(i, b))).collect()
}

/// The plane-strain problem for a profile z sampled at spacing h: all points (free) or the
/// first `period` (periodic: the samples of one period, N - 1 of a closed grid whose last
/// point is the image of the first, N of an open grid).
pub fn profile_problem(
    z: &[f64],
    period: usize,
    spacing: f64,
    boundary: Boundary,
    e_star: f64,
    datum: f64,
) -> Result<Problem> {
    let cells = match boundary {
        Boundary::Periodic => &z[..period.min(z.len())],
        Boundary::Free => z,
    };
    Problem::new(cells, 1, cells.len(), (1.0, spacing), boundary, e_star, datum)
}
