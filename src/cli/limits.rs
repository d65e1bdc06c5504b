//! The size budget of every command ([`roughcontact::budget`]), checked in [`check`] before the
//! command runs (so before it allocates anything), and the `--max-memory`, `--max-work` flags.

use super::case_args::{CaseArgs, SpaceArg};
use super::{Command, KindArg, SurfaceArgs};
use anyhow::Result;
use clap::Args;
use roughcontact::budget::{self, Budget, Estimate};
use roughcontact::solvers::Model;
use roughcontact::surface::SurfaceKind;

/// The limits of the size budget (global flags).
#[derive(Args, Debug, Clone, Default)]
pub struct LimitArgs {
    /// Largest memory a run may need, e.g. 8G, 512M or a number of bytes (default: half of
    /// this machine's memory). A run estimated to need more is refused before it starts.
    #[arg(long, global = true, value_name = "SIZE", value_parser = parse_size)]
    pub max_memory: Option<f64>,
    /// Largest work a run may need, in floating-point operations (default 1e13, about an hour).
    #[arg(long, global = true, value_name = "FLOPS", value_parser = parse_positive)]
    pub max_work: Option<f64>,
}

impl LimitArgs {
    pub fn budget(&self) -> Budget {
        Budget {
            max_bytes: self.max_memory.unwrap_or_else(machine_memory),
            max_flops: self.max_work.unwrap_or(budget::DEFAULT_WORK),
        }
    }
}

/// Half of the machine's memory (MemTotal of /proc/meminfo), else [`budget::DEFAULT_MEMORY`].
fn machine_memory() -> f64 {
    let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        let line = t.lines().find(|l| l.starts_with("MemTotal:"))?.to_string();
        line.split_whitespace().nth(1)?.parse::<f64>().ok()
    });
    total.map_or(budget::DEFAULT_MEMORY, |kib| 0.5 * kib * 1024.0)
}

/// `8G`, `512M`, `64K`, `1T` (binary units) or a number of bytes.
pub fn parse_size(s: &str) -> std::result::Result<f64, String> {
    let t = s.trim();
    let (num, unit) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => (&t[..i], c.to_ascii_uppercase()),
        _ => (t, 'B'),
    };
    let scale = match unit {
        'B' => 1.0,
        'K' => 1024.0,
        'M' => 1024.0 * 1024.0,
        'G' => 1024.0 * 1024.0 * 1024.0,
        'T' => 1024.0 * 1024.0 * 1024.0 * 1024.0,
        _ => return Err(format!("'{s}': use a number of bytes or a suffix K, M, G, T")),
    };
    let v = parse_positive(num)? * scale;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{s}' is too large"))
    }
}

/// A finite number > 0.
pub fn parse_positive(s: &str) -> std::result::Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}': need a finite number > 0")),
    }
}

/// The estimate of a generated or read surface.
fn surface(s: &SurfaceArgs) -> Estimate {
    let waves = match (s.kind, s.kind()) {
        // Invalid parameters are left to the command's own validation, which names them.
        (KindArg::Wm, SurfaceKind::Wm(p)) if p.waves().is_finite() => p.waves(),
        _ => 1.0,
    };
    budget::surface(s.grid as f64, waves)
}

/// Grid points per side of a case's surface: generated, or estimated from the size of the
/// CSV file (about 40 bytes a point).
fn case_grid(c: &CaseArgs) -> f64 {
    match &c.surface_file {
        Some(p) => std::fs::metadata(p).map_or(2.0, |m| (m.len() as f64 / 40.0).sqrt().max(2.0)),
        None => c.surface.grid as f64,
    }
}

pub use roughcontact::study::estimate::solve;

/// The model of `static`'s solver (`--solver`, and `--boundary` for the BEM).
fn static_model(a: &super::static_cmd::StaticCmd) -> Model {
    use super::static_cmd::SolverArg;
    match a.solver {
        SolverArg::Bem => Model::HalfSpace { padded: a.bem.boundary == super::bem_args::BoundaryArg::Free },
        SolverArg::Tamaas => Model::HalfSpace { padded: false },
        _ => Model::Mesh,
    }
}

/// A contact case: its surface, then the solve by a solver of `model` over `steps` steps.
fn case(c: &CaseArgs, model: Model, layers: usize, order: usize, steps: usize) -> Estimate {
    let dim = match c.space {
        SpaceArg::TwoD => 2.0,
        SpaceArg::ThreeD => 3.0,
        SpaceArg::Auto if c.surface.kind == KindArg::Wm && c.surface.ridges == 1 && c.surface_file.is_none() => 2.0,
        SpaceArg::Auto => 3.0,
    };
    let n = case_grid(c);
    let surf = if c.surface_file.is_some() { budget::surface(n, 1.0) } else { surface(&c.surface) };
    surf.then(solve(model, dim, n, c.refine as f64, layers as f64, order as f64, steps as f64))
}

