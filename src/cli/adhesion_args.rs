//! The adhesive restoring law's flags shared by `free`, `response`, `frc` and `map`
//! (`docs/theory.md` §3.1): `--adhesion dmt|maugis` with the single asperity's data, or
//! `--restoring table FILE`. At `--work 0` there is no adhesive law: the command runs its
//! non-adhesive path unchanged.

use super::oscillator_args::RestoringArg;
use super::{FromFit, FromFitArgs};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::dynamics::adhesion::table::TableLaw;
use roughcontact::dynamics::adhesion::{AdhesiveLaw, Asperity, AsperityModel, Branches, ClosedForm};
use serde_json::json;
use std::path::PathBuf;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdhesionArg {
    /// DMT pull-off force 2πwR.
    Dmt,
    /// Maugis-Dugdale pull-off force P̂(λ)πwR (needs --stress).
    Maugis,
}

#[derive(Args, Debug, Clone)]
pub struct AdhesionArgs {
    /// Adhesive single-asperity restoring law (two branches, jump-in and pull-off; docs/theory.md §3.1).
    #[arg(long, value_enum)]
    pub adhesion: Option<AdhesionArg>,
    /// --adhesion: work of adhesion w ≥ 0 [J/m²] (0: the non-adhesive law).
    #[arg(long, allow_negative_numbers = true)]
    pub work: Option<f64>,
    /// --adhesion maugis: cohesive (Dugdale) stress σ₀ > 0 [Pa].
    #[arg(long, allow_negative_numbers = true)]
    pub stress: Option<f64>,
    /// --adhesion: asperity radius R > 0 [m].
    #[arg(long, allow_negative_numbers = true)]
    pub radius: Option<f64>,
    /// --adhesion: effective modulus E* > 0 [Pa].
    #[arg(long, allow_negative_numbers = true)]
    pub modulus: Option<f64>,
    /// --adhesion, --restoring table: static load W > 0 [N] (default: --static-load of --from-fit).
    #[arg(long, allow_negative_numbers = true)]
    pub load: Option<f64>,
    /// --adhesion: static approach δ_s > 0 [m] (default: z_s of --from-fit --static-load).
    #[arg(long, allow_negative_numbers = true)]
    pub static_approach: Option<f64>,
    /// --restoring table FILE: the force curve (force.csv of `static`: delta, force[, branch]).
    #[arg(value_name = "FILE")]
    pub table: Option<PathBuf>,
}

/// The adhesive law and its description for the JSON.
pub struct Adhesive {
    pub law: AdhesiveLaw,
    pub info: serde_json::Value,
    /// "dmt", "maugis" or "table".
    pub name: &'static str,
}

impl AdhesionArgs {
    /// The adhesive law of these flags, or `None` (no adhesion, or w = 0: the plain path).
    pub fn law(
        &self,
        restoring: RestoringArg,
        exponent: f64,
        fit: &FromFitArgs,
        from_fit: Option<&FromFit>,
    ) -> Result<Option<Adhesive>> {
        let load = self.load.or(fit.static_load);
        if restoring == RestoringArg::Table {
            let Some(file) = &self.table else {
                bail!("--restoring table takes the force-curve file: --restoring table FILE")
            };
            if self.adhesion.is_some() {
                bail!("--adhesion and --restoring table exclude each other (the table carries its adhesion)");
            }
            let Some(load) = load else { bail!("--restoring table needs the static load --load W (N)") };
            let t = TableLaw::read(file, exponent, load)
                .with_context(|| format!("--restoring table {}", file.display()))?;
            let info = json!({
                "law": "table",
                "file": file.display().to_string(),
                "load": load,
                "static_approach": t.static_approach,
                "hysteretic": t.is_hysteretic(),
                "jump_in": finite(t.jump_in()),
                "pull_off": finite(t.pull_off()),
                "u_max": t.u_max(),
                "loop_energy": t.loop_energy(),
                "loop_energy_joules": t.loop_energy_joules(),
                "interpolation_error_estimate": t.interpolation_error_estimate(),
            });
            let law = AdhesiveLaw { exponent, branches: Branches::Table(Box::new(t)) };
            return Ok(Some(Adhesive { law, info, name: "table" }));
        }
        if let Some(file) = &self.table {
            bail!("unexpected argument {}: a FILE is taken by --restoring table only", file.display());
        }
        let Some(model) = self.adhesion else {
            let given = [
                ("work", self.work),
                ("stress", self.stress),
                ("radius", self.radius),
                ("modulus", self.modulus),
                ("load", self.load),
                ("static-approach", self.static_approach),
            ];
            if let Some((name, _)) = given.iter().find(|g| g.1.is_some()) {
                bail!("--{name} is a flag of the adhesive law: give --adhesion dmt|maugis");
            }
            return Ok(None);
        };
        let Some(work) = self.work else { bail!("--adhesion takes the work of adhesion --work W (J/m²)") };
        if !(work.is_finite() && work >= 0.0) {
            bail!(
                "invalid parameter work = {}: the work of adhesion w must be finite and >= 0 (J/m²)",
                roughcontact::error::number(work)
            );
        }
        if work == 0.0 {
            return Ok(None);
        }
        if restoring != RestoringArg::Exact {
            bail!("--adhesion is a two-branch (hysteretic) law: --restoring taylor|auto assume a smooth law and do not apply");
        }
        let need =
            |v: Option<f64>, flag: &str, what: &str| v.with_context(|| format!("--adhesion needs {flag} ({what})"));
        let asperity = Asperity {
            model: match model {
                AdhesionArg::Dmt => AsperityModel::Dmt,
                AdhesionArg::Maugis => AsperityModel::Maugis,
            },
            work,
            stress: self.stress,
            radius: need(self.radius, "--radius R", "asperity radius, m")?,
            modulus: need(self.modulus, "--modulus E", "effective modulus E*, Pa")?,
            load: need(load, "--load W", "static load, N")?,
            static_approach: need(
                self.static_approach.or(from_fit.and_then(|f| f.law.z_s)),
                "--static-approach D",
                "static approach δ_s, m",
            )?,
        };
        let p = asperity.parameters(exponent)?;
        let law = AdhesiveLaw::closed(exponent, ClosedForm { gamma: p.gamma, eta: p.eta })?;
        let name = match model {
            AdhesionArg::Dmt => "dmt",
            AdhesionArg::Maugis => "maugis",
        };
        let info = json!({
            "law": name,
            "work": work,
            "stress": self.stress,
            "radius": asperity.radius,
            "modulus": asperity.modulus,
            "load": asperity.load,
            "static_approach": asperity.static_approach,
            "gamma": p.gamma,
            "eta": p.eta,
            "maugis_parameter": p.maugis_parameter,
            "pull_off_coefficient": p.pull_off_coefficient,
            "pull_off_force": p.pull_off_force,
            "pull_off_stretch": p.pull_off_stretch,
            "jump_in": law.jump_in(),
            "pull_off": law.pull_off(),
            "loop_energy": law.loop_energy(),
            "loop_energy_joules": law.loop_energy() * exponent * asperity.load * asperity.static_approach,
        });
        Ok(Some(Adhesive { law, info, name }))
    }
}

fn finite(v: f64) -> serde_json::Value {
    if v.is_finite() {
        json!(v)
    } else {
        serde_json::Value::Null
    }
}
