//! The options of a free-vibration curve (the `free` command and the Python `free()`): which
//! initial displacements u₀ (at rest) the orbits of u'' + (1/n)[(1+u)_+^n − 1] = 0 start from
//! ([`super::free::orbit`] computes each). By default `points` values evenly over
//! −1 ≤ u₀ ≤ u_max = (n+1)^(1/n) − 1 (thesis eq. 3.42), the whole range without contact loss.
//! The defaults are declared here once; both fronts build this type.

use crate::error::{require, Result};
use crate::reference::oscillator::u_max;

/// The u₀ values of a free-vibration curve.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeOptions {
    /// Explicit initial displacements u₀ (normalised); `None`: the default curve.
    pub u0: Option<Vec<f64>>,
    /// Points of the default curve (≥ 2).
    pub points: u64,
}

impl Default for FreeOptions {
    fn default() -> Self {
        FreeOptions { u0: None, points: 201 }
    }
}

impl FreeOptions {
    /// `points` ≥ 2 and a non-empty explicit list (each u₀ is checked by [`super::free::orbit`]).
    pub fn validate(&self) -> Result<()> {
        require(self.points >= 2, "points", self.points, "need >= 2 points")?;
        if let Some(list) = &self.u0 {
            require(!list.is_empty(), "u0", "[]", "need at least one initial displacement")?;
        }
        Ok(())
    }

    /// The initial displacements for exponent `n`: the explicit list, or `points` values
    /// −1 + (u_max + 1) i/(points − 1).
    pub fn u0s(&self, n: f64) -> Vec<f64> {
        match &self.u0 {
            Some(list) => list.clone(),
            None => {
                let um = u_max(n);
                (0..self.points).map(|i| -1.0 + (um + 1.0) * i as f64 / (self.points - 1) as f64).collect()
            }
        }
    }
}
