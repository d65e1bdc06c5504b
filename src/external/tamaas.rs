//! Tamaas (2.9, `pip install tamaas`): the established periodic FFT-BEM package (Frérot,
//! Anciaux, Rey, Pham-Ba & Molinari 2020, "Tamaas: a library for elastic-plastic contact of
//! periodic rough surfaces", JOSS 5(51), 2121) as a fifth external solver, by
//! `templates/contact_tamaas.py`.
//!
//! Problem: the height map as one period of a periodic surface on an elastic half-space
//! (E* = E/(1 - ν²)), pressed by a rigid frictionless flat; 3D: the samples of one period L,
//! as the `bem` solver takes them ([`crate::surface::HeightMap::intervals`] per side: all N of
//! an open grid, the first N-1 of a closed one, whose row and column N-1 sit at x = L); plane
//! strain: the section y = 0, the same samples of it (force per unit depth × L). Tamaas solves it with the periodic
//! spectral kernel ũ = 2 p̃/(E* |q|) and the Polonsky-Keer constrained conjugate gradient, or,
//! for a bilinear material, with the pressure cap p ≤ H = [`HARDNESS_FACTOR`] · Y (Tabor 1951,
//! "The Hardness of Metals") by Kato's saturated solver; see docs/theory.md, half-space section.
//! Convention (Tamaas: u = h where in contact): the approach from first contact is
//! δ = max h - mean u, the mean gap mean u - mean h = (max h - mean h) - δ. Displacement
//! control imposes the mean gap (elastic) or bisects the load (capped); load control imposes
//! the mean pressure W / L² and reads δ back. Nothing here is numerical: the numbers come from
//! Tamaas.
//!
//! The interpreter: [`Tamaas::python`] (`--python PATH`), else the environment variable
//! `TAMAAS_PYTHON`, else the first `python3` on `PATH` that imports tamaas.

use super::process::{render, write_file, Invocation, Program};
use super::{curve, number_list, parse_curve_csv, top_heights, Deck, DEFAULT_TIMEOUT};
use crate::error::{Error, Result};
use crate::fe::case::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, Space, WorkDir};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

pub const TEMPLATE: &str = include_str!("../../templates/contact_tamaas.py");
pub const SCRIPT: &str = "contact_tamaas.py";
pub const OUTPUT: &str = "curve_tamaas.csv";
pub const HEIGHTS: &str = "surface_tamaas.csv";
/// How the deck's stderr line on a step that did not converge starts.
pub const NOT_CONVERGED: &str = "roughcontact: Tamaas did not converge";
/// H / Y of the pressure cap for a bilinear material (Tabor 1951: H ≈ 2.8 Y).
pub const HARDNESS_FACTOR: f64 = 2.8;
/// Tamaas's solver tolerance (its relative error measure).
pub const TOLERANCE: f64 = 1e-12;
/// How to install Tamaas, named when it is missing.
pub const INSTALL: &str = "python3 -m venv /work/venvs/tamaas && /work/venvs/tamaas/bin/pip install tamaas";

/// Displacement control (the case's δ steps) or load control (given total forces).
#[derive(Debug, Clone, PartialEq)]
pub enum Control {
    Displacement,
    Load(Vec<f64>),
}

/// The Tamaas solver: which Python interpreter, time limit.
#[derive(Debug, Clone)]
pub struct Tamaas {
    /// An explicit interpreter (`--python PATH`); None: `TAMAAS_PYTHON`, else the PATH search.
    pub python: Option<PathBuf>,
    pub timeout: Duration,
}

impl Default for Tamaas {
    fn default() -> Self {
        Tamaas { python: None, timeout: DEFAULT_TIMEOUT }
    }
}

