//! Subcommands and the flags they share.

pub mod adhesion_args;
pub mod adhesive;
pub mod analyse;
pub mod bem_args;
pub mod bench;
pub mod case_args;
pub mod compare;
pub mod deck;
pub mod fit;
pub mod frc;
pub mod frc_force;
pub mod free;
pub mod limits;
pub mod map;
pub mod oscillator_args;
pub mod output;
pub mod response;
pub mod static_cmd;
pub mod study;
pub mod study_shard;
pub mod surface;
pub mod surface_file;

use anyhow::Result;
use clap::{Args, Parser, Subcommand, ValueEnum};
use roughcontact::report::OutputDir;
use roughcontact::study::config::{ridge_start, DEFAULT_GRID};
use roughcontact::surface::{HeightMap, RidgeIndexing, SpectralAmplitude, SpectralParams, SurfaceKind, WmParams};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "roughcontact",
    version,
    about = "Dynamics of rough fractal contacts: surfaces, static contact, power-law fits, contact oscillators"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    #[command(flatten)]
    pub limits: limits::LimitArgs,
}

/// The parsed command line. Every flag that takes a value accepts a leading '-' (so
/// `--roughness -1e-11` reaches the range check, which names the flag, instead of being read
/// as an unknown flag).
pub fn parse() -> Cli {
    use clap::{CommandFactory, FromArgMatches};
    let cmd = negative_numbers(Cli::command());
    let matches = cmd.clone().get_matches();
    let mut cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    if let (Command::Static(s), Some(("static", m)), Some(sub)) =
        (&mut cli.command, matches.subcommand(), cmd.find_subcommand("static"))
    {
        s.given = given_flags(sub, m);
    }
    cli
}

/// The long flags of `cmd` given on the command line (not defaulted), as `--name`.
pub fn given_flags(cmd: &clap::Command, m: &clap::ArgMatches) -> Vec<String> {
    cmd.get_arguments()
        .filter(|a| m.value_source(a.get_id().as_str()) == Some(clap::parser::ValueSource::CommandLine))
        .filter_map(|a| a.get_long().map(|l| format!("--{l}")))
        .collect()
}

/// `cmd` with every flag that takes one value accepting a value that starts with '-', in
/// every subcommand (clap's `allow_negative_numbers` alone misses `-1e-11`).
pub fn negative_numbers(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(|a| {
        let one_value = a.get_num_args().is_none_or(|n| n.min_values() == 1 && n.max_values() == 1);
        if a.get_action().takes_values() && !a.is_positional() && one_value {
            a.allow_hyphen_values(true)
        } else {
            a
        }
    })
    .mut_subcommands(negative_numbers)
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Generate a rough surface (Weierstrass-Mandelbrot) or an analytic test surface.
    Surface(surface::SurfaceCmd),
    /// Static force-displacement curve of the rough block pressed by a rigid flat.
    Static(static_cmd::StaticCmd),
    /// Write a self-contained input deck for an external solver.
    Deck(deck::DeckCmd),
    /// Fit P* = k (δ*)^n to a force curve.
    Fit(fit::FitCmd),
    /// Free vibration of the contact oscillator: u_max and Ω₀(u₀).
    Free(free::FreeCmd),
    /// Forced time history of the contact oscillator.
    Response(response::ResponseCmd),
    /// Frequency-response curve of the contact oscillator.
    Frc(frc::FrcCmd),
    /// The (Ω, F̂) map: fold curves, cusps, contact-loss and Taylor boundaries, period doubling.
    Map(map::MapCmd),
    /// Run a study file end to end.
    Study(study::StudyCmd),
    /// Solve one contact case with several solvers and compare.
    Compare(compare::CompareCmd),
    /// Speed against error of every numerical method.
    Bench(bench::BenchCmd),
    /// Statistics of a measured or generated topography (X3P, GSF, matrix, xyz): Rq, slopes, PSD, H.
    Analyse(analyse::AnalyseCmd),
}

