//! The stickiness measurement (issue 30, rough surfaces; src/bem/stickiness.rs) on small
//! grids: the case of `bench --section stickiness` (spectral H = 0.8, λ_r = 16 h, λ_s = 4 h,
//! Rq = 0.5 h, E* = h = 1, pressed to ḡ = Rq and retracted) at L = 16 h and 32 h over three
//! seeds. A very sticky law (w = 0.05, ρ = 0.25: peak tension 0.2 E*) and a weak one
//! (w = 0.002, ρ = 0.05) classify differently by the exponent α of -P_off ∝ A₀^α, the sticky
//! pull-off pressure stays put as L doubles and its seed spread is small, and the areas at
//! pull-off tell the same story (a sticky surface lets go over a large contact area, a
//! non-sticky one from its last asperity). Measured values are printed; the thresholds are
//! stated with each assertion.

use roughcontact::bem::stickiness::measure;
use roughcontact::bench::stickiness::{case, NON_STICKY, STICKY};

#[test]
fn a_sticky_and_a_non_sticky_law_classify_differently() {
    let sticky = measure(&case(vec![16, 32], vec![1, 2, 3], STICKY)).unwrap();
    let weak = measure(&case(vec![16, 32], vec![1, 2, 3], NON_STICKY)).unwrap();
    for (name, m) in [("sticky", &sticky), ("non-sticky", &weak)] {
        for s in &m.sizes {
            eprintln!(
                "{name} L = {}: p_off {:.4e} ± {:.1e}, contact {:.4}, attractive {:.4} at pull-off, contact {:.4} at δ_max",
                s.cells, s.pull_off_pressure, s.standard_error, s.contact_fraction, s.attractive_fraction, s.contact_fraction_at_max
            );
        }
        eprintln!("{name}: α = {:?}, {}", m.exponent, m.verdict());
    }
    // The verdicts: α ≥ 0.5 is sticky (the module's threshold), and the two are far apart.
    let (a, b) = (sticky.exponent.unwrap(), weak.exponent.unwrap_or(f64::NEG_INFINITY));
    assert!(sticky.sticky && a > 0.5, "sticky α {a}");
    assert!(!weak.sticky && b < 0.25, "non-sticky α {b}");
    // The sticky pull-off pressure is bounded away from 0 as L doubles (at least half of the
    // smaller surface's) and converges over the seeds: a standard error below 15 % of the mean
    // at the larger L; the weak one's falls by more than half.
    let (s16, s32) = (sticky.sizes[0], sticky.sizes[1]);
    assert!(s32.pull_off_pressure > 0.5 * s16.pull_off_pressure, "{s16:?} {s32:?}");
    assert!(s32.standard_error < 0.15 * s32.pull_off_pressure, "{s32:?}");
    let (w16, w32) = (weak.sizes[0], weak.sizes[1]);
    assert!(w32.pull_off_pressure < 0.5 * w16.pull_off_pressure, "{w16:?} {w32:?}");
    // At pull-off the sticky surface holds over a tenth of A₀ or more, the weak one over less
    // than a hundredth (its last asperities).
    assert!(s32.contact_fraction > 0.1 && s32.attractive_fraction > 0.1, "{s32:?}");
    assert!(w32.contact_fraction < 0.01, "{w32:?}");
}

#[test]
fn a_rolloff_longer_than_the_smallest_surface_is_refused() {
    let mut c = case(vec![8, 16], vec![1], STICKY);
    let e = measure(&c).unwrap_err().to_string();
    assert!(e.contains("rolloff") && e.contains("smallest L"), "{e}");
    c.sizes = vec![32, 16];
    assert!(measure(&c).unwrap_err().to_string().contains("sizes"));
}
