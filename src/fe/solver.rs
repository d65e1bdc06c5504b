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
//! Cost control, elastic-plastic: the tangent is K_e plus corrections at the yielding Gauss
//! points (`fe::assembly`); a Newton step is solved by conjugate gradients preconditioned with
//! the last factorisation (the plastic zone and the contact set change little from one
//! iteration to the next), and the tangent is refactorised only when CG would cost more than a
//! factorisation (measured times). The first iteration of a load step uses the tangent of the
//! converged state (the trial update at zero increment would give the elastic one). A step that
//! raises the residual is halved (backtracking, to 1/16); four iterations without halving the
//! residual cut the load step. Elastic: [`Method::Condensed`] (one factorisation, contact
//! condensed on the top nodes). A load step that does not converge is cut in half (by default
//! up to [`MAX_CUTS`] times), then the solve fails with an error naming the step and the
//! residual.
//!
//! Convergence: ‖r_free‖ ≤ 1e-8 max(‖r_constrained‖, ...), imposed displacements met and the
//! active set unchanged over the iteration.

use super::assembly::Assembler;
use super::case::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, Mesher, Space, WorkDir};
use super::contact::RigidFlat;
use super::material::MaterialState;
use super::ordering::nested_dissection;
use super::sparse::{Cholesky, LowerCsc};
use crate::error::{Error, Result};
use crate::mesh::{builder, Mesh};
use std::time::Instant;

/// Default halvings of a load step before the solve fails.
pub const MAX_CUTS: usize = 8;
/// Default Newton (and active-set) iterations per load increment.
pub const MAX_ITERATIONS: usize = 30;
/// Relative tolerance on the free residual.
pub const RESIDUAL_TOLERANCE: f64 = 1e-8;
/// Relative residual at which a preconditioned CG Newton step is accepted (an inexact Newton
/// step; the Newton iteration itself still converges to [`RESIDUAL_TOLERANCE`]). Measured on
/// the thesis case, 1e-3 needs fewer CG iterations than 1e-5 or 1e-7 for the same Newton
/// iterations.
const CG_TOLERANCE: f64 = 1e-3;
/// Newton iterations per increment during which the contact set may change at every
/// iteration; later it changes only from an equilibrium of the current set.
const SEMI_SMOOTH_ITERATIONS: usize = 3;
/// CG iterations allowed in place of one factorisation: measured t_factor / t_solve is 8-14 on
/// the thesis case (97.5k DOFs) and on a 20 × 20 grid (15.6k DOFs).
const CG_ITERATIONS: usize = 10;

/// The built-in solver behind [`ContactSolver`]: meshes the case with the built-in mesher and
/// calls [`solve_on_mesh`].
pub struct BuiltinSolver;

impl ContactSolver for BuiltinSolver {
    fn name(&self) -> &str {
        "builtin"
    }
    fn solve(&self, case: &ContactCase, _work: &WorkDir) -> Result<ForceCurve> {
        let mesh = case_mesh(case)?;
        solve_on_mesh(&mesh, case, &mut |_| {})
    }
}

/// The built-in mesh of `case` (Hex8 in 3D, Quad4 in 2D).
pub fn case_mesh(case: &ContactCase) -> Result<Mesh> {
    case.validate()?;
    if case.mesh.mesher != Mesher::Builtin {
        return Err(Error::param(
            "mesher",
            "gmsh",
            "the built-in solver meshes with the built-in mesher; pass a Gmsh mesh to fe::solver::solve_on_mesh",
        ));
    }
    builder::block_mesh(&case.surface, case.space, &case.mesh)
}

