//! The discrete half-space contact problem and its load-stepping drivers.
//!
//! A [`Problem`] holds the compliance of the grid and the separation at first touch
//! s_i = z_max - z_i. Displacement control steps the approach δ of the rigid flat from first
//! touch (the thesis protocol); load control steps the total force W and finds δ. Each step
//! reuses the plans and buffers and starts from the previous step's pressures, in
//! displacement control extrapolated along the branch from the two steps before
//! ([`super::secant`]).
//! On a periodic surface the mean deflection is the rigid approach, so δ can reach at most the
//! mean separation z_max - z_mean (full contact, where the load becomes indeterminate); a δ at
//! or beyond it is refused.

use super::cg::{solve_with, CgSettings, CgState, Control, Method};
use super::fft::convolver_bytes;
use super::influence::{free, padded};
use super::kernel::periodic;
use super::precondition::preconditioner_bytes;
use super::secant::Secant;
use super::{Boundary, Influence, MEMORY_LIMIT};
use crate::error::{require, Error, Result};

/// The discrete problem on a rows × cols grid of cells.
pub struct Problem {
    pub influence: Influence,
    /// Separation at first touch s = z_max - z per cell (m), row-major.
    pub separation: Vec<f64>,
    pub rows: usize,
    pub cols: usize,
    pub boundary: Boundary,
}

/// One converged load step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BemStep {
    /// Approach of the flat from first touch (m).
    pub delta: f64,
    /// Total force A_cell Σ p (N; per unit depth for a profile).
    pub force: f64,
    pub contact_points: usize,
    pub plastic_points: usize,
    /// Cells in contact × cell area (m²; m per unit depth for a profile).
    pub contact_area: f64,
    /// Contact points over all points, A_c / A_0.
    pub contact_fraction: f64,
    pub iterations: usize,
    pub residual: f64,
}

/// Bytes a problem on rows × cols cells needs (compliance, FFT buffers, CG fields).
pub fn estimate_bytes(rows: usize, cols: usize, boundary: Boundary) -> u64 {
    let n = (rows * cols) as u64;
    let fft = match boundary {
        Boundary::Periodic => convolver_bytes(rows, cols),
        // The kernel array is built once on the padded grid before its transform.
        // The preconditioner is on the padded grid too (in place of the patch's, counted by
        // `CgState::bytes`).
        Boundary::Free => {
            2 * convolver_bytes(padded(rows), padded(cols)) + 8 * (padded(rows) * padded(cols)) as u64
                - preconditioner_bytes(rows * cols)
        }
    };
    // The state, its branch predictor and the separation.
    fft + CgState::bytes(rows * cols) + Secant::bytes(rows * cols) + 8 * n
}