/// Library field → command-line flag, where they differ: the one place the CLI renames the
/// fields that library errors name.
pub const FLAG_OF_FIELD: [(&str, &str); 5] = [
    ("fractal_dimension", "--dimension"),
    ("yield_strength", "--yield"),
    ("tangent_modulus", "--tangent"),
    ("delta_max", "--delta-max"),
    ("max_step", "--max-step"),
];

/// The one-line text of an error for `error: ...`: the whole chain, with each library field
/// that a parameter error names replaced by the flag that sets it.
pub fn error_line(e: &anyhow::Error) -> String {
    // The chain, each cause once (an I/O error's text is in its context already).
    let mut msg = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if msg.contains(&text) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&text);
    }
    let mut msg = roughcontact::error::shorten_numbers(&msg.replace('\n', " | "));
    for cause in e.chain() {
        if let Some(roughcontact::Error::InvalidParameter { name, .. }) =
            cause.downcast_ref::<roughcontact::Error>().map(roughcontact::Error::root)
        {
            if let Some((_, flag)) = FLAG_OF_FIELD.iter().find(|(f, _)| f == name) {
                let named = format!("invalid parameter {name} =");
                msg = msg.replace(&named, &format!("invalid parameter {flag} ="));
            }
        }
    }
    msg
}

pub fn run(cli: Cli) -> Result<()> {
    roughcontact::budget::set_memory_limit(cli.limits.budget().max_bytes);
    limits::check(&cli.command, &cli.limits)?;
    let limits = cli.limits;
    match cli.command {
        Command::Surface(a) => surface::run(a),
        Command::Static(a) => static_cmd::run(a),
        Command::Deck(a) => deck::run(a),
        Command::Fit(a) => fit::run(a),
        Command::Free(a) => free::run(a),
        Command::Response(a) => response::run(a),
        Command::Frc(a) => frc::run(a),
        Command::Map(a) => map::run(a),
        Command::Study(a) => study::run(a, &limits),
        Command::Compare(a) => compare::run(a, &limits),
        Command::Bench(a) => bench::run(a),
        Command::Analyse(a) => analyse::run(a),
    }
}

/// `-o DIR` and `--json`, shared by every subcommand.
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "output", default_value = "roughcontact-out")]
    pub output: PathBuf,
    /// Print one JSON object on stdout instead of human-readable text.
    #[arg(long)]
    pub json: bool,
}

impl OutputArgs {
    /// Check the directory is usable before doing any work (nothing is created).
    pub fn check(&self) -> Result<()> {
        OutputDir::check(&self.output)?;
        Ok(())
    }
    pub fn create(&self) -> Result<OutputDir> {
        Ok(OutputDir::create(&self.output)?)
    }
    /// Print `value` as JSON when `--json`, else the human text.
    pub fn emit(&self, value: &serde_json::Value, human: &str) {
        if self.json {
            let text = serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
            output::stdout(&format!("{text}\n"));
        } else {
            output::stdout(human);
        }
    }
    /// A progress bar, hidden under `--json` or when stderr is not a terminal.
    pub fn progress(&self, len: u64, message: &str) -> indicatif::ProgressBar {
        use std::io::IsTerminal;
        if self.json || !std::io::stderr().is_terminal() {
            return indicatif::ProgressBar::hidden();
        }
        let pb = indicatif::ProgressBar::new(len);
        pb.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})")
                .unwrap()
                .progress_chars("=> "),
        );
        pb.set_message(message.to_string());
        pb
    }
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum KindArg {
    /// Weierstrass-Mandelbrot fractal (Yan-Komvopoulos form).
    Wm,
    /// One paraboloidal asperity of radius --radius at the block centre (Hertz check).
    Paraboloid,
    /// A flat top.
    Flat,
    /// Isotropic self-affine surface from a PSD with random phases, periodic (--hurst or
    /// --dimension, --rolloff, --cutoff, --rq).
    Spectral,
}