/// Per-step details beyond the [`ForcePoint`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    pub delta: f64,
    /// Newton iterations summed over the (possibly cut) increments of the step.
    pub iterations: usize,
    /// Increments the step took (1 = no cutting).
    pub increments: usize,
    /// Numeric factorisations done in the step.
    pub factorizations: usize,
    /// Preconditioned CG iterations (one triangular solve each) in place of factorisations.
    pub cg_iterations: usize,
    /// Gauss points yielding at the end of the step.
    pub plastic_points: usize,
    /// Peak contact pressure estimate max_i λ_i / A_i (Pa).
    pub max_pressure: f64,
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
    let method = options.method;
    case.validate()?;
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
    let condensed = match method {
        Method::Auto => matches!(case.material, Material::Elastic { .. }),
        Method::Condensed => {
            if !matches!(case.material, Material::Elastic { .. }) {
                return Err(Error::param(
                    "method",
                    "condensed",
                    "the condensed contact solve needs a linear elastic material",
                ));
            }
            true
        }
        Method::Newton => false,
    };
    let mut model = if condensed {
        Engine::Condensed(Condensed::new(mesh, &case.material, depth, case.delta_max)?)
    } else {
        Engine::Newton(Box::new(Model::new(mesh, case.material, depth, case.delta_max, options.reuse_factor)?))
    };
    let mut points = Vec::with_capacity(case.steps);
    let mut infos = Vec::with_capacity(case.steps);
    let mut done = 0.0;
    for (k, &target) in case.deltas().iter().enumerate() {
        let mut info = StepInfo {
            delta: target,
            iterations: 0,
            increments: 0,
            factorizations: 0,
            cg_iterations: 0,
            plastic_points: 0,
            max_pressure: 0.0,
        };
        let mut increment = target - done;
        let mut cuts = 0;
        while done < target {
            let next = if target - done <= increment * (1.0 + 1e-12) { target } else { done + increment };
            match model.increment(next, options.max_iterations, &mut info) {
                Ok(()) => {
                    done = next;
                    info.increments += 1;
                }
                Err(residual) => {
                    cuts += 1;
                    if cuts > options.max_cuts {
                        return Err(Error::NotConverged {
                            method: "Newton (built-in FE contact)".into(),
                            detail: format!(
                                "load step {} of {} (δ = {:e} m): no convergence after {} step cuts (last increment to δ = {next:e} m), residual {:e} {}",
                                k + 1,
                                case.steps,
                                target,
                                options.max_cuts,
                                residual.0,
                                residual.1,
                            ),
                        });
                    }
                    increment *= 0.5;
                }
            }
        }
        let (force, nodes, area, max_pressure) = model.contact().summary(depth);
        info.max_pressure = max_pressure;
        info.plastic_points = model.plastic_points();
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
        dofs: model.dofs(),
        seconds: start.elapsed().as_secs_f64(),
        peak_memory_bytes: crate::bench::peak_rss_bytes(),
    };
    Ok((curve, infos))
}

/// The discrete problem and its converged state.
struct Model {
    material: Material,
    elastic: bool,
    asm: Assembler,
    /// The assembled tangent (the constant stiffness when elastic).
    stiffness: LowerCsc,
    /// The tangent with constraints imposed, as factorised.
    system: LowerCsc,
    chol: Cholesky,
    /// Constrained-DOF mask of the current factorisation (elastic reuse).
    factored: Option<Vec<bool>>,
    reuse_factor: bool,
    /// CG iterations of the last preconditioned solve.
    cg_last: usize,
    /// The tangent at the last converged state (elastic-plastic only).
    converged_tangent: Option<Vec<f64>>,
    contact: Contact,
    fixed: Vec<bool>,
    vertical: usize,
    u: Vec<f64>,
    states: Vec<MaterialState>,
    plastic_points: usize,
}