impl Problem {
    /// The problem for cell heights z (rows × cols, row-major) of spacing (h_r, h_c). A single
    /// row is a plane-strain profile; `datum` is its deflection datum for a free boundary.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        z: &[f64],
        rows: usize,
        cols: usize,
        spacing: (f64, f64),
        boundary: Boundary,
        e_star: f64,
        datum: f64,
    ) -> Result<Problem> {
        require(e_star.is_finite() && e_star > 0.0, "young", e_star, "E* = E/(1-ν²) must be > 0 (Pa)")?;
        require(rows >= 1 && cols >= 2, "grid", format!("{rows} x {cols}"), "need at least 2 cells")?;
        let need = estimate_bytes(rows, cols, boundary);
        if need > MEMORY_LIMIT {
            return Err(Error::param(
                "grid",
                format!("{rows} x {cols}"),
                &format!(
                    "needs about {:.1} GiB, more than the {} GiB limit",
                    need as f64 / (1u64 << 30) as f64,
                    MEMORY_LIMIT >> 30
                ),
            ));
        }
        require(z.len() == rows * cols, "grid", z.len(), &format!("expected {rows} x {cols} heights"))?;
        require(z.iter().all(|v| v.is_finite()), "heights", "NaN", "heights must be finite")?;
        let influence = match boundary {
            Boundary::Periodic => periodic(rows, cols, spacing.0, spacing.1, e_star)?,
            Boundary::Free => free(rows, cols, spacing.0, spacing.1, e_star, datum)?,
        };
        let top = z.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let separation = z.iter().map(|v| top - v).collect();
        Ok(Problem { influence, separation, rows, cols, boundary })
    }

    pub fn cells(&self) -> usize {
        self.rows * self.cols
    }

    /// Mean separation z_max - z_mean: on a periodic surface, the approach of full contact.
    pub fn full_contact_approach(&self) -> f64 {
        self.separation.iter().sum::<f64>() / self.cells() as f64
    }

    /// Solve one state from the warm start in `state`.
    pub fn step(&mut self, control: Control, set: &CgSettings, state: &mut CgState) -> Result<BemStep> {
        self.step_with(Method::default(), control, set, state)
    }

    /// [`Problem::step`] by the given CG variant.
    pub fn step_with(
        &mut self,
        method: Method,
        control: Control,
        set: &CgSettings,
        state: &mut CgState,
    ) -> Result<BemStep> {
        self.check(control, set)?;
        let r = solve_with(method, &mut self.influence, &self.separation, control, set, state)?;
        Ok(BemStep {
            delta: r.approach,
            force: r.force,
            contact_points: r.contact_points,
            plastic_points: r.plastic_points,
            contact_area: r.contact_points as f64 * self.influence.cell_area,
            contact_fraction: r.contact_points as f64 / self.cells() as f64,
            iterations: r.iterations,
            residual: r.residual,
        })
    }

    /// Step through `controls`, each from the previous solution. Returns the steps and the
    /// final state (pressures, deflections, gaps).
    pub fn run(&mut self, controls: &[Control], set: &CgSettings) -> Result<(Vec<BemStep>, CgState)> {
        self.run_with(Method::default(), controls, set)
    }

    /// [`Problem::run`] by the given CG variant.
    pub fn run_with(
        &mut self,
        method: Method,
        controls: &[Control],
        set: &CgSettings,
    ) -> Result<(Vec<BemStep>, CgState)> {
        self.run_each(method, controls, set, &mut |_, _| Ok(()))
    }

    /// [`Problem::run_with`], handing each converged step and its state (pressures,
    /// deflections, gaps) to `on_step` before the next one starts: a caller that keeps every
    /// step's fields copies them there; an error from `on_step` stops the run.
    pub fn run_each(
        &mut self,
        method: Method,
        controls: &[Control],
        set: &CgSettings,
        on_step: &mut dyn FnMut(&BemStep, &CgState) -> Result<()>,
    ) -> Result<(Vec<BemStep>, CgState)> {
        let mut state = CgState::new(self.cells());
        state.follow_branch();
        let mut steps = Vec::with_capacity(controls.len());
        for &c in controls {
            let step = self.step_with(method, c, set, &mut state)?;
            on_step(&step, &state)?;
            steps.push(step);
        }
        Ok((steps, state))
    }

    /// Displacement control through the approaches `deltas`.
    pub fn displacement_control(&mut self, deltas: &[f64], set: &CgSettings) -> Result<(Vec<BemStep>, CgState)> {
        let c: Vec<Control> = deltas.iter().map(|&d| Control::Approach(d)).collect();
        self.run(&c, set)
    }

    /// Load control through the total forces `loads`.
    pub fn load_control(&mut self, loads: &[f64], set: &CgSettings) -> Result<(Vec<BemStep>, CgState)> {
        let c: Vec<Control> = loads.iter().map(|&w| Control::Load(w)).collect();
        self.run(&c, set)
    }

    fn check(&self, control: Control, set: &CgSettings) -> Result<()> {
        require(set.hardness > 0.0, "hardness", set.hardness, "H must be > 0 (Pa)")?;
        require(set.tolerance > 0.0 && set.tolerance < 1.0, "tolerance", set.tolerance, "must be in (0, 1)")?;
        match control {
            Control::Approach(d) => {
                require(d.is_finite() && d >= 0.0, "delta", d, "the approach must be >= 0 (m)")?;
                let full = self.full_contact_approach();
                if self.boundary == Boundary::Periodic && set.hardness.is_infinite() && d >= full {
                    return Err(Error::param(
                        "delta",
                        d,
                        &format!("needs more than full contact: a periodic surface is in full contact at δ = z_max - z_mean = {full:e} m"),
                    ));
                }
            }
            Control::Load(w) => require(w.is_finite() && w >= 0.0, "load", w, "the force must be >= 0 (N)")?,
        }
        Ok(())
    }
}