/// The surface flags, the same wherever a command takes a surface. Defaults: the library's
/// [`WmParams::default`] (the thesis values), a 50 × 50 grid.
#[derive(Args, Debug, Clone)]
pub struct SurfaceArgs {
    /// Surface kind.
    #[arg(long, value_enum, default_value_t = KindArg::Wm)]
    pub kind: KindArg,
    /// Fractal dimension D, 2 < D < 3.
    #[arg(long, default_value_t = WmParams::default().fractal_dimension, allow_negative_numbers = true)]
    pub dimension: f64,
    /// Fractal roughness G (m), > 0.
    #[arg(long, default_value_t = WmParams::default().roughness, allow_negative_numbers = true)]
    pub roughness: f64,
    /// Sample length L (m): the block edge.
    #[arg(long, default_value_t = WmParams::default().length, allow_negative_numbers = true)]
    pub length: f64,
    /// Cut-off length L_s (m), 0 < L_s < L.
    #[arg(long, default_value_t = WmParams::default().cutoff, allow_negative_numbers = true)]
    pub cutoff: f64,
    /// Frequency density γ > 1.
    #[arg(long, default_value_t = WmParams::default().gamma, allow_negative_numbers = true)]
    pub gamma: f64,
    /// Number of ridges M ≥ 1 (M = 1: the surface varies in x only).
    #[arg(long, default_value_t = WmParams::default().ridges)]
    pub ridges: usize,
    /// First ridge index: 1 (m = 1..M, default) or 0 (the thesis's printed m = 0..M).
    #[arg(long, default_value_t = ridge_start(WmParams::default().indexing), value_parser = clap::value_parser!(u8).range(0..=1))]
    pub ridge_start: u8,
    /// Grid points per side N ≥ 2.
    #[arg(long, default_value_t = DEFAULT_GRID)]
    pub grid: usize,
    /// Seed of the random phases.
    #[arg(long, default_value_t = WmParams::default().seed)]
    pub seed: u64,
    /// Apex radius of curvature R (m) for --kind paraboloid.
    #[arg(long, default_value_t = 1e-5, allow_negative_numbers = true)]
    pub radius: f64,
    /// Hurst exponent H for --kind spectral (default 3 - --dimension).
    #[arg(long, allow_negative_numbers = true)]
    pub hurst: Option<f64>,
    /// Roll-off wavelength λ_r (m) for --kind spectral (default L: no roll-off).
    #[arg(long, allow_negative_numbers = true)]
    pub rolloff: Option<f64>,
    /// Rms height Rq (m) of a --kind spectral surface.
    #[arg(long, default_value_t = 1e-9, allow_negative_numbers = true)]
    pub rq: f64,
}

impl SurfaceArgs {
    pub fn kind(&self) -> SurfaceKind {
        match self.kind {
            KindArg::Wm => SurfaceKind::Wm(WmParams {
                fractal_dimension: self.dimension,
                roughness: self.roughness,
                length: self.length,
                cutoff: self.cutoff,
                gamma: self.gamma,
                ridges: self.ridges,
                indexing: if self.ridge_start == 0 { RidgeIndexing::FromZero } else { RidgeIndexing::FromOne },
                seed: self.seed,
            }),
            KindArg::Paraboloid => SurfaceKind::Paraboloid { radius: self.radius, length: self.length },
            KindArg::Flat => SurfaceKind::Flat { length: self.length },
            KindArg::Spectral => SurfaceKind::Spectral(SpectralParams {
                hurst: self.hurst.unwrap_or(3.0 - self.dimension),
                length: self.length,
                rolloff: self.rolloff.unwrap_or(self.length),
                cutoff: self.cutoff,
                amplitude: SpectralAmplitude::Rq(self.rq),
                seed: self.seed,
            }),
        }
    }
    pub fn height_map(&self) -> Result<HeightMap> {
        Ok(HeightMap::generate(&self.kind(), self.grid)?)
    }
}