impl Model {
    fn new(mesh: &Mesh, material: Material, depth: f64, delta_max: f64, reuse_factor: bool) -> Result<Model> {
        let mut asm = Assembler::new(mesh)?;
        let flat = RigidFlat::new(mesh, depth)?;
        let fixed = fixed_dofs(mesh);
        let u = vec![0.0; asm.dofs];
        let states = vec![MaterialState::default(); asm.points()];
        let elastic = matches!(material, Material::Elastic { .. });
        if elastic {
            asm.assemble(&material, &u, &states, true);
        }
        let chol = Cholesky::analyse_best(&asm.matrix, &nested_dissection(mesh))?;
        let stiffness = asm.matrix.clone();
        let system = asm.matrix.clone();
        Ok(Model {
            material,
            elastic,
            asm,
            stiffness,
            system,
            chol,
            factored: None,
            reuse_factor,
            cg_last: 0,
            converged_tangent: None,
            contact: Contact::new(flat, delta_max),
            fixed,
            vertical: mesh.dim - 1,
            u,
            states,
            plastic_points: 0,
        })
    }

    fn dof(&self, t: usize) -> usize {
        self.contact.flat.nodes[t] * self.asm.dim + self.vertical
    }

    /// Internal force, trial states and yielding points at `u`; refreshes `stiffness` when plastic.
    fn residual(&mut self, u: &[f64]) -> (Vec<f64>, Vec<MaterialState>, usize) {
        if self.elastic {
            (self.stiffness.sym_matvec(u), self.states.clone(), 0)
        } else {
            let a = self.asm.assemble(&self.material, u, &self.states, true);
            self.stiffness.values.copy_from_slice(&self.asm.matrix.values);
            (a.internal, a.states, a.plastic_points)
        }
    }

    /// Newton to equilibrium at interference `delta` from the converged state; on failure the
    /// converged state is untouched and the last free-residual norm is returned.
    fn increment(&mut self, delta: f64, max_iterations: usize, info: &mut StepInfo) -> std::result::Result<(), f64> {
        let mut u = self.u.clone();
        let mut active = self.contact.active.clone();
        let ntop = self.contact.flat.nodes.len();
        let mut last = f64::NAN;
        let mut search: Option<LineSearch> = None;
        let mut history: Vec<f64> = Vec::new();
        for it in 0..max_iterations {
            let (f, states, plastic) = self.residual(&u);
            if it == 0 {
                // At the converged state the trial update sees no strain increment and returns
                // the elastic tangent at yielding points; the tangent of the converged state
                // (its last iteration) predicts the new increment far better.
                if let Some(tangent) = &self.converged_tangent {
                    self.stiffness.values.copy_from_slice(tangent);
                }
            }
            info.iterations += 1;
            let mut balance = self.balance(&f, &u, &active, delta);
            if !balance.free.is_finite() {
                return Err(balance.free);
            }
            let equilibrated =
                balance.free <= RESIDUAL_TOLERANCE * balance.reference && balance.defect <= self.contact.gap_tolerance;
            // Active-set update: semi-smooth in the first iterations, then only from an
            // equilibrium of the current set (with plasticity a node at the edge of the contact
            // otherwise flips at every iteration and Newton never settles).
            let changed =
                (it < SEMI_SMOOTH_ITERATIONS || equilibrated) && self.update_active(&mut active, &f, &u, delta, it > 0);
            if changed {
                balance = self.balance(&f, &u, &active, delta);
            } else if equilibrated && it > 0 {
                self.u = u;
                self.states = states;
                self.plastic_points = plastic;
                if !self.elastic {
                    self.converged_tangent = Some(self.stiffness.values.clone());
                }
                self.contact.reaction = (0..ntop).map(|t| if active[t] { -f[self.dof(t)] } else { 0.0 }).collect();
                self.contact.active = active;
                let dofs: Vec<usize> = (0..ntop).map(|t| self.dof(t)).collect();
                let u = &self.u;
                self.contact.mark_touching(delta, |t| u[dofs[t]]);
                return Ok(());
            }
            let Balance { constrained, target, free, defect, .. } = balance;
            last = free;
            // Backtracking: an equilibrium step (constraints already met, same active set) that
            // raised the free residual is halved, down to 1/16 (plastic points that flip
            // between iterations make the full Newton step cycle).
            if let Some(line) = &mut search {
                if !changed
                    && line.defect <= self.contact.gap_tolerance
                    && free > line.free
                    && line.fraction > 1.0 / 16.0
                {
                    line.fraction *= 0.5;
                    for ((ui, u0), di) in u.iter_mut().zip(&line.start).zip(&line.step) {
                        *ui = u0 + line.fraction * di;
                    }
                    continue;
                }
            }
            // Stagnation: no halving of the free residual over four iterations: cut the step.
            if !changed && defect <= self.contact.gap_tolerance {
                history.push(free);
                let k = history.len();
                if k > 4 && free > 0.5 * history[k - 5] {
                    return Err(free);
                }
            } else {
                history.clear();
            }
            // Newton step on the free DOFs with the imposed increments `target` on the others.
            let mut rhs: Vec<f64> = f.iter().map(|v| -v).collect();
            let k = &self.stiffness;
            for j in 0..k.n {
                for p in k.col_ptr[j]..k.col_ptr[j + 1] {
                    let i = k.row_idx[p];
                    let (ci, cj) = (constrained[i], constrained[j]);
                    let v = k.values[p];
                    self.system.values[p] = if i == j || !(ci || cj) { v } else { 0.0 };
                    if i != j {
                        if cj && !ci {
                            rhs[i] -= v * target[j];
                        } else if ci && !cj {
                            rhs[j] -= v * target[i];
                        }
                    }
                }
            }
            for i in 0..k.n {
                if constrained[i] {
                    rhs[i] = self.system.values[self.system.col_ptr[i]] * target[i];
                }
            }
            let Some(step) = self.linear_solve(rhs, &constrained, info) else { return Err(last) };
            let start = u.clone();
            for (ui, di) in u.iter_mut().zip(&step) {
                *ui += di;
            }
            search = Some(LineSearch { start, step, fraction: 1.0, free, defect });
        }
        Err(last)
    }

