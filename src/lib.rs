//! roughcontact: dynamics of rough fractal contacts.
//!
//! Pipeline (see DESIGN.md): `surface` (WM fractal height maps) → `fe` / `external` (static
//! contact P(δ) of the rough block pressed by a rigid flat) → `fit` (P* = k δ*^n) →
//! `dynamics` (the nonlinear contact oscillator: free vibration, time histories, FRCs).
//! Equations and symbols: `shared/spec/SPEC.md`.

pub mod bem;
pub mod bench;
pub mod dynamics;
pub mod error;
pub mod external;
pub mod fe;
pub mod fit;
pub mod mesh;
pub mod plot;
pub mod reference;
pub mod report;
pub mod study;
pub mod surface;

pub use error::{Error, Result};
