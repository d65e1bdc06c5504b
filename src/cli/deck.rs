//! `roughcontact deck`: a self-contained input deck for an external program (Gmsh, FEniCSx,
//! FreeFEM, CalculiX): mesh or geometry, script, `run.sh` with the exact command line and a
//! README; it runs without roughcontact.

use super::{OutputArgs, SurfaceArgs};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::external::{gmsh, CalculiX, Deck, FenicsX, FreeFem, Gmsh};
use roughcontact::fe::case::{ContactCase, Material, MeshSpec, Mesher, Space};
use roughcontact::surface::HeightMap;
use serde_json::json;
use std::path::PathBuf;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeckSolver {
    /// Only the geometry (block.geo) and the Gmsh command that meshes it.
    Gmsh,
    Fenicsx,
    Freefem,
    Calculix,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpaceArg {
    /// Plane strain in the x-z plane (the section y = 0).
    #[value(name = "2d")]
    TwoD,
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

/// The contact-case flags (the same names as `roughcontact static`).
#[derive(Args, Debug, Clone)]
pub struct CaseArgs {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    /// Read the height map from a CSV file (columns x,y,z) instead of generating it.
    #[arg(long = "surface", value_name = "FILE.csv")]
    pub surface_file: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = SpaceArg::Auto)]
    pub space: SpaceArg,
    #[arg(long, value_enum, default_value_t = MaterialArg::Elastic)]
    pub material: MaterialArg,
    /// Young's modulus E (Pa).
    #[arg(long, default_value_t = 200e9, allow_negative_numbers = true)]
    pub young: f64,
    /// Poisson's ratio ν.
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    pub poisson: f64,
    /// Yield strength Y (Pa), bilinear material.
    #[arg(long = "yield", default_value_t = 250e6, allow_negative_numbers = true)]
    pub yield_strength: f64,
    /// Tangent modulus E_t (Pa), bilinear material; 0 = perfectly plastic.
    #[arg(long = "tangent", default_value_t = 10e9, allow_negative_numbers = true)]
    pub tangent_modulus: f64,
    /// Final interference δ_max of the flat (m).
    #[arg(long, allow_negative_numbers = true)]
    pub delta_max: f64,
    /// Number of equal displacement steps.
    #[arg(long, default_value_t = 20)]
    pub steps: usize,
    /// Subdivisions of each surface-grid cell (Gmsh: top mesh size = spacing / refine).
    #[arg(long, default_value_t = 1)]
    pub refine: usize,
    /// Bottom / top mesh-size ratio (≥ 1).
    #[arg(long, default_value_t = 8.0)]
    pub grading: f64,
    /// Element order, 1 or 2.
    #[arg(long, default_value_t = 1)]
    pub order: usize,
}

impl CaseArgs {
    /// The case, on the Gmsh mesh.
    pub fn case(&self) -> Result<ContactCase> {
        let surface = match &self.surface_file {
            Some(p) => HeightMap::read_csv(p).with_context(|| format!("reading --surface {}", p.display()))?,
            None => self.surface.height_map()?,
        };
        let space = match self.space {
            SpaceArg::TwoD => Space::TwoD,
            SpaceArg::ThreeD => Space::ThreeD,
            SpaceArg::Auto if surface.is_extruded_in_y() => Space::TwoD,
            SpaceArg::Auto => Space::ThreeD,
        };
        let material = match self.material {
            MaterialArg::Elastic => Material::Elastic { young: self.young, poisson: self.poisson },
            MaterialArg::Bilinear => Material::Bilinear {
                young: self.young,
                poisson: self.poisson,
                yield_strength: self.yield_strength,
                tangent_modulus: self.tangent_modulus,
            },
        };
        let case = ContactCase {
            surface,
            space,
            mesh: MeshSpec { mesher: Mesher::Gmsh, refinement: self.refine, layers: 1, grading: self.grading, order: self.order },
            material,
            delta_max: self.delta_max,
            steps: self.steps,
        };
        case.validate()?;
        Ok(case)
    }
}

#[derive(Args, Debug)]
pub struct DeckCmd {
    /// The program the deck is for.
    #[arg(long, value_enum)]
    pub solver: DeckSolver,
    #[command(flatten)]
    pub case: CaseArgs,
    /// FEniCSx: run under `mpirun -n RANKS` (≥ 2) instead of serially.
    #[arg(long)]
    pub ranks: Option<usize>,
    #[command(flatten)]
    pub out: OutputArgs,
}

pub fn run(a: DeckCmd) -> Result<()> {
    a.out.check()?;
    let case = a.case.case()?;
    let out = a.out.create()?;
    let dir = out.path().to_path_buf();
    let g = Gmsh::default();
    let (run_sh, what, output) = match a.solver {
        DeckSolver::Gmsh => {
            out.write(gmsh::GEO_FILE, gmsh::geo(&case)?.as_bytes())?;
            let inv = g.invocation(&case, gmsh::MeshFormat::Msh41, case.mesh.order);
            let text = format!("#!/bin/sh\n# Gmsh 4.8.4: mesh the rough block.\nset -e\ncd \"$(dirname \"$0\")\"\n{}\n", inv.command_line());
            (text, "Gmsh geometry of the block with the rough top (physical groups bottom 1, top 2, sides 3, block 10).", gmsh::MeshFormat::Msh41.file_name())
        }
        DeckSolver::Fenicsx => deck_parts(FenicsX { ranks: a.ranks, ..FenicsX::default() }.prepare(&case, &dir)?),
        DeckSolver::Freefem => deck_parts(FreeFem::default().prepare(&case, &dir)?),
        DeckSolver::Calculix => deck_parts(CalculiX::default().prepare(&case, &dir)?.0),
    };
    let run_path = out.write("run.sh", run_sh.as_bytes())?;
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&run_path, std::fs::Permissions::from_mode(0o755)).with_context(|| format!("chmod {}", run_path.display()))?;
    let readme = format!(
        "# roughcontact deck ({solver:?})\n\n{what}\n\nCase (SPEC.md §2): block L × L × L (L = {l:e} m; 2D: its section y = 0 in plane strain), \
bottom fixed, top = the height map ({n} × {n} grid), a rigid frictionless flat starting at the highest point and moving down \
by δ in {steps} equal steps to δ_max = {dmax:e} m. Material: {mat:?}.\nP(δ) = total normal reaction (N), positive in compression.\n\n\
Run: `sh run.sh` (needs the program installed; nothing from roughcontact). Output: `{output}`.\n\
Logs: `*.stdout.log`, `*.stderr.log` when run by roughcontact; run.sh prints to the terminal.\n",
        solver = a.solver,
        l = case.surface.length,
        n = case.surface.n,
        steps = case.steps,
        dmax = case.delta_max,
        mat = case.material,
    );
    out.write("README.md", readme.as_bytes())?;
    let v = json!({"solver": format!("{:?}", a.solver).to_lowercase(), "dir": dir.display().to_string(), "run": run_path.display().to_string(), "output": output});
    a.out.emit(&v, &format!("deck for {:?} written to {}; run it with sh {}\n", a.solver, dir.display(), run_path.display()));
    Ok(())
}

fn deck_parts(d: Deck) -> (String, &'static str, &'static str) {
    (d.run_sh(), d.description, d.output)
}
