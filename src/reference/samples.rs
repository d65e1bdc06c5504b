//! Sample problems of the dynamics with their exact or reference answers, shared by the unit
//! tests, the integration tests (`tests/dynamics_*.rs`) and the benchmarks
//! (`bench::dynamics`), so every check and every timing runs on the same numbers.

use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::reference::oscillator::LinearOscillator;

/// Thesis Table 3.1: (n, u_max to 4 digits) for its seven surfaces.
pub const THESIS_TABLE_3_1: [(f64, f64); 7] = [
    (1.74723, 0.7832), // G = 1.36e-11 m, D = 2.3
    (1.5372, 0.8325),  // D = 2.4
    (1.2719, 0.9063),  // D = 2.5
    (1.1421, 0.9484),  // D = 2.6
    (2.1092, 0.7123),  // G = 1.36e-10 m, D = 2.4
    (1.2934, 0.8998),  // G = 1.36e-12 m
    (1.1638, 0.9410),  // G = 1.36e-13 m
];

/// Exponents spanning hardening and softening used across the free-vibration checks:
/// n from thesis Tables 2.1 and 2.2 (0.6914 is its Y = 560.8 MPa fit, below 1).
pub const EXPONENTS: [f64; 4] = [0.6914, 1.1057, 1.5372, 2.1092];

/// The damped, forced linear oscillator (n = 1, Model I) with a closed-form solution:
/// ζ = 0.05, F̂ = 0.1 (P = F̂/n = 0.1), Ω = 0.9, from (u0, v0) = (0.05, 0); ten forcing periods.
pub struct LinearForced {
    pub oscillator: LinearOscillator,
    pub u0: f64,
    pub v0: f64,
    pub t_end: f64,
}

impl LinearForced {
    /// The same problem as a contact [`Oscillator`]: n = 1, exact law, Model I force excitation.
    pub fn model(&self) -> Oscillator {
        let l = &self.oscillator;
        Oscillator {
            exponent: 1.0,
            damping_ratio: l.damping_ratio,
            excitation: Excitation::Force { amplitude: l.forcing_amplitude },
            restoring: Restoring::Exact,
            omega: l.omega,
        }
    }
}

pub fn linear_forced() -> LinearForced {
    let oscillator = LinearOscillator { damping_ratio: 0.05, forcing_amplitude: 0.1, omega: 0.9 };
    LinearForced { oscillator, u0: 0.05, v0: 0.0, t_end: 10.0 * 2.0 * std::f64::consts::PI / 0.9 }
}
