//! The size budget: an estimate of the memory and the work of a run, made from its sizes
//! before anything is allocated, and a check against the limits of the machine.
//!
//! Every estimate is an order of magnitude (a factor of a few either way), computed in
//! floating point so that absurd sizes (`--grid 100000`, `--steps 1e11`, a WM surface with
//! 10⁹ ridges) overflow nothing. A run whose estimate exceeds a limit is refused with
//! [`Exceeded`], which says what it would need and which flag raises the limit.
//! Work is counted in elementary floating-point operations (flops).
//!
//! The estimators take plain numbers (this module sits at the bottom layer); the commands
//! translate their inputs into them.

/// A run that would not fit: what it is, what it would need and the limit (with the flag
/// that raises it). Its own type, so that this module depends on nothing (`anyhow` and the
/// library's callers take it as any error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} would need {needed}, more than the limit of {limit}")]
pub struct Exceeded {
    pub what: String,
    pub needed: String,
    pub limit: String,
}

/// The default memory limit when the machine's memory is unknown (bytes): 4 GiB.
pub const DEFAULT_MEMORY: f64 = 4.0 * GIB;
/// The default work limit (flops): about an hour at a few Gflop/s.
pub const DEFAULT_WORK: f64 = 1e13;
/// The most files one run may write.
pub const MAX_FILES: f64 = 10_000.0;

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// Memory (bytes) and work (flops) of a run, and the files it writes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Estimate {
    pub bytes: f64,
    pub flops: f64,
    pub files: f64,
}

impl Estimate {
    pub fn new(bytes: f64, flops: f64) -> Estimate {
        Estimate { bytes, flops, files: 0.0 }
    }
    /// Two parts run one after the other: the work adds, the peak memory is the larger.
    pub fn then(self, o: Estimate) -> Estimate {
        Estimate { bytes: self.bytes.max(o.bytes), flops: self.flops + o.flops, files: self.files + o.files }
    }
    /// `k` repetitions of this part (memory not held across them).
    pub fn times(self, k: f64) -> Estimate {
        Estimate { bytes: self.bytes, flops: self.flops * k, files: self.files * k }
    }
    pub fn with_files(mut self, files: f64) -> Estimate {
        self.files = files;
        self
    }
}

/// The limits a run must fit in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Largest memory (bytes).
    pub max_bytes: f64,
    /// Largest work (flops).
    pub max_flops: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Budget { max_bytes: DEFAULT_MEMORY, max_flops: DEFAULT_WORK }
    }
}

impl Budget {
    /// Refuse `e` when it exceeds a limit; `what` names the run (e.g. `surface --grid 100000`).
    pub fn check(&self, what: &str, e: Estimate) -> Result<(), Exceeded> {
        let bad = |v: f64, max: f64| !(v <= max);
        if bad(e.bytes, self.max_bytes) {
            return Err(Exceeded {
                what: what.into(),
                needed: format!("about {} of memory", bytes(e.bytes)),
                limit: format!("{} (raise it with --max-memory)", bytes(self.max_bytes)),
            });
        }
        if bad(e.flops, self.max_flops) {
            return Err(Exceeded {
                what: what.into(),
                needed: if e.flops.is_finite() {
                    format!("about {:.1e} floating-point operations", e.flops)
                } else {
                    "an unbounded number of floating-point operations".to_string()
                },
                limit: format!("{:.1e} (raise it with --max-work)", self.max_flops),
            });
        }
        if bad(e.files, MAX_FILES) {
            return Err(Exceeded {
                what: what.into(),
                needed: format!("{:.1e} output files", e.files),
                limit: format!("{MAX_FILES:.0} files per run"),
            });
        }
        Ok(())
    }
}

/// The memory limit of this process (bytes, as f64 bits): what the readers of input files
/// may hold ([`crate::input`]). Set once by the binary from `--max-memory`; the default is
/// [`DEFAULT_MEMORY`].
static MEMORY_LIMIT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Set the process's memory limit (bytes, > 0; other values restore the default).
pub fn set_memory_limit(bytes: f64) {
    let v = if bytes.is_finite() && bytes > 0.0 { bytes.to_bits() } else { 0 };
    MEMORY_LIMIT.store(v, std::sync::atomic::Ordering::Relaxed);
}

