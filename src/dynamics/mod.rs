//! The nonlinear contact oscillator (SPEC.md §3): models, integrator, free vibration,
//! time histories and frequency-response curves.

pub mod continuation;
pub mod frc;
pub mod free;
pub mod hbm;
pub mod map;
pub mod model;
pub mod ode;
pub mod response;
pub mod shooting;
pub mod sweep;