    /// Constrained DOFs, imposed increments and residual norms at `u` for the active set
    /// `active`.
    fn balance(&self, f: &[f64], u: &[f64], active: &[bool], delta: f64) -> Balance {
        let mut constrained = self.fixed.clone();
        let mut target = vec![0.0; self.asm.dofs];
        for (t, _) in active.iter().enumerate().filter(|(_, a)| **a) {
            let dof = self.dof(t);
            constrained[dof] = true;
            target[dof] = self.contact.flat.gap[t] - delta - u[dof];
        }
        let (mut free2, mut reaction2) = (0.0, 0.0);
        for (i, fi) in f.iter().enumerate() {
            if constrained[i] {
                reaction2 += fi * fi
            } else {
                free2 += fi * fi
            }
        }
        let defect = target.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        Balance { constrained, target, free: free2.sqrt(), reference: reaction2.sqrt(), defect }
    }

    /// Primal-dual active-set update: release active nodes with a tensile reaction (when
    /// `release`), activate inactive nodes that penetrate. True when the set changed.
    fn update_active(&self, active: &mut [bool], f: &[f64], u: &[f64], delta: f64, release: bool) -> bool {
        let ntop = active.len();
        let reaction_scale = (0..ntop).filter(|&t| active[t]).map(|t| f[self.dof(t)].abs()).fold(0.0, f64::max);
        let mut changed = false;
        for t in 0..ntop {
            let dof = self.dof(t);
            if active[t] {
                if release && -f[dof] < -RESIDUAL_TOLERANCE * reaction_scale {
                    active[t] = false;
                    changed = true;
                }
            } else if u[dof] > self.contact.flat.gap[t] - delta + self.contact.gap_tolerance {
                active[t] = true;
                changed = true;
            }
        }
        changed
    }