/// The process's memory limit (bytes): [`set_memory_limit`], else [`DEFAULT_MEMORY`].
pub fn memory_limit() -> f64 {
    match MEMORY_LIMIT.load(std::sync::atomic::Ordering::Relaxed) {
        0 => DEFAULT_MEMORY,
        b => f64::from_bits(b),
    }
}

/// A byte count in readable units (B, KiB, MiB, GiB, TiB; beyond: scientific GiB).
pub fn bytes(b: f64) -> String {
    if !b.is_finite() {
        return "an unbounded amount".into();
    }
    let units = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = b;
    for u in &units[..4] {
        if v < 1024.0 {
            return format!("{v:.1} {u}");
        }
        v /= 1024.0;
    }
    if v < 1024.0 {
        format!("{v:.1} TiB")
    } else {
        format!("{:.1e} GiB", b / GIB)
    }
}

/// A sampled surface: an `n × n` grid of `waves` plane waves, written as CSV, VTK and an SVG
/// (a few hundred bytes per grid point in text), each wave evaluated on every point.
pub fn surface(n: f64, waves: f64) -> Estimate {
    let points = n * n;
    Estimate::new(points * 400.0 + waves * n * 32.0, waves * points * 4.0 + points * 100.0)
}

/// A static contact case of the built-in FE solver: `dim` (2 or 3), an `n`-point grid per
/// side refined `refine` times, `layers` through the depth, element `order`, `steps` load
/// steps. A sparse Cholesky factor of N unknowns holds about 30 N log₂N entries in 2D and
/// 10 N^(4/3) in 3D (nested-dissection fill), its factorisation costs about N^1.5 (2D) or
/// N² (3D) flops per Newton iteration (a few per step).
pub fn contact(dim: f64, n: f64, refine: f64, layers: f64, order: f64, steps: f64) -> Estimate {
    let side = ((n - 1.0) * refine * order + 1.0).max(1.0);
    let depth = layers * order + 1.0;
    let nodes = if dim < 3.0 { side * depth } else { side * side * depth };
    let unknowns = dim * nodes;
    let (fill, factor) = if dim < 3.0 {
        (30.0 * unknowns * unknowns.max(2.0).log2(), unknowns.powf(1.5))
    } else {
        (10.0 * unknowns.powf(4.0 / 3.0), unknowns * unknowns)
    };
    let bytes = fill * 12.0 + unknowns * 400.0 + steps * 200.0;
    let flops = steps * 4.0 * (factor + unknowns * 200.0);
    Estimate::new(bytes, flops)
}

/// A static contact case of a half-space boundary-element solver: only the surface's
/// `n^(dim-1)` grid points are unknowns (no mesh). Each load step runs a constrained CG of
/// at most about [`BEM_ITERATIONS`] iterations, each a product by the compliance (two real
/// FFTs of M points, 5 M log₂M flops each) and one by the Fourier preconditioner (two more of
/// M points); M is the grid itself (`padded` false: periodic) or the zero-padded 2ⁿ⁻¹-times
/// larger grid of the DC-FFT linear convolution (`padded` true: isolated patch, whose
/// preconditioner lives on the padded grid too).
/// Memory as `bem::drivers::estimate_bytes`: seven CG fields, the branch predictor's previous
/// pressures and the separation per point (72 bytes), the convolver's and the preconditioner's real and complex buffers and multipliers on
/// M points (28 bytes each; and the padded kernel array, 8 bytes), rounded up.
pub fn half_space(dim: f64, n: f64, steps: f64, padded: bool) -> Estimate {
    let points = n.max(1.0).powf(dim - 1.0);
    let fft = if padded { points * 2f64.powf(dim - 1.0) } else { points };
    let flops_fft = |m: f64| 5.0 * m * m.max(2.0).log2();
    let bytes = points * 76.0 + fft * 68.0 + steps * 200.0;
    Estimate::new(bytes, steps * BEM_ITERATIONS * (4.0 * flops_fft(fft) + 40.0 * points))
}

/// Constrained-CG iterations per load step assumed by [`half_space`] (measured: 8-62 per step
/// from 0.1 % to 98 % contact on 128², 42 on average over the 20 steps of the thesis D = 2.6
/// case on 513², warm-started from the previous step).
pub const BEM_ITERATIONS: f64 = 50.0;

