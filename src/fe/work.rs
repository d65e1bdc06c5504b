//! The work counters of the built-in FE contact solver, per load step and in total: what the
//! solver itself did (Newton iterations, increments, factorisations, CG iterations, DOFs).
//! The solver never measures the process (time of other work, resident memory): whoever runs
//! it does (`bench`, the CLI).

/// Per-step details beyond the [`super::ForcePoint`].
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

impl StepInfo {
    /// The counters of a step at interference `delta` before any work.
    pub fn new(delta: f64) -> StepInfo {
        StepInfo {
            delta,
            iterations: 0,
            increments: 0,
            factorizations: 0,
            cg_iterations: 0,
            plastic_points: 0,
            max_pressure: 0.0,
        }
    }
}

/// The work of a whole solve: the per-step counters summed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Work {
    /// Degrees of freedom of the discretisation.
    pub dofs: usize,
    pub steps: usize,
    pub increments: usize,
    pub newton_iterations: usize,
    pub factorizations: usize,
    pub cg_iterations: usize,
}

impl Work {
    /// The totals of `steps` on a discretisation with `dofs` unknowns.
    pub fn total(dofs: usize, steps: &[StepInfo]) -> Work {
        let sum = |f: fn(&StepInfo) -> usize| steps.iter().map(f).sum::<usize>();
        Work {
            dofs,
            steps: steps.len(),
            increments: sum(|s| s.increments),
            newton_iterations: sum(|s| s.iterations),
            factorizations: sum(|s| s.factorizations),
            cg_iterations: sum(|s| s.cg_iterations),
        }
    }
}
