//! Closed-form solutions used by tests, benchmarks and `verify`.

pub mod helmholtz_duffing;
pub mod hertz;
pub mod love;
pub mod maugis;
pub mod oscillator;
pub mod samples;
pub mod westergaard;
