//! The theory, architecture and solver pages of the repository (`docs/`), rendered by
//! `cargo doc` so that the equations every module cites are one click away.

#[doc = include_str!("../docs/theory.md")]
pub mod theory {}

#[doc = include_str!("../docs/architecture.md")]
pub mod architecture {}

#[doc = include_str!("../docs/solvers.md")]
pub mod solvers {}

#[doc = include_str!("../docs/python.md")]
pub mod python {}
