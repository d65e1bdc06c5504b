//! The contact oscillator with adhesion (`docs/theory.md` §3.1): a two-branch hysteretic
//! restoring law with jump-in and pull-off events ([`law`], from a single-asperity closed form
//! or a tabulated static curve, [`table`], [`pchip`]), its hybrid time integration
//! ([`hybrid`], [`history`]), free vibration ([`free`]), periodic orbits by shooting
//! ([`periodic`]), their linearisation with the saltation matrices of the switches ([`saltation`]),
//! continuation of stable and unstable orbits through folds, piecewise between grazing orbits
//! ([`continuation`]), and frequency sweeps and maps ([`sweep`]). At w = 0 nothing here runs: the
//! callers keep the non-adhesive path of [`crate::dynamics`] unchanged.

pub mod continuation;
pub mod free;
pub mod history;
pub mod hybrid;
pub mod law;
pub mod pchip;
pub mod periodic;
pub mod saltation;
pub mod sweep;
pub mod table;

pub use history::{adhesive_time_history, AdhesiveHistory};
pub use hybrid::AdhesiveOscillator;
pub use law::{AdhesiveLaw, Asperity, AsperityModel, Branches, ClosedForm, Contact};