/// The command line as the user would name the run in an error (`static`, `surface`, ...).
fn name(cmd: &Command) -> &'static str {
    match cmd {
        Command::Surface(_) => "surface",
        Command::Static(_) => "static",
        Command::Deck(_) => "deck",
        Command::Fit(_) => "fit",
        Command::Free(_) => "free",
        Command::Response(_) => "response",
        Command::Frc(_) => "frc",
        Command::Study(_) => "study",
        Command::Compare(_) => "compare",
        Command::Bench(_) => "bench",
        Command::Map(_) => "map",
        Command::Analyse(_) => "analyse",
    }
}

/// The estimate of a command from its flags (study and compare estimate their files
/// themselves, once read: [`check_estimate`]).
fn estimate(cmd: &Command) -> Estimate {
    match cmd {
        Command::Surface(a) => surface(&a.surface),
        Command::Static(a) => {
            let steps = a.bem.load.as_ref().map_or(a.case.steps, |l| l.len().max(a.case.steps));
            case(&a.case, static_model(a), a.layers, 1, steps)
        }
        Command::Deck(a) => surface(&a.case.surface).then(budget::rows(case_grid(&a.case).powi(2), 400.0, 10.0)),
        Command::Free(a) => {
            let per_curve = a.u0.as_ref().map_or(a.points as f64, |u| u.len() as f64);
            // One orbit: an adaptive quadrature of a few hundred evaluations; CSV, JSON, plot rows.
            budget::rows(per_curve * a.exponent.len().max(1) as f64, 600.0, 5e4)
        }
        Command::Response(a) => {
            // Each period: about 200 integrator steps of 7 stages; one Poincaré point kept per
            // period; the recorded periods sampled into the CSV and two plots.
            let kept = a.periods as f64 * 24.0
                + (a.record_periods.min(a.periods) as f64) * a.samples_per_period as f64 * 400.0;
            Estimate::new(kept, a.periods as f64 * 200.0 * 7.0 * 60.0)
        }
        Command::Frc(a) => {
            // A sweep integrates some hundred periods at each frequency, up and down; a
            // continuation starts from some hundred periods, then takes a few orbit
            // evaluations per step over its λ range (at least the range in steps of
            // --max-step, at most the continuation's point limit). Each period costs
            // [`budget::orbit`] at the lowest frequency (and the damping) of the run.
            let curves = a.exponent.len().max(1) as f64;
            let (lo, hi) = match a.continue_in {
                super::frc::ContinueArg::Force => (a.force_min.unwrap_or(0.01), a.force_max.unwrap_or(0.3)),
                super::frc::ContinueArg::Omega => (a.omega_min, a.omega_max),
            };
            let w = match a.continue_in {
                super::frc::ContinueArg::Force => a.omega.unwrap_or(1.0),
                super::frc::ContinueArg::Omega => a.omega_min,
            };
            let per = budget::orbit(w, a.damping);
            let step = if a.max_step > 0.0 && a.max_step.is_finite() { a.max_step } else { 0.03 };
            let range = if (hi - lo).is_finite() { (hi - lo).abs() } else { 1.0 };
            let limit = roughcontact::dynamics::continuation::Settings::default().max_points as f64;
            let orbits = if a.method == super::frc::MethodArg::Sweep {
                2.0 * a.sweep_points as f64 * 300.0
            } else {
                300.0 + (3.0 * range / step).min(limit) * 2.0 * 5.0
            };
            let points = if a.method == super::frc::MethodArg::Sweep { a.sweep_points as f64 } else { 1.0 };
            Estimate::new(2.0 * points * curves * 800.0, orbits * curves * per)
        }
        // The histogram: centres, counts and densities, a CSV row and a point of its figure
        // per bin (the file itself is read within the memory limit by its reader).
        Command::Analyse(a) => budget::rows(a.bins as f64, 24.0 + 80.0 + 120.0, 20.0),
        Command::Map(a) => super::map::estimate(a),
        Command::Fit(_) | Command::Study(_) | Command::Compare(_) | Command::Bench(_) => Estimate::default(),
    }
}

/// Refuse a command whose estimate exceeds the budget (before it runs).
pub fn check(cmd: &Command, limits: &LimitArgs) -> Result<()> {
    check_estimate(name(cmd), estimate(cmd), limits)
}

/// Refuse the run `what` when `e` exceeds the budget of `limits`.
pub fn check_estimate(what: &str, e: Estimate, limits: &LimitArgs) -> Result<()> {
    Ok(limits.budget().check(what, e)?)
}
