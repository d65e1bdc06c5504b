//! Closed-form solutions used by tests, benchmarks and `verify`.