fn imports_tamaas(python: &Path) -> bool {
    Command::new(python)
        .args(["-c", "import tamaas"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

fn missing(what: &str) -> Error {
    Error::External {
        program: "tamaas".into(),
        command: "python3 -c 'import tamaas'".into(),
        workdir: std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/")),
        status: "not found".into(),
        log_tail: format!(
            "{what}; install Tamaas with: {INSTALL} (then pass --python /work/venvs/tamaas/bin/python3 or set TAMAAS_PYTHON)"
        ),
    }
}

impl Tamaas {
    /// The interpreter that imports tamaas: `python`, `TAMAAS_PYTHON`, or the first `python3`
    /// on PATH that does; an error naming the pip command otherwise.
    pub fn interpreter(&self) -> Result<PathBuf> {
        let given = self.python.clone().map(|p| (p, "--python")).or_else(|| {
            std::env::var_os("TAMAAS_PYTHON").filter(|v| !v.is_empty()).map(|v| (PathBuf::from(v), "TAMAAS_PYTHON"))
        });
        if let Some((p, source)) = given {
            return if imports_tamaas(&p) {
                Ok(p)
            } else {
                Err(missing(&format!("{source} {} cannot import tamaas", p.display())))
            };
        }
        let path = std::env::var_os("PATH").unwrap_or_default();
        for dir in std::env::split_paths(&path) {
            let p = dir.join("python3");
            if p.is_file() && imports_tamaas(&p) {
                return Ok(p);
            }
        }
        Err(missing("no python3 on PATH imports tamaas"))
    }

    /// The heights Tamaas gets: one period, as (rows, columns, heights row by row) (3D: (N-1)
    /// rows of N-1 for a closed grid, N of N for an open one: m =
    /// [`crate::surface::HeightMap::intervals`]; 2D: one row of m).
    pub fn period_heights(case: &ContactCase) -> (usize, usize, Vec<f64>) {
        let hm = &case.surface;
        let m = hm.intervals();
        match case.space {
            Space::ThreeD => (m, m, (0..m).flat_map(|i| hm.z[i * hm.n..i * hm.n + m].iter().copied()).collect()),
            Space::TwoD => (1, m, top_heights(case)[..m].to_vec()),
        }
    }

    /// The heights Tamaas gets ([`Tamaas::period_heights`]) as CSV rows.
    pub fn heights_csv(case: &ContactCase) -> String {
        let (rows, cols, z) = Self::period_heights(case);
        let mut out = String::new();
        for i in 0..rows {
            let row = z[i * cols..(i + 1) * cols].iter().map(|z| format!("{z:e}")).collect::<Vec<_>>().join(",");
            let _ = writeln!(out, "{row}");
        }
        out
    }

    /// The approach of full contact of the period Tamaas gets, z_max - z_mean (m): on a
    /// periodic surface the mean deflection is the approach, so an elastic δ at or beyond it
    /// has no solution (the mean gap Tamaas would be given is negative).
    pub fn full_contact_approach(case: &ContactCase) -> f64 {
        let (_, _, z) = Self::period_heights(case);
        let max = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        max - z.iter().sum::<f64>() / z.len() as f64
    }

    /// The pressure cap (Pa): ∞ for an elastic material, `HARDNESS_FACTOR` · Y for a bilinear one.
    pub fn pressure_cap(material: &Material) -> f64 {
        match material {
            Material::Elastic { .. } => f64::INFINITY,
            Material::Bilinear { yield_strength, .. } => HARDNESS_FACTOR * yield_strength,
        }
    }

    /// Check `case` under `control` before anything is written: the material, a grid of at
    /// least 3 points, finite positive loads, or a valid δ schedule that stays below full
    /// contact for an elastic material ([`Tamaas::full_contact_approach`]).
    pub fn check(case: &ContactCase, control: &Control) -> Result<()> {
        case.material.validate()?;
        if case.surface.n < 3 {
            return Err(Error::param("grid", case.surface.n, "Tamaas needs a grid of at least 3 points per side"));
        }
        match control {
            Control::Displacement => {
                case.validate()?;
                let full = Self::full_contact_approach(case);
                if Self::pressure_cap(&case.material).is_infinite() && case.delta_max >= full {
                    // The same bound, in the same words, as the built-in periodic BEM.
                    return Err(Error::param(
                        "delta_max",
                        crate::error::number(case.delta_max),
                        &format!("needs more than full contact: a periodic surface is in full contact at δ = z_max - z_mean = {full:e} m"),
                    ));
                }
            }
            Control::Load(w) => {
                if w.is_empty() || w.iter().any(|v| !v.is_finite() || *v <= 0.0) {
                    return Err(Error::param("loads", format!("{w:?}"), "loads must be finite and > 0 (N)"));
                }
            }
        }
        Ok(())
    }

    /// The script for `case` under `control` ([`Tamaas::check`]ed).
    pub fn script(case: &ContactCase, control: &Control) -> Result<String> {
        Self::check(case, control)?;
        let (mode, values) = match control {
            Control::Displacement => ("displacement", case.deltas()),
            Control::Load(w) => ("load", w.clone()),
        };
        let cap = Self::pressure_cap(&case.material);
        let l = case.surface.length;
        render(
            TEMPLATE,
            &[
                ("heights_file", HEIGHTS.to_string()),
                ("output", OUTPUT.to_string()),
                ("length", format!("{l:e}")),
                ("area", format!("{:e}", l * l)),
                ("young", format!("{:e}", case.material.young())),
                ("poisson", format!("{:e}", case.material.poisson())),
                ("mode", mode.to_string()),
                ("values", number_list(&values)),
                ("pmax", if cap.is_finite() { format!("{cap:e}") } else { "float(\"inf\")".to_string() }),
                ("tolerance", format!("{TOLERANCE:e}")),
            ],
        )
    }

    /// Write the height file and the script into `dir`.
    pub fn prepare(&self, case: &ContactCase, control: &Control, dir: &Path) -> Result<Deck> {
        let script = Self::script(case, control)?;
        let python = self.interpreter()?;
        write_file(dir, HEIGHTS, &Self::heights_csv(case))?;
        write_file(dir, SCRIPT, &script)?;
        let program = Program::new(&python.to_string_lossy(), "tamaas (pip)");
        Ok(Deck {
            mesh: None,
            run: Invocation::new(program, &[SCRIPT], "tamaas", self.timeout),
            output: OUTPUT,
            tested_with: "Tamaas 2.9.0 (pip, Python 3.11, numpy 2)",
            description: "Tamaas 2.9: periodic elastic half-space (FFT-BEM, Polonsky-Keer; pressure cap by Kato's saturated solver), rigid frictionless flat.",
        })
    }

    /// Run `control` on `case` in `work`.
    pub fn run(&self, case: &ContactCase, control: &Control, work: &WorkDir) -> Result<ForceCurve> {
        let dir = work.path();
        let deck = self.prepare(case, control, dir)?;
        let run = deck.run.run(dir).map_err(|e| not_converged(e, dir))?;
        let out = dir.join(OUTPUT);
        let (mut points, dofs) = match control {
            Control::Displacement => parse_curve_csv(&out, case, &deck.run, dir)?,
            Control::Load(w) => parse_load_csv(&out, w, &deck.run, dir)?,
        };
        // The contact area: the grid points in contact times a cell (3D: h², a profile: h × L,
        // for the full depth L, as the bem solver reports it).
        let l = case.surface.length;
        let h = case.surface.spacing();
        let cell = if case.space == Space::TwoD { h * l } else { h * h };
        for p in &mut points {
            p.contact_area = p.contact_nodes.map(|n| n as f64 * cell);
        }
        Ok(curve("tamaas", case, points, dofs, &run))
    }

    /// The approach δ (m) at each total force in `loads` (N), by load control.
    pub fn approach_at_loads(&self, case: &ContactCase, loads: &[f64], work: &WorkDir) -> Result<ForceCurve> {
        self.run(case, &Control::Load(loads.to_vec()), work)
    }
}

/// Parse a load-controlled output (CSV: step,delta,force,contact_nodes,iterations,dofs): the
/// forces must be the requested ones.
fn parse_load_csv(path: &Path, loads: &[f64], inv: &Invocation, dir: &Path) -> Result<(Vec<ForcePoint>, usize)> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| inv.failure(dir, &format!("output {} missing ({e})", path.display())))?;
    let bad = |line: usize, msg: String| Error::Parse { path: path.to_path_buf(), line, message: msg };
    let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
    let line_of = |p: Option<&csv::Position>| p.map_or(1, |p| p.line() as usize);
    const HEADER: [&str; 6] = ["step", "delta", "force", "contact_nodes", "iterations", "dofs"];
    let header = reader.headers().map_err(|e| bad(line_of(e.position()), e.to_string()))?;
    if !header.iter().eq(HEADER) {
        return Err(bad(1, format!("expected the header {}", HEADER.join(","))));
    }
    let mut points = Vec::new();
    let mut dofs = 0;
    for record in reader.records() {
        let f = record.map_err(|e| bad(line_of(e.position()), e.to_string()))?;
        let line = line_of(f.position());
        let num = |k: usize| f.get(k).and_then(|s| s.parse::<f64>().ok()).filter(|v| v.is_finite());
        let int = |k: usize| f.get(k).and_then(|s| s.parse::<usize>().ok());
        let (Some(delta), Some(force), Some(nc), Some(n)) = (num(1), num(2), int(3), int(5)) else {
            return Err(bad(
                line,
                "expected step,delta,force,contact_nodes,iterations,dofs with finite numbers".into(),
            ));
        };
        let want = loads.get(points.len()).copied().unwrap_or(f64::NAN);
        if !((force - want).abs() <= 1e-9 * want.abs()) {
            return Err(bad(line, format!("force {force:e}, expected the load {want:e}")));
        }
        dofs = n;
        points.push(ForcePoint { delta, force, contact_nodes: Some(nc), contact_area: None });
    }
    if points.len() != loads.len() {
        return Err(bad(
            text.lines().count(),
            format!("{} loads in the output, expected {}", points.len(), loads.len()),
        ));
    }
    Ok((points, dofs))
}

/// The deck's own line on a step Tamaas did not converge in (it names the step, the δ or load,
/// the contact count of the step before and what was tried), as a [`Error::NotConverged`];
/// any other failure as it came.
fn not_converged(e: Error, dir: &Path) -> Error {
    if let Error::External { log_tail, .. } = &e {
        if let Some(line) = log_tail.lines().find_map(|l| l.trim().strip_prefix(NOT_CONVERGED)) {
            return Error::NotConverged {
                method: "Tamaas".into(),
                detail: format!("{}(work dir {})", line.trim_start(), dir.display()),
            };
        }
    }
    e
}

impl ContactSolver for Tamaas {
    fn name(&self) -> &str {
        "tamaas"
    }
    fn solve(&self, case: &ContactCase, work: &WorkDir) -> Result<ForceCurve> {
        self.run(case, &Control::Displacement, work)
    }
}
