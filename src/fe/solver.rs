//! The load-stepping driver of the built-in FE contact solver.
//!
//! Solves, for each δ_k of the case's schedule (docs/theory.md §2 static contact), the static equilibrium
//! f_int(u) = 0 on the free DOFs with u = 0 on the base ("bottom") and the rigid-flat
//! contact conditions of [`super::contact`] at the "top" nodes, and reports the total reaction
//! P(δ_k) = Σ_i λ_i (per unit depth × L in 2D), the number of nodes in contact and the contact
//! area. Method: Newton's method with the consistent tangent (`fe::material`), merged with
//! the primal-dual active-set update of the contact nodes (semi-smooth Newton), constrained
//! DOFs imposed by editing matrix values on a fixed pattern, a sparse LLᵀ whose symbolic
//! analysis is done once (`fe::sparse`, nested-dissection order from `fe::ordering`).
//!
//! Engines: [`Method::Newton`] (`fe::newton`: Newton with CG preconditioned by the last
//! factorisation, for any material) and, elastic, [`Method::Condensed`] (`fe::condensed`: one
//! factorisation, contact condensed on the top nodes). A load step that does not converge is
//! cut in half (by default up to [`MAX_CUTS`] times), then the solve fails with an error
//! naming the step and the residual. The solver reports its own work ([`StepInfo`], [`Work`]);
//! it does not measure the process (`ForceCurve::peak_memory_bytes` stays None: the caller
//! measures memory).

use super::case::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, Mesher, Space, WorkDir};
use super::condensed::Condensed;
use super::contact::ContactState;
use super::newton::Newton;
use crate::error::{Error, Result};
use crate::mesh::{builder, Mesh};
use std::time::Instant;

pub use super::work::{StepInfo, Work};
/// Default halvings of a load step before the solve fails.
pub const MAX_CUTS: usize = 8;
/// Default Newton (and active-set) iterations per load increment.
pub const MAX_ITERATIONS: usize = 30;
pub use super::newton::RESIDUAL_TOLERANCE;

/// The built-in solver behind [`ContactSolver`]: meshes the case with the built-in mesher and
/// calls [`solve_on_mesh`].
pub struct BuiltinSolver;

impl ContactSolver for BuiltinSolver {
    fn name(&self) -> &str {
        "builtin"
    }
    fn solve(&self, case: &ContactCase, _work: &WorkDir) -> Result<ForceCurve> {
        let case = &*case.on_closed_grid();
        let mesh = case_mesh(case)?;
        solve_on_mesh(&mesh, case, &mut |_| {})
    }
}

/// The built-in mesh of `case` (Hex8 in 3D, Quad4 in 2D).
pub fn case_mesh(case: &ContactCase) -> Result<Mesh> {
    case.validate()?;
    let case = &*case.on_closed_grid();
    if case.mesh.mesher != Mesher::Builtin {
        return Err(Error::param(
            "mesher",
            "gmsh",
            "the built-in solver meshes with the built-in mesher; pass a Gmsh mesh to fe::solver::solve_on_mesh",
        ));
    }
    builder::block_mesh(&case.surface, case.space, &case.mesh)
}

/// Solve `case` on `mesh` (cell kinds Tri3, Tri6, Quad4 in 2D; Tet4, Tet10, Hex8 in 3D).
/// Node sets: "top" (contact candidates), "bottom" (fixed); optional "fixed_x", "fixed_y",
/// "fixed_z" fix one displacement component (rollers, symmetry planes; in 2D "fixed_y" is the
/// vertical). In 2D the forces are scaled by the depth L. `progress` is called after each
/// load step. The mesh's geometry (not `case.surface`) defines the body; `case.surface.length`
/// is the L of the normalisation.
pub fn solve_on_mesh(mesh: &Mesh, case: &ContactCase, progress: &mut dyn FnMut(&ForcePoint)) -> Result<ForceCurve> {
    solve_detailed(mesh, case, progress).map(|(c, _)| c)
}

/// How each load step is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// [`Method::Condensed`] for a linear elastic material, else [`Method::Newton`].
    Auto,
    /// Linear elasticity only: one factorisation of K; the contact problem is condensed on the
    /// top nodes' vertical DOFs, G λ = δ - g on the active set with the compliance
    /// G = (K⁻¹)_zz (one solve per node that ever touches), primal-dual active set.
    Condensed,
    /// Newton with the consistent tangent and the active set updated every iteration.
    Newton,
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    pub method: Method,
    /// Iterations per load increment before the increment is cut.
    pub max_iterations: usize,
    /// Halvings of a load step before the solve fails.
    pub max_cuts: usize,
    /// Newton: let the last factorisation precondition CG on later tangents instead of
    /// refactorising every iteration (same converged answer; see `Model::linear_solve`).
    pub reuse_factor: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { method: Method::Auto, max_iterations: MAX_ITERATIONS, max_cuts: MAX_CUTS, reuse_factor: true }
    }
}

/// As [`solve_on_mesh`], also returning per-step details (default [`Options`]).
pub fn solve_detailed(
    mesh: &Mesh,
    case: &ContactCase,
    progress: &mut dyn FnMut(&ForcePoint),
) -> Result<(ForceCurve, Vec<StepInfo>)> {
    solve_with(mesh, case, &Options::default(), progress)
}

