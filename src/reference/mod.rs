//! Closed-form solutions used by tests, benchmarks and `verify`.

pub mod oscillator;
pub mod samples;
