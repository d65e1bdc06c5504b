//! End-to-end studies from a TOML configuration.