    /// Solve `system · x = rhs`. An exact factorisation (elastic, same constraints) is used
    /// directly; otherwise the last factorisation preconditions conjugate gradients on the
    /// current tangent (the tangent changes little between Newton iterations and load steps:
    /// the yielding cells and a few contact nodes). CG gets [`CG_ITERATIONS`], about what one
    /// factorisation costs; the tangent is refactorised when there is no factor yet, when CG
    /// does not converge in that budget, or when the previous CG solve used more than half of
    /// it. The budget is a constant, not a measured time, so that a run is reproducible. None
    /// when the factorisation fails.
    fn linear_solve(&mut self, rhs: Vec<f64>, constrained: &[bool], info: &mut StepInfo) -> Option<Vec<f64>> {
        let exact = self.elastic && self.factored.as_deref() == Some(constrained);
        if exact {
            let mut x = rhs;
            self.chol.solve(&mut x);
            return Some(x);
        }
        if self.reuse_factor && self.factored.is_some() && 2 * self.cg_last <= CG_ITERATIONS {
            match preconditioned_cg(&self.system, &self.chol, &rhs, CG_TOLERANCE, CG_ITERATIONS) {
                Some((x, iterations)) => {
                    self.cg_last = iterations;
                    info.cg_iterations += iterations;
                    return Some(x);
                }
                None => info.cg_iterations += CG_ITERATIONS,
            }
        }
        if self.chol.factorize(&self.system).is_err() {
            self.factored = None;
            return None;
        }
        info.factorizations += 1;
        self.factored = Some(constrained.to_vec());
        self.cg_last = 0;
        let mut x = rhs;
        self.chol.solve(&mut x);
        Some(x)
    }
}

/// Constraints and residual norms at one Newton iterate.
struct Balance {
    constrained: Vec<bool>,
    /// Imposed increments of the constrained DOFs.
    target: Vec<f64>,
    /// ‖f‖ over the free DOFs and over the constrained ones (the reactions).
    free: f64,
    reference: f64,
    /// Largest imposed increment still to make.
    defect: f64,
}

/// The last Newton step, for backtracking.
struct LineSearch {
    start: Vec<f64>,
    step: Vec<f64>,
    /// Fraction of `step` taken.
    fraction: f64,
    /// Free residual and constraint defect at `start`.
    free: f64,
    defect: f64,
}

