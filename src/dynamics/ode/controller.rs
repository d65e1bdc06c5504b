//! Step-size control of the Dormand-Prince 5(4) integrator: accept a trial step when its error
//! norm err ≤ 1 and propose the next step h·0.9·err^(-1/5), the factor clamped to [0.2, 10]
//! (to [0.2, 1] after a rejection and right after one: no growth then). The standard
//! elementary controller of Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.4
//! (eq. 4.13), as in their DOPRI5 without step-size stabilisation. With a fixed step
//! (convergence studies) every step is accepted and h never changes.

/// The controller's state: the fixed step, if any, and whether the last trial was rejected.
pub(super) struct Controller {
    fixed_step: Option<f64>,
    last_rejected: bool,
}

impl Controller {
    pub fn new(fixed_step: Option<f64>) -> Controller {
        Controller { fixed_step, last_rejected: false }
    }

    /// The error measure that decides acceptance: the step's own, or 0 with a fixed step.
    pub fn error(&self, step_error: f64) -> f64 {
        if self.fixed_step.is_some() {
            0.0
        } else {
            step_error
        }
    }

    /// After a rejected trial of size h with error err > 1: the step to try instead.
    pub fn rejected(&mut self, h: f64, err: f64) -> f64 {
        self.last_rejected = true;
        let fac = (0.9 * err.powf(-0.2)).clamp(0.2, 1.0);
        h * fac
    }

    /// After an accepted trial of size h with error err ≤ 1: the next step.
    pub fn accepted(&mut self, h: f64, err: f64) -> f64 {
        let h_next = match self.fixed_step {
            Some(hf) => hf,
            None => {
                let fac_max = if self.last_rejected { 1.0 } else { 10.0 };
                let fac = if err == 0.0 { fac_max } else { (0.9 * err.powf(-0.2)).clamp(0.2, fac_max) };
                h * fac
            }
        };
        self.last_rejected = false;
        h_next
    }
}