/// As [`solve_detailed`] with chosen [`Options`].
pub fn solve_with(
    mesh: &Mesh,
    case: &ContactCase,
    options: &Options,
    progress: &mut dyn FnMut(&ForcePoint),
) -> Result<(ForceCurve, Vec<StepInfo>)> {
    case.validate()?;
    // The block of an open map is meshed on its closed grid: L and A_0 are that block's.
    let case = &*case.on_closed_grid();
    let start = Instant::now();
    let expected = match case.space {
        Space::TwoD => 2,
        Space::ThreeD => 3,
    };
    if mesh.dim != expected {
        return Err(Error::param("space", format!("{:?}", case.space), &format!("the mesh is {}D", mesh.dim)));
    }
    let length = case.surface.length;
    let depth = if mesh.dim == 2 { length } else { 1.0 };
    let mut engine = Engine::new(mesh, case, options, depth)?;
    let mut points = Vec::with_capacity(case.steps);
    let mut infos = Vec::with_capacity(case.steps);
    let mut done = 0.0;
    for (k, &target) in case.deltas().iter().enumerate() {
        let mut info = StepInfo::new(target);
        let stepped = engine.load_step(done, target, options, &mut info);
        // An interruption stops the iterations (each polls it); it is the error, not theirs.
        crate::runctl::check("the built-in FE contact solve")?;
        stepped.map_err(|(next, residual, unit)| Error::NotConverged {
            method: "Newton (built-in FE contact)".into(),
            detail: format!(
                "load step {} of {} (δ = {:e} m): no convergence after {} step cuts (last increment to δ = {next:e} m), residual {:e} {}",
                k + 1,
                case.steps,
                target,
                options.max_cuts,
                residual,
                unit,
            ),
        })?;
        done = target;
        let (force, nodes, area, max_pressure) = engine.contact().summary(depth);
        info.max_pressure = max_pressure;
        info.plastic_points = engine.plastic_points();
        let p =
            ForcePoint { delta: target, force: force * depth, contact_nodes: Some(nodes), contact_area: Some(area) };
        progress(&p);
        points.push(p);
        infos.push(info);
    }
    let curve = ForceCurve {
        solver: "builtin".into(),
        points,
        length,
        nominal_area: length * length,
        e_star: case.material.e_star(),
        dofs: engine.dofs(),
        seconds: start.elapsed().as_secs_f64(),
        peak_memory_bytes: None,
    };
    Ok((curve, infos))
}

/// The engine that solves one increment.
enum Engine {
    Newton(Box<Newton>),
    Condensed(Box<Condensed>),
}

impl Engine {
    /// The engine of `options.method` for `case` (the condensed one needs an elastic material).
    fn new(mesh: &Mesh, case: &ContactCase, options: &Options, depth: f64) -> Result<Engine> {
        let elastic = matches!(case.material, Material::Elastic { .. });
        let condensed = match options.method {
            Method::Auto => elastic,
            Method::Condensed if !elastic => {
                return Err(Error::param(
                    "method",
                    "condensed",
                    "the condensed contact solve needs a linear elastic material",
                ))
            }
            Method::Condensed => true,
            Method::Newton => false,
        };
        Ok(if condensed {
            Engine::Condensed(Box::new(Condensed::new(mesh, &case.material, depth, case.delta_max)?))
        } else {
            Engine::Newton(Box::new(Newton::new(mesh, case.material, depth, case.delta_max, options.reuse_factor)?))
        })
    }

    /// Advance the converged state from interference `done` to `target`, halving the increment
    /// on failure up to `options.max_cuts` times; on failure (δ of the last increment tried,
    /// residual, its unit).
    fn load_step(
        &mut self,
        mut done: f64,
        target: f64,
        options: &Options,
        info: &mut StepInfo,
    ) -> std::result::Result<(), (f64, f64, &'static str)> {
        let mut increment = target - done;
        let mut cuts = 0;
        while done < target {
            let next = if target - done <= increment * (1.0 + 1e-12) { target } else { done + increment };
            if crate::runctl::interrupted().is_some() {
                return Err((next, f64::NAN, "(interrupted)"));
            }
            match self.increment(next, options.max_iterations, info) {
                Ok(()) => {
                    done = next;
                    info.increments += 1;
                }
                Err((residual, unit)) => {
                    cuts += 1;
                    if cuts > options.max_cuts {
                        return Err((next, residual, unit));
                    }
                    increment *= 0.5;
                }
            }
        }
        Ok(())
    }

    fn increment(
        &mut self,
        delta: f64,
        max_iterations: usize,
        info: &mut StepInfo,
    ) -> std::result::Result<(), (f64, &'static str)> {
        match self {
            Engine::Newton(m) => {
                m.increment(delta, max_iterations, info).map_err(|r| (r, "N (norm of the free residual)"))
            }
            Engine::Condensed(c) => {
                c.increment(delta, max_iterations, info).map_err(|r| (r, "m (largest penetration)"))
            }
        }
    }
    fn contact(&self) -> &ContactState {
        match self {
            Engine::Newton(m) => &m.contact,
            Engine::Condensed(c) => &c.contact,
        }
    }
    fn plastic_points(&self) -> usize {
        match self {
            Engine::Newton(m) => m.plastic_points,
            Engine::Condensed(_) => 0,
        }
    }
    fn dofs(&self) -> usize {
        match self {
            Engine::Newton(m) => m.dofs(),
            Engine::Condensed(c) => c.dofs,
        }
    }
}
