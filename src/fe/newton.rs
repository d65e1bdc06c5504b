//! The Newton engine of the built-in FE contact solver (any material; the only one for
//! elastic-plastic blocks).
//!
//! Solves f_int(u) = 0 on the free DOFs at one interference δ, with u = 0 on the supports and
//! the rigid-flat conditions of `fe::contact` on the top nodes. Given the mesh, the material
//! and the converged state of the previous increment, it computes the new converged state
//! (displacements, Gauss-point states, reactions, contact set). Method: Newton's method with
//! the consistent tangent (`fe::material`) merged with the primal-dual active-set update of
//! the contact nodes (semi-smooth Newton; Hintermüller, Ito & Kunisch 2002), the constraints
//! imposed on a fixed pattern (`fe::constraints`), a sparse LLᵀ whose symbolic analysis is
//! done once (`fe::sparse`), and, elastic-plastic, CG preconditioned by the last factorisation
//! (`fe::cg`) in place of refactorising while it is cheaper.
//!
//! Safeguards: the first iteration of an increment uses the tangent of the converged state
//! (the trial update at zero increment would give the elastic one); a step that raises the
//! residual is halved (backtracking, to 1/16); four iterations without halving the residual
//! fail the increment (the driver then cuts the load step).
//!
//! Convergence: ‖r_free‖ ≤ 1e-8 ‖r_constrained‖, imposed displacements met and the active set
//! unchanged over the iteration.

use super::assembly::Assembler;
use super::case::Material;
use super::cg::preconditioned_cg;
use super::constraints::{fixed_dofs, impose};
use super::contact::{ContactState, RigidFlat};
use super::material::MaterialState;
use super::ordering::nested_dissection;
use super::sparse::{Cholesky, LowerCsc};
use super::work::StepInfo;
use crate::error::Result;
use crate::mesh::Mesh;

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
/// Smallest fraction of a Newton step that backtracking tries.
const MIN_STEP_FRACTION: f64 = 1.0 / 16.0;

/// The discrete problem and its converged state.
pub struct Newton {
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
    pub contact: ContactState,
    fixed: Vec<bool>,
    vertical: usize,
    u: Vec<f64>,
    states: Vec<MaterialState>,
    pub plastic_points: usize,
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

impl LineSearch {
    /// Backtracking: an equilibrium step (constraints already met at its start) that raised
    /// the free residual to `free` is halved, down to [`MIN_STEP_FRACTION`] (plastic points
    /// that flip between iterations make the full Newton step cycle). True when `u` was moved
    /// back.
    fn halve(&mut self, u: &mut [f64], free: f64, gap_tolerance: f64) -> bool {
        if self.defect > gap_tolerance || free <= self.free || self.fraction <= MIN_STEP_FRACTION {
            return false;
        }
        self.fraction *= 0.5;
        for ((ui, u0), di) in u.iter_mut().zip(&self.start).zip(&self.step) {
            *ui = u0 + self.fraction * di;
        }
        true
    }
}

/// Free residuals of the equilibrium iterations (constraints met, same active set) of one
/// increment: stagnation is no halving over four iterations.
#[derive(Default)]
struct Stagnation(Vec<f64>);

impl Stagnation {
    /// Record the iterate's free residual (`equilibrium`: constraints met and set unchanged;
    /// otherwise the history restarts). True when the increment has stagnated.
    fn stalled(&mut self, equilibrium: bool, free: f64) -> bool {
        if !equilibrium {
            self.0.clear();
            return false;
        }
        self.0.push(free);
        let k = self.0.len();
        k > 4 && free > 0.5 * self.0[k - 5]
    }
}

impl Newton {
    pub fn new(mesh: &Mesh, material: Material, depth: f64, delta_max: f64, reuse_factor: bool) -> Result<Newton> {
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
        Ok(Newton {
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
            contact: ContactState::new(flat, delta_max),
            fixed,
            vertical: mesh.dim - 1,
            u,
            states,
            plastic_points: 0,
        })
    }

    /// Degrees of freedom.
    pub fn dofs(&self) -> usize {
        self.asm.dofs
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
    pub fn increment(
        &mut self,
        delta: f64,
        max_iterations: usize,
        info: &mut StepInfo,
    ) -> std::result::Result<(), f64> {
        let mut u = self.u.clone();
        let mut active = self.contact.active.clone();
        let mut last = f64::NAN;
        let mut search: Option<LineSearch> = None;
        let mut stagnation = Stagnation::default();
        for it in 0..max_iterations {
            // Interrupted (`runctl`): stop; the caller reports the interruption.
            if crate::runctl::interrupted().is_some() {
                return Err(last);
            }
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
            let tol = self.contact.gap_tolerance;
            let equilibrated = balance.free <= RESIDUAL_TOLERANCE * balance.reference && balance.defect <= tol;
            // Active-set update: semi-smooth in the first iterations, then only from an
            // equilibrium of the current set (with plasticity a node at the edge of the contact
            // otherwise flips at every iteration and Newton never settles).
            let changed =
                (it < SEMI_SMOOTH_ITERATIONS || equilibrated) && self.update_active(&mut active, &f, &u, delta, it > 0);
            if changed {
                balance = self.balance(&f, &u, &active, delta);
            } else if equilibrated && it > 0 {
                self.accept(u, active, states, plastic, &f, delta);
                return Ok(());
            }
            let Balance { constrained, target, free, defect, .. } = balance;
            last = free;
            if !changed && search.as_mut().is_some_and(|line| line.halve(&mut u, free, tol)) {
                continue;
            }
            if stagnation.stalled(!changed && defect <= tol, free) {
                return Err(free);
            }
            let Some(step) = self.newton_step(&f, &constrained, &target, info) else { return Err(last) };
            let start = u.clone();
            for (ui, di) in u.iter_mut().zip(&step) {
                *ui += di;
            }
            search = Some(LineSearch { start, step, fraction: 1.0, free, defect });
        }
        Err(last)
    }

    /// Make the iterate (`u`, `active`, Gauss-point `states`, internal force `f`) the
    /// converged state at interference `delta`.
    fn accept(
        &mut self,
        u: Vec<f64>,
        active: Vec<bool>,
        states: Vec<MaterialState>,
        plastic: usize,
        f: &[f64],
        delta: f64,
    ) {
        let ntop = active.len();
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
    }

    /// The Newton step on the free DOFs with the imposed increments `target` on the
    /// `constrained` ones, at internal force `f` (None when the factorisation fails).
    fn newton_step(
        &mut self,
        f: &[f64],
        constrained: &[bool],
        target: &[f64],
        info: &mut StepInfo,
    ) -> Option<Vec<f64>> {
        let mut rhs: Vec<f64> = f.iter().map(|v| -v).collect();
        impose(&self.stiffness, constrained, target, &mut self.system.values, &mut rhs);
        self.linear_solve(rhs, constrained, info)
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
        for (t, a) in active.iter_mut().enumerate() {
            let dof = self.dof(t);
            if *a {
                if release && -f[dof] < -RESIDUAL_TOLERANCE * reaction_scale {
                    *a = false;
                    changed = true;
                }
            } else if u[dof] > self.contact.flat.gap[t] - delta + self.contact.gap_tolerance {
                *a = true;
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
