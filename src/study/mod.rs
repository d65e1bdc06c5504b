//! End-to-end studies from a TOML configuration.

pub mod fit_output;