/// Conjugate gradients on the SPD `a` preconditioned by the factorisation `m` of a nearby
/// matrix, from x₀ = M⁻¹ b: Some((x, iterations)) once ‖b - A x‖ ≤ `tolerance` ‖b‖ within
/// `max_iterations`, else None.
fn preconditioned_cg(
    a: &LowerCsc,
    m: &Cholesky,
    b: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Option<(Vec<f64>, usize)> {
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let goal = tolerance * dot(b, b).sqrt();
    let mut x = b.to_vec();
    m.solve(&mut x);
    let ax = a.sym_matvec(&x);
    let mut r: Vec<f64> = b.iter().zip(&ax).map(|(p, q)| p - q).collect();
    if dot(&r, &r).sqrt() <= goal {
        return Some((x, 0));
    }
    let mut z = r.clone();
    m.solve(&mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    for k in 1..=max_iterations {
        let q = a.sym_matvec(&p);
        let pq = dot(&p, &q);
        if !(pq > 0.0) {
            return None;
        }
        let alpha = rz / pq;
        for i in 0..x.len() {
            x[i] += alpha * p[i];
            r[i] -= alpha * q[i];
        }
        if dot(&r, &r).sqrt() <= goal {
            return Some((x, k));
        }
        z.copy_from_slice(&r);
        m.solve(&mut z);
        let rz_next = dot(&r, &z);
        let beta = rz_next / rz;
        rz = rz_next;
        for i in 0..p.len() {
            p[i] = z[i] + beta * p[i];
        }
    }
    None
}

/// Constrained DOFs: every component on "bottom", one component on "fixed_x/y/z".
fn fixed_dofs(mesh: &Mesh) -> Vec<bool> {
    let dim = mesh.dim;
    let mut fixed = vec![false; mesh.nodes.len() * dim];
    for &n in mesh.node_set("bottom") {
        for d in 0..dim {
            fixed[n * dim + d] = true;
        }
    }
    for (d, name) in ["fixed_x", "fixed_y", "fixed_z"].iter().enumerate().take(dim) {
        for &n in mesh.node_set(name) {
            fixed[n * dim + d] = true;
        }
    }
    fixed
}

/// The contact state at the top nodes.
struct Contact {
    flat: RigidFlat,
    active: Vec<bool>,
    /// Nodes on the flat (active, or inactive with a zero reaction but no gap, as the corner
    /// nodes of quadratic faces under a smooth pressure): these count as in contact.
    touching: Vec<bool>,
    /// Reactions λ_i (N; per unit depth in 2D) at the converged state.
    reaction: Vec<f64>,
    /// Penetration tolerance (m).
    gap_tolerance: f64,
}

impl Contact {
    fn new(flat: RigidFlat, delta_max: f64) -> Contact {
        let n = flat.nodes.len();
        Contact {
            flat,
            active: vec![false; n],
            touching: vec![false; n],
            reaction: vec![0.0; n],
            gap_tolerance: 1e-9 * delta_max,
        }
    }

    /// Mark the touching nodes given the vertical displacements `u_top` of the top nodes.
    fn mark_touching(&mut self, delta: f64, u_top: impl Fn(usize) -> f64) {
        for t in 0..self.flat.nodes.len() {
            self.touching[t] = self.active[t] || u_top(t) >= self.flat.gap[t] - delta - self.gap_tolerance;
        }
    }

    /// (Σ λ_i, nodes in contact, contact area, max λ_i / A_i) at the converged state (λ per unit
    /// depth in 2D, where A_i includes the depth).
    fn summary(&self, depth: f64) -> (f64, usize, f64, f64) {
        let mut force = 0.0;
        let mut nodes = 0;
        let mut area = 0.0;
        let mut pmax: f64 = 0.0;
        for t in 0..self.flat.nodes.len() {
            force += self.reaction[t];
            if self.touching[t] {
                nodes += 1;
                area += self.flat.area[t];
                if self.flat.area[t] > 0.0 {
                    pmax = pmax.max(self.reaction[t] * depth / self.flat.area[t]);
                }
            }
        }
        (force, nodes, area, pmax)
    }
}

enum Engine {
    Newton(Box<Model>),
    Condensed(Condensed),
}

impl Engine {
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
    fn contact(&self) -> &Contact {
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
            Engine::Newton(m) => m.asm.dofs,
            Engine::Condensed(c) => c.dofs,
        }
    }
}

/// Linear elastic block condensed on the top nodes' vertical DOFs (see [`Method::Condensed`]).
struct Condensed {
    contact: Contact,
    chol: Cholesky,
    dofs: usize,
    /// The vertical DOF of each top node.
    top_dof: Vec<usize>,
    /// Column t of the compliance G: vertical displacement of every top node under a unit
    /// upward force at top node t.
    columns: Vec<Option<Vec<f64>>>,
}

impl Condensed {
    fn new(mesh: &Mesh, material: &Material, depth: f64, delta_max: f64) -> Result<Condensed> {
        let mut asm = Assembler::new(mesh)?;
        let states = vec![MaterialState::default(); asm.points()];
        let dofs = asm.dofs;
        asm.assemble(material, &vec![0.0; dofs], &states, true);
        let fixed = fixed_dofs(mesh);
        let mut k = asm.matrix;
        for j in 0..k.n {
            for p in k.col_ptr[j]..k.col_ptr[j + 1] {
                let i = k.row_idx[p];
                if i != j && (fixed[i] || fixed[j]) {
                    k.values[p] = 0.0;
                }
            }
        }
        let mut chol = Cholesky::analyse_best(&k, &nested_dissection(mesh))?;
        chol.factorize(&k)?;
        let flat = RigidFlat::new(mesh, depth)?;
        let top_dof = flat.nodes.iter().map(|&n| n * mesh.dim + mesh.dim - 1).collect();
        let ntop = flat.nodes.len();
        Ok(Condensed { contact: Contact::new(flat, delta_max), chol, dofs, top_dof, columns: vec![None; ntop] })
    }

    /// Compute the compliance columns of `ts` that are missing (one batched solve).
    fn ensure_columns(&mut self, ts: &[usize]) {
        let missing: Vec<usize> = ts.iter().cloned().filter(|&t| self.columns[t].is_none()).collect();
        if missing.is_empty() {
            return;
        }
        let n = self.dofs;
        let mut rhs = vec![0.0; n * missing.len()];
        for (c, &t) in missing.iter().enumerate() {
            rhs[c * n + self.top_dof[t]] = 1.0;
        }
        self.chol.solve_many(&mut rhs, n, missing.len());
        for (c, &t) in missing.iter().enumerate() {
            self.columns[t] = Some(self.top_dof.iter().map(|&d| rhs[c * n + d]).collect());
        }
    }

    /// Vertical displacements of all top nodes under reactions λ on `set`: u = -G λ.
    fn displacements(&self, set: &[usize], lambda: &[f64]) -> Vec<f64> {
        let mut u = vec![0.0; self.top_dof.len()];
        for (&t, &l) in set.iter().zip(lambda) {
            let col = self.columns[t].as_ref().expect("compliance column");
            for (ui, g) in u.iter_mut().zip(col) {
                *ui -= g * l;
            }
        }
        u
    }

    fn increment(&mut self, delta: f64, max_iterations: usize, info: &mut StepInfo) -> std::result::Result<(), f64> {
        let ntop = self.top_dof.len();
        let mut active = self.contact.active.clone();
        let prev: Vec<usize> = (0..ntop).filter(|&t| active[t]).collect();
        let prev_l: Vec<f64> = prev.iter().map(|&t| self.contact.reaction[t]).collect();
        let mut u = self.displacements(&prev, &prev_l);
        for t in 0..ntop {
            if u[t] > self.contact.flat.gap[t] - delta + self.contact.gap_tolerance {
                active[t] = true;
            }
        }
        let mut worst = f64::NAN;
        for _ in 0..max_iterations {
            info.iterations += 1;
            let set: Vec<usize> = (0..ntop).filter(|&t| active[t]).collect();
            self.ensure_columns(&set);
            let m = set.len();
            let g = nalgebra::DMatrix::from_fn(m, m, |i, j| {
                let (a, b) = (set[i], set[j]);
                0.5 * (self.columns[b].as_ref().unwrap()[a] + self.columns[a].as_ref().unwrap()[b])
            });
            let b = nalgebra::DVector::from_iterator(m, set.iter().map(|&t| delta - self.contact.flat.gap[t]));
            let Some(ch) = g.cholesky() else { return Err(worst) };
            let lambda = ch.solve(&b);
            u = self.displacements(&set, lambda.as_slice());
            let mut changed = false;
            let mut next = vec![false; ntop];
            for (k, &t) in set.iter().enumerate() {
                next[t] = lambda[k] > 0.0;
                changed |= !next[t];
            }
            worst = 0.0;
            for t in 0..ntop {
                let over = u[t] - (self.contact.flat.gap[t] - delta);
                if !active[t] && over > self.contact.gap_tolerance {
                    next[t] = true;
                    changed = true;
                    worst = f64::max(worst, over);
                }
            }
            if !changed {
                self.contact.reaction = vec![0.0; ntop];
                for (k, &t) in set.iter().enumerate() {
                    self.contact.reaction[t] = lambda[k];
                }
                self.contact.active = active;
                self.contact.mark_touching(delta, |t| u[t]);
                return Ok(());
            }
            active = next;
        }
        Err(worst)
    }
}
