//! The split of a frequency-response curve ([`crate::dynamics::frc`]) into the stretches that
//! are drawn as one line each: along a continuation curve a stretch is a run of points of
//! constant stability (one `branch` index), drawn solid when stable and dashed when unstable,
//! and it shares its last point with the next stretch of the same piece so that the drawn
//! curve has no gaps; a sweep has one stretch per direction (up, down), not joined.
//! The one definition used by every FRC plot (the `frc` command and the study report).

use crate::dynamics::frc::{FrcPoint, Method};

/// One stretch: `points[start..=end]` (indices into the curve's points).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stretch {
    pub start: usize,
    /// Last index, inclusive (the first point of the next stretch when they are joined).
    pub end: usize,
    /// The stability of the stretch's own points.
    pub stable: bool,
    /// The `branch` index of its points (sweep: 0 up, 1 down).
    pub branch: usize,
}

impl Stretch {
    /// The stretch's (Ω, amplitude) points.
    pub fn omega_amplitude(&self, points: &[FrcPoint]) -> Vec<(f64, f64)> {
        points[self.start..=self.end].iter().map(|p| (p.omega, p.amplitude)).collect()
    }
}

/// The stretches of `points` computed by `method`, in curve order.
pub fn stretches(points: &[FrcPoint], method: Method) -> Vec<Stretch> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < points.len() {
        let b = points[i].branch;
        let mut j = i;
        while j + 1 < points.len() && points[j + 1].branch == b {
            j += 1;
        }
        let joins = j + 1 < points.len() && points[j + 1].piece == points[j].piece;
        let end = if method != Method::Sweep && joins { j + 1 } else { j };
        out.push(Stretch { start: i, end, stable: points[i].stable, branch: b });
        i = j + 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(omega: f64, stable: bool, branch: usize, piece: usize) -> FrcPoint {
        FrcPoint {
            omega,
            amplitude: omega,
            max: 0.0,
            min: 0.0,
            first_harmonic: 0.0,
            stable,
            branch,
            piece,
            contact_loss: false,
            unknowns: vec![],
        }
    }

    #[test]
    fn continuation_stretches_share_ends_within_a_piece() {
        // stable, stable | unstable | stable || (second piece) stable
        let pts = [p(0.1, true, 0, 0), p(0.2, true, 0, 0), p(0.3, false, 1, 0), p(0.4, true, 2, 0), p(0.9, true, 3, 1)];
        let s = stretches(&pts, Method::Continuation);
        let ranges: Vec<(usize, usize, bool)> = s.iter().map(|s| (s.start, s.end, s.stable)).collect();
        assert_eq!(ranges, vec![(0, 2, true), (2, 3, false), (3, 3, true), (4, 4, true)]);
        assert_eq!(s[1].omega_amplitude(&pts), vec![(0.3, 0.3), (0.4, 0.4)]);
        // A sweep: one stretch per direction, not joined.
        let sweep = [p(0.1, true, 0, 0), p(0.2, true, 0, 0), p(0.2, true, 1, 0), p(0.1, true, 1, 0)];
        let ranges: Vec<(usize, usize)> = stretches(&sweep, Method::Sweep).iter().map(|s| (s.start, s.end)).collect();
        assert_eq!(ranges, vec![(0, 1), (2, 3)]);
    }
}