/// `--from-fit FILE.json` and the static operating point, shared by `free`, `response`, `frc`.
#[derive(Args, Debug, Clone)]
pub struct FromFitArgs {
    /// Take the exponent n from a fit report (fit.json of `roughcontact fit`): the law valid
    /// at the static operating point (instead of --exponent).
    #[arg(long, value_name = "FILE.json", conflicts_with = "exponent")]
    pub from_fit: Option<PathBuf>,
    /// Static operating point δ*_s = z_s/L (normalised static interference); default: the
    /// geometric middle of the fit window.
    #[arg(
        long,
        value_name = "DELTA_STAR",
        requires = "from_fit",
        conflicts_with = "static_load",
        allow_negative_numbers = true
    )]
    pub operating_point: Option<f64>,
    /// Static load W [N]: P*_s = W/(A0 E'), δ*_s by inverting the fitted law (needs --length, --area, --e-star).
    #[arg(long, value_name = "W", requires_all = ["from_fit", "length", "area", "e_star"], allow_negative_numbers = true)]
    pub static_load: Option<f64>,
    /// Nominal length L [m] (with --static-load; gives z_s = δ*_s L).
    #[arg(long, value_name = "L", requires = "static_load", allow_negative_numbers = true)]
    pub length: Option<f64>,
    /// Nominal contact area A0 [m²] (with --static-load).
    #[arg(long, value_name = "A0", requires = "static_load", allow_negative_numbers = true)]
    pub area: Option<f64>,
    /// Effective modulus E' [Pa] (with --static-load).
    #[arg(long = "e-star", value_name = "E", requires = "static_load", allow_negative_numbers = true)]
    pub e_star: Option<f64>,
}

/// The law taken from a fit report, and the file it came from.
pub struct FromFit {
    pub file: PathBuf,
    pub law: roughcontact::fit::operating::OperatingLaw,
}

impl FromFitArgs {
    /// The law at the operating point, or `None` without `--from-fit`.
    pub fn resolve(&self) -> Result<Option<FromFit>> {
        use anyhow::Context;
        use roughcontact::fit::operating::{operating_law, OperatingPoint};
        let Some(file) = &self.from_fit else { return Ok(None) };
        let report = roughcontact::fit::read_fit(file).with_context(|| format!("--from-fit {}", file.display()))?;
        let point = match (self.operating_point, self.static_load) {
            (Some(d), _) => OperatingPoint::DeltaStar(d),
            (None, Some(load)) => OperatingPoint::Load {
                load,
                length: self.length.unwrap_or(f64::NAN),
                area: self.area.unwrap_or(f64::NAN),
                e_star: self.e_star.unwrap_or(f64::NAN),
            },
            (None, None) => OperatingPoint::WindowMiddle,
        };
        let law = operating_law(&report, point).with_context(|| format!("--from-fit {}", file.display()))?;
        Ok(Some(FromFit { file: file.clone(), law }))
    }

    /// The exponent: from the fit when given, else `explicit` (clap makes one of them present).
    pub fn exponent(&self, fit: &Option<FromFit>, explicit: Option<f64>) -> Result<f64> {
        match (fit, explicit) {
            (Some(f), _) => Ok(f.law.n),
            (None, Some(n)) => Ok(n),
            (None, None) => anyhow::bail!("give --exponent N or --from-fit FILE.json"),
        }
    }
}

impl FromFit {
    /// The `from_fit` object of the JSON output.
    pub fn json(&self) -> serde_json::Value {
        let l = &self.law;
        serde_json::json!({"file": self.file.display().to_string(), "delta_star": l.delta_star, "k": l.k, "n": l.n, "segment": l.segment, "z_s": l.z_s, "note": l.note})
    }
    /// The line of the human output.
    pub fn human(&self) -> String {
        format!("from fit {}: {}\n", self.file.display(), self.law.note)
    }
}
