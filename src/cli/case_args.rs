//! The contact-case flags shared by `static` and `deck` (same names, same defaults).

use super::SurfaceArgs;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::fe::{ContactCase, MeshSpec, Mesher, Space};
use roughcontact::solvers::static_options::{MaterialKind, StaticOptions};
use std::path::PathBuf;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpaceArg {
    /// Plane strain in the x-z plane (forces for the full depth L).
    #[value(name = "2d")]
    TwoD,
    /// Full 3D block.
    #[value(name = "3d")]
    ThreeD,
    /// 2D when the surface varies in x only, else 3D.
    Auto,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum MaterialArg {
    Elastic,
    /// Von Mises with bilinear isotropic hardening (--yield, --tangent).
    Bilinear,
}

/// Surface, model space, material, displacement schedule and mesh size of a contact case.
#[derive(Args, Debug, Clone)]
pub struct CaseArgs {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    /// Read the surface from a file instead of generating it: X3P, GSF, height matrix or
    /// x,y,z table (a non-square grid is resampled to --grid points per side, for --solver bem or tamaas to
    /// square cells of its finer pixel size; the output says so).
    #[arg(long = "surface", value_name = "FILE")]
    pub surface_file: Option<PathBuf>,
    #[command(flatten)]
    pub surface_file_args: super::surface_file::SurfaceFileArgs,
    /// Model space; auto picks plane strain when the surface varies in x only.
    #[arg(long, value_enum, default_value_t = SpaceArg::Auto)]
    pub space: SpaceArg,
    #[arg(long, value_enum, default_value_t = MaterialArg::Elastic)]
    pub material: MaterialArg,
    /// Young's modulus E (Pa).
    #[arg(long, default_value_t = StaticOptions::default().young, allow_negative_numbers = true)]
    pub young: f64,
    /// Poisson's ratio ν.
    #[arg(long, default_value_t = StaticOptions::default().poisson, allow_negative_numbers = true)]
    pub poisson: f64,
    /// Yield strength Y (Pa), bilinear material.
    #[arg(long = "yield", default_value_t = StaticOptions::default().yield_strength, allow_negative_numbers = true)]
    pub yield_strength: f64,
    /// Tangent modulus E_t (Pa), bilinear material; 0 = perfectly plastic.
    #[arg(long = "tangent", default_value_t = StaticOptions::default().tangent_modulus, allow_negative_numbers = true)]
    pub tangent_modulus: f64,
    /// Final interference δ_max of the flat (m); required for displacement control (not with
    /// `static --load`).
    #[arg(long, allow_negative_numbers = true)]
    pub delta_max: Option<f64>,
    /// Number of equal displacement steps.
    #[arg(long, default_value_t = StaticOptions::default().steps)]
    pub steps: usize,
    /// Subdivisions of each surface-grid cell in x and y (Gmsh: top mesh size = spacing / refine).
    #[arg(long, default_value_t = StaticOptions::default().refine)]
    pub refine: usize,
    /// Thickness (mesh-size) ratio of the bottom to the top (≥ 1).
    #[arg(long, default_value_t = StaticOptions::default().grading)]
    pub grading: f64,
}

/// `--timeout SECONDS` of the external programs a command runs.
#[derive(Args, Debug, Clone)]
pub struct TimeoutArgs {
    /// Seconds an external program (Gmsh, a solver) may run before it is killed.
    #[arg(long, value_name = "SECONDS", default_value_t = StaticOptions::default().timeout, value_parser = super::limits::parse_positive)]
    pub timeout: f64,
}

impl TimeoutArgs {
    pub fn duration(&self) -> std::time::Duration {
        std::time::Duration::try_from_secs_f64(self.timeout).unwrap_or(std::time::Duration::MAX)
    }
}

/// The inputs of a case in one line, for the context of a failed solve (so that a numerical
/// failure names what caused it).
pub fn inputs(case: &ContactCase) -> String {
    let m = &case.material;
    let schedule = if case.delta_max.is_nan() {
        "load control".to_string()
    } else {
        format!("δ_max = {:e} m, {} steps", case.delta_max, case.steps)
    };
    format!(
        "solving the contact case (E = {:e} Pa, ν = {}, {schedule}, grid {n} x {n}, L = {:e} m, refine {}, {} layers)",
        m.young(),
        m.poisson(),
        case.surface.length,
        case.mesh.refinement,
        case.mesh.layers,
        n = case.surface.n,
    )
}

impl CaseArgs {
    /// The library's case options of these flags (layers and the fit window are `static`'s
    /// own flags: the defaults here).
    pub fn options(&self) -> StaticOptions {
        StaticOptions {
            material: match self.material {
                MaterialArg::Elastic => MaterialKind::Elastic,
                MaterialArg::Bilinear => MaterialKind::Bilinear,
            },
            young: self.young,
            poisson: self.poisson,
            yield_strength: self.yield_strength,
            tangent_modulus: self.tangent_modulus,
            steps: self.steps,
            refine: self.refine,
            grading: self.grading,
            ..StaticOptions::default()
        }
    }

    /// The validated case for the given mesher, layers and element order, and a sentence
    /// saying which model space was chosen and why.
    pub fn case(&self, mesher: Mesher, layers: usize, order: usize) -> Result<(ContactCase, String)> {
        self.case_for(mesher, layers, order, false, false)
    }

    /// [`CaseArgs::case`] for a solver without a mesh (`half_space`: the BEM, Tamaas), which takes a
    /// measured file on its native grid, or on square cells of its finer pixel size when the
    /// grid is not square (instead of `--grid`). Under load control (`loads`) the case has no
    /// δ schedule: `--delta-max` is not given, and `delta_max` is NaN until the solve says
    /// which δ the loads reached.
    pub fn case_for(
        &self,
        mesher: Mesher,
        layers: usize,
        order: usize,
        half_space: bool,
        loads: bool,
    ) -> Result<(ContactCase, String)> {
        let delta_max = match (self.delta_max, loads) {
            (Some(d), false) => d,
            (None, true) => f64::NAN,
            (Some(d), true) => anyhow::bail!(
                "--delta-max {} is not used with --load (load control reads δ back at each load): give one of them",
                roughcontact::error::number(d)
            ),
            (None, false) => anyhow::bail!(
                "--delta-max is required (the final δ of the displacement schedule){}",
                if half_space { ", or --load P1,P2,... (N) for load control" } else { "" }
            ),
        };
        let (surface, file_note) = match &self.surface_file {
            Some(p) => {
                let (map, note) = super::surface_file::load(p, &self.surface_file_args, self.surface.grid, half_space)
                    .with_context(|| format!("reading --surface {}", p.display()))?;
                (map, Some(note))
            }
            None => (self.surface.height_map()?, None),
        };
        let (space, note) = match self.space {
            SpaceArg::TwoD if !surface.is_extruded_in_y() => anyhow::bail!(
                "--space 2d: the surface varies in y (by {:.1e} of its height range), and plane strain would \
                 model only its section y = 0; use --space 3d (or auto), or a surface that varies in x only (--ridges 1)",
                surface.y_variation()
            ),
            SpaceArg::TwoD => (Space::TwoD, "plane strain (2D, --space 2d)".to_string()),
            SpaceArg::ThreeD => (Space::ThreeD, "3D (--space 3d)".to_string()),
            SpaceArg::Auto if surface.is_extruded_in_y() => (
                Space::TwoD,
                "the surface varies in x only: plane strain (2D), forces for the full depth L".to_string(),
            ),
            SpaceArg::Auto => (Space::ThreeD, "the surface varies in x and y: 3D".to_string()),
        };
        let note = match file_note {
            Some(f) => format!("{note}; {f}"),
            None => note,
        };
        let material = self.options().material();
        let case = ContactCase {
            surface,
            space,
            mesh: MeshSpec { mesher, refinement: self.refine, layers, grading: self.grading, order },
            material,
            delta_max,
            steps: self.steps,
        };
        if loads {
            case.validate_setup()?;
        } else {
            case.validate()?;
        }
        for w in case.warnings() {
            eprintln!("warning: {w}");
        }
        Ok((case, note))
    }
}
