//! The nonlinear contact oscillator (`docs/theory.md` §3): models, integrator, free vibration,
//! time histories and frequency-response curves. "The thesis" in this room's docs is
//! "Dynamic Contact Interactions of Rough Fractal Surfaces"; its equation numbers are cited
//! as "thesis eq. N".

pub mod adhesion;
pub mod branches;
pub mod brent;
pub mod continuation;
pub mod frc;
pub mod free;
pub mod free_options;
pub mod hbm;
pub mod illinois;
pub mod map;
pub mod model;
pub mod ode;
pub mod quadrature;
pub mod response;
pub mod response_options;
pub mod response_summary;
pub mod restoring;
pub mod samples;
pub mod shooting;
pub mod sweep;
