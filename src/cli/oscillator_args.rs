//! Excitation-model and restoring-law flags shared by `response`, `frc` and `map` (the
//! adhesive law's flags: [`super::adhesion_args`]).

use anyhow::{bail, Result};
use clap::ValueEnum;
use roughcontact::dynamics::model::{Excitation, Restoring};

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelArg {
    /// Model I: force excitation (F̂/n) cos(Ωτ).
    Force,
    /// Model II, consistent relative-displacement form: forcing Z Ω² cos(Ωτ), u = relative displacement.
    Base,
    /// Model II as printed in the thesis (eq. 4.7), cos^n := sign(cos)|cos|^n.
    BaseThesis,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum RestoringArg {
    /// (1/n)[(1+u)_+^n - 1], with contact loss.
    Exact,
    /// Cubic Taylor form u + α₂u² + α₃u³.
    Taylor,
    /// Taylor where its amplitude error against the exact law is within --tolerance, exact elsewhere.
    Auto,
    /// A tabulated static curve: `--restoring table FILE` (docs/theory.md §3.1).
    Table,
}

impl ModelArg {
    /// The excitation from `--force F` (Model I) or `--base Z` (Model II).
    pub fn excitation(self, force: Option<f64>, base: Option<f64>) -> Result<Excitation> {
        Ok(match (self, force, base) {
            (ModelArg::Force, Some(f), None) => Excitation::Force { amplitude: f },
            (ModelArg::Base, None, Some(z)) => Excitation::Base { amplitude: z },
            (ModelArg::BaseThesis, None, Some(z)) => Excitation::BaseThesis { amplitude: z },
            (ModelArg::Force, _, _) => bail!("--model force takes --force F (not --base)"),
            _ => bail!("--model base and base-thesis take --base Z (not --force)"),
        })
    }
}

/// Auto maps to the exact law: the one the auto drivers start from and fall back on.
impl From<RestoringArg> for Restoring {
    fn from(r: RestoringArg) -> Restoring {
        match r {
            RestoringArg::Exact | RestoringArg::Auto | RestoringArg::Table => Restoring::Exact,
            RestoringArg::Taylor => Restoring::Taylor,
        }
    }
}