/// One periodic-orbit evaluation of the contact oscillator u'' + 2ζu' + g(u) = p(Ωτ) by
/// shooting (flops): one forcing period 2π/Ω of the state and its variational equations
/// (6 unknowns, 7 stages of about 60 flops), about [`STEPS_PER_PERIOD`] steps per natural
/// period, max(1, 1/Ω) natural periods in a forcing period, and 1 + 2ζ times more steps when
/// the damping bounds the explicit stepper's stable step by about 1/ζ. Inputs that are not
/// positive numbers count as 1 (their own validation names them).
pub fn orbit(omega: f64, damping: f64) -> f64 {
    let omega = if omega > 0.0 && omega.is_finite() { omega } else { 1.0 };
    let damping = if damping >= 0.0 { damping } else { 0.0 };
    STEPS_PER_PERIOD * (1.0 / omega).max(1.0) * (1.0 + 2.0 * damping) * 7.0 * 60.0
}

/// Integrator steps per natural period assumed by [`orbit`] (rtol 1e-9).
pub const STEPS_PER_PERIOD: f64 = 200.0;

/// A table of `rows` results of `row_bytes` each, every row costing `row_flops`.
pub fn rows(rows: f64, row_bytes: f64, row_flops: f64) -> Estimate {
    Estimate::new(rows * row_bytes, rows * row_flops)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_sizes_are_refused_and_ordinary_ones_pass() {
        let b = Budget::default();
        // The default surface (50 × 50, 6 waves) and the default 3D case pass by far.
        assert!(b.check("surface", surface(50.0, 6.0)).is_ok());
        assert!(b.check("static", contact(3.0, 50.0, 1.0, 12.0, 1.0, 20.0)).is_ok());
        // 10⁵ points per side: 10¹⁰ points, terabytes of text.
        let e = b.check("surface --grid 100000", surface(1e5, 6.0)).unwrap_err().to_string();
        assert!(e.contains("--max-memory") && e.contains("surface --grid 100000"), "{e}");
        // Infinite sizes are refused, never compared as passing.
        assert!(b.check("x", Estimate::new(f64::INFINITY, 0.0)).is_err());
        assert!(b.check("x", Estimate::new(f64::NAN, 0.0)).is_err());
        assert!(b.check("x", Estimate::new(0.0, f64::NAN)).is_err());
        assert!(b.check("steps", contact(3.0, 50.0, 1.0, 12.0, 1.0, 1e11)).is_err());
    }

    #[test]
    fn a_half_space_needs_no_mesh() {
        let b = Budget::default();
        // 256² periodic, 4 steps: the FE estimate of the same grid is refused, the BEM one is
        // a few MiB and well under a second of work.
        assert!(b.check("fe", contact(3.0, 257.0, 1.0, 12.0, 1.0, 4.0)).is_err());
        let e = half_space(3.0, 257.0, 4.0, false);
        assert!(e.bytes < 64.0 * 1024.0 * 1024.0 && e.flops < 1e11, "{e:?}");
        // The padded (free) FFT grid is 4× larger in 3D (the pointwise work is not): between
        // 3.5 and 4.5 times the work (4 × 18/16 for the FFTs of 4 × 257² points, less for the
        // pointwise terms).
        let free = half_space(3.0, 257.0, 4.0, true);
        assert!(free.flops > 3.5 * e.flops && free.flops < 4.5 * e.flops, "{free:?} vs {e:?}");
        // A 4096² periodic surface over 20 steps passes; 10⁶ per side is refused.
        assert!(b.check("bem", half_space(3.0, 4096.0, 20.0, false)).is_ok());
        assert!(b.check("bem", half_space(3.0, 1e6, 20.0, false)).is_err());
    }

    #[test]
    fn byte_counts_read_in_binary_units() {
        assert_eq!(bytes(512.0), "512.0 B");
        assert_eq!(bytes(4.0 * GIB), "4.0 GiB");
        assert_eq!(bytes(f64::INFINITY), "an unbounded amount");
        assert!(bytes(1e30).ends_with("GiB"), "{}", bytes(1e30));
    }
}
