//! roughcontact: dynamics of rough fractal contacts.
//!
//! Pipeline: `surface` (rough height maps) → `solvers` (the built-in FE of `fe`, the
//! half-space BEM, or an external program of `external`: static contact P(δ) of the rough
//! body pressed by a rigid flat) → `fit` (P* = k δ*^n) → `dynamics` (the nonlinear contact
//! oscillator: free vibration, time histories, FRCs).
//!
//! The equations and symbols every module cites: [`docs::theory`] (`docs/theory.md`); the
//! rooms, layers and conventions: [`docs::architecture`]; the external solvers:
//! [`docs::solvers`].

pub mod bem;
pub mod bench;
pub mod budget;
pub mod docs;
pub mod dynamics;
pub mod error;
pub mod external;
pub mod fe;
pub mod fit;
pub mod input;
pub mod mesh;
pub mod plot;
pub mod reference;
pub mod report;
pub mod runctl;
pub mod solvers;
pub mod study;
pub mod surface;
pub mod topography;

pub use error::{Error, Result};
