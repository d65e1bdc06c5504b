//! `roughcontact deck`: a self-contained input deck for an external program (Gmsh, FEniCSx,
//! FreeFEM, CalculiX): mesh or geometry, script, `run.sh` with the exact command line and a
//! README; it runs without roughcontact.

use super::case_args::CaseArgs;
use super::OutputArgs;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::external::{gmsh, CalculiX, Deck, FenicsX, FreeFem, Gmsh};
use roughcontact::fe::case::{MeshSpec, Mesher};
use serde_json::json;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeckSolver {
    /// Only the geometry (block.geo) and the Gmsh command that meshes it.
    Gmsh,
    Fenicsx,
    Freefem,
    Calculix,
}

#[derive(Args, Debug)]
pub struct DeckCmd {
    /// The program the deck is for.
    #[arg(long, value_enum)]
    pub solver: DeckSolver,
    #[command(flatten)]
    pub case: CaseArgs,
    /// Element order, 1 or 2.
    #[arg(long, default_value_t = MeshSpec::default().order)]
    pub order: usize,
    /// FEniCSx: run under `mpirun -n RANKS` (≥ 2) instead of serially.
    #[arg(long)]
    pub ranks: Option<usize>,
    #[command(flatten)]
    pub out: OutputArgs,
}

pub fn run(a: DeckCmd) -> Result<()> {
    a.out.check()?;
    let (case, _) = a.case.case(Mesher::Gmsh, 1, a.order)?;
    let out = a.out.create()?;
    let dir = out.path().to_path_buf();
    let g = Gmsh::default();
    let (run_sh, what, output) = match a.solver {
        DeckSolver::Gmsh => {
            out.write(gmsh::GEO_FILE, gmsh::geo(&case)?.as_bytes())?;
            let inv = g.invocation(&case, gmsh::MeshFormat::Msh41, case.mesh.order);
            let text = format!(
                "#!/bin/sh\n# Gmsh 4.8.4: mesh the rough block.\nset -e\ncd \"$(dirname \"$0\")\"\n{}\n",
                inv.command_line()
            );
            (
                text,
                "Gmsh geometry of the block with the rough top (physical groups bottom 1, top 2, sides 3, block 10).",
                gmsh::MeshFormat::Msh41.file_name(),
            )
        }
        DeckSolver::Fenicsx => deck_parts(FenicsX { ranks: a.ranks, ..FenicsX::default() }.prepare(&case, &dir)?),
        DeckSolver::Freefem => deck_parts(FreeFem::default().prepare(&case, &dir)?),
        DeckSolver::Calculix => deck_parts(CalculiX::default().prepare(&case, &dir)?.0),
    };
    let run_path = out.write("run.sh", run_sh.as_bytes())?;
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&run_path, std::fs::Permissions::from_mode(0o755))
        .with_context(|| format!("chmod {}", run_path.display()))?;
    let readme = format!(
        "# roughcontact deck ({solver:?})\n\n{what}\n\nCase (docs/theory.md §2 static contact): block L × L × L (L = {l:e} m; 2D: its section y = 0 in plane strain), \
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
    a.out.emit(
        &v,
        &format!("deck for {:?} written to {}; run it with sh {}\n", a.solver, dir.display(), run_path.display()),
    );
    Ok(())
}

fn deck_parts(d: Deck) -> (String, &'static str, &'static str) {
    (d.run_sh(), d.description, d.output)
}
