//! Sample problems of the dynamics with their exact answers, shared by the unit tests, the
//! integration tests (`tests/dynamics_*.rs`) and the benchmarks (`bench::dynamics`), so every
//! check and every timing runs on the same numbers. The closed forms they are checked against
//! are in [`crate::reference::oscillator`]; the pure reference numbers (thesis tables) in
//! [`crate::reference::samples`].

use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::reference::oscillator::LinearOscillator;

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
