//! The adhesive approach-and-retract sweep in displacement control, its instabilities and its
//! hysteresis.
//!
//! Schedule: δ_m = δ_max m / N on one grid of integers m (N = `steps`). The approach starts
//! out of the law's reach, at m = -k₀ with k₀ Δ beyond the range (h₀ for Maugis-Dugdale, 4 ρ
//! for the exponential law, where σ is below 2 % of its peak; at most 4 N steps), and goes up
//! to δ_max (m = N). The retract goes back down the same grid from m = N - 1 until the
//! surfaces have separated (no cell in contact) at or below the approach's start; if that is
//! below the start, the approach is extended downward from the separated state so that both
//! branches have rows at the same δ. Every state starts from the previous one
//! ([`super::adhesive`]).
//!
//! Events: contact patches are the 4-connected sets of contact cells (wrapping around on a
//! periodic grid). A step of the approach that has more patches than the one before is a
//! `jump_in` (the first one is the jump into contact), a step of the retract that has fewer is a
//! `pull_off` (the last one is the separation): with adhesion a patch cannot grow from nothing
//! continuously, its gap snaps shut or open. Each event is the state after the jump (δ, P).
//!
//! Hysteresis energy: W_h = ∮ P dδ = ∫ (P_approach - P_retract) dδ over the common δ grid by
//! the trapezoidal rule (J), the energy one approach-retract cycle dissipates. The loop is
//! closed when the retract ends separated at a δ where the approach is separated too; the
//! mismatch of the two forces there is reported. Pull-off force: the most tensile force of the
//! retract branch (N, negative with adhesion).

use super::adhesion::AdhesionLaw;
use super::adhesive::{solve_adhesive, AdhesiveReport, AdhesiveSettings, AdhesiveState};
use super::drivers::Problem;
use super::subcell::CellGrid;
use super::Boundary;
use crate::error::{require, Result};

/// Which way the flat moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    Approach,
    Retract,
}

impl Branch {
    pub fn name(&self) -> &'static str {
        match self {
            Branch::Approach => "approach",
            Branch::Retract => "retract",
        }
    }
}

/// One state of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdhesiveStep {
    pub branch: Branch,
    pub report: AdhesiveReport,
    /// Contact patches.
    pub patches: usize,
    /// Contact cells × cell area (m²).
    pub contact_area: f64,
    /// Attractive cells × cell area (m²).
    pub attractive_area: f64,
}

/// A jump in or off contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    pub branch: Branch,
    /// The approach after the jump (m).
    pub delta: f64,
    /// The force after the jump (N).
    pub force: f64,
    /// The force at the step before (N).
    pub force_before: f64,
    pub patches_before: usize,
    pub patches_after: usize,
}

/// A whole sweep.
#[derive(Debug, Clone)]
pub struct AdhesiveSweep {
    /// Approach rows (δ ascending), then retract rows (δ descending).
    pub steps: Vec<AdhesiveStep>,
    pub jump_in: Vec<Event>,
    pub pull_off: Vec<Event>,
    /// The most tensile force of the retract branch (N); None without a retract.
    pub pull_off_force: Option<f64>,
    /// ∮ P dδ (J); None without a retract or when the loop did not close.
    pub hysteresis_energy: Option<f64>,
    /// |P_retract - P_approach| at the lowest δ (N), where both are separated.
    pub loop_mismatch: Option<f64>,
    /// Net pressures at δ_max (Pa).
    pub pressure_at_max: Vec<f64>,
    /// Gaps at δ_max (m).
    pub gap_at_max: Vec<f64>,
    /// Net pressures at the pull-off force (Pa), with a retract.
    pub pressure_at_pull_off: Option<Vec<f64>>,
}

/// Retract steps allowed below the approach's start before the sweep stops unclosed, per
/// approach step.
pub const RETRACT_STEPS_FACTOR: usize = 20;

/// The first m of the approach: -k₀ of the module doc.
pub fn start_index(law: &AdhesionLaw, delta_max: f64, steps: usize) -> i64 {
    if law.is_inert() {
        return 0;
    }
    let reach = match law {
        AdhesionLaw::Maugis { .. } => law.range(),
        AdhesionLaw::Exponential { range, .. } => 4.0 * range,
    };
    let step = delta_max / steps as f64;
    let k = (reach / step).floor() as i64 + 1;
    k.min(4 * steps as i64)
}

/// Run the sweep of the module doc (approach only when `retract` is false).
pub fn sweep(
    problem: &mut Problem,
    law: &AdhesionLaw,
    delta_max: f64,
    steps: usize,
    retract: bool,
    set: &AdhesiveSettings,
) -> Result<AdhesiveSweep> {
    require(delta_max.is_finite() && delta_max > 0.0, "delta_max", delta_max, "must be > 0 (m)")?;
    require(steps >= 1, "steps", steps, "must be >= 1")?;
    law.validate()?;
    if problem.boundary == Boundary::Periodic && set.cg.hardness.is_infinite() {
        let full = problem.full_contact_approach();
        require(
            delta_max < full,
            "delta_max",
            delta_max,
            &format!("needs more than full contact: a periodic surface is in full contact at δ = z_max - z_mean = {full:e} m"),
        )?;
    }
    let n = steps as i64;
    let at = |m: i64| delta_max * m as f64 / steps as f64;
    let k0 = start_index(law, delta_max, steps);
    let mut state = AdhesiveState::new(problem.cells());
    let mut approach = Vec::new();
    for m in -k0..=n {
        approach.push(one(problem, law, at(m), set, &mut state, Branch::Approach)?);
    }
    let pressure_at_max = state.pressure();
    let gap_at_max = state.cg.g.clone();
    let mut back = Vec::new();
    let mut pressure_at_pull_off = None;
    let mut lowest = 0.0f64;
    if retract {
        let mut m = n - 1;
        let floor = -k0 - (RETRACT_STEPS_FACTOR * steps) as i64;
        loop {
            let s = one(problem, law, at(m), set, &mut state, Branch::Retract)?;
            if back.is_empty() || s.report.force < lowest {
                lowest = s.report.force;
                pressure_at_pull_off = Some(state.pressure());
            }
            let separated = s.report.contact_points == 0;
            back.push(s);
            if (separated && m <= -k0) || m <= floor {
                break;
            }
            m -= 1;
        }
        // Extend the approach downward from the separated state to the retract's end.
        if m < -k0 {
            let mut fresh = AdhesiveState::new(problem.cells());
            let mut pre = Vec::new();
            for j in m..-k0 {
                pre.push(one(problem, law, at(j), set, &mut fresh, Branch::Approach)?);
            }
            pre.append(&mut approach);
            approach = pre;
        }
    }
    let closed = retract && back.last().is_some_and(|s| s.report.contact_points == 0);
    let mismatch =
        if closed { Some((back.last().unwrap().report.force - approach[0].report.force).abs()) } else { None };
    let hysteresis = if closed && approach[0].report.delta == back.last().unwrap().report.delta {
        let area = |rows: &[AdhesiveStep]| {
            rows.windows(2)
                .map(|w| 0.5 * (w[0].report.force + w[1].report.force) * (w[1].report.delta - w[0].report.delta))
                .sum::<f64>()
        };
        let mut down: Vec<AdhesiveStep> = back.clone();
        down.reverse();
        down.push(*approach.last().unwrap());
        Some(area(&approach) - area(&down))
    } else {
        None
    };
    let events = |rows: &[AdhesiveStep], prev: Option<&AdhesiveStep>, more: bool| {
        let mut out = Vec::new();
        let mut last = prev.copied();
        for s in rows {
            if let Some(b) = last {
                let jump = if more { s.patches > b.patches } else { s.patches < b.patches };
                if jump {
                    out.push(Event {
                        branch: s.branch,
                        delta: s.report.delta,
                        force: s.report.force,
                        force_before: b.report.force,
                        patches_before: b.patches,
                        patches_after: s.patches,
                    });
                }
            }
            last = Some(*s);
        }
        out
    };
    let jump_in = events(&approach, None, true);
    let pull_off = events(&back, approach.last(), false);
    let pull_off_force = if retract { Some(lowest) } else { None };
    let mut steps_out = approach;
    steps_out.extend(back);
    Ok(AdhesiveSweep {
        steps: steps_out,
        jump_in,
        pull_off,
        pull_off_force,
        hysteresis_energy: hysteresis,
        loop_mismatch: mismatch,
        pressure_at_max,
        gap_at_max,
        pressure_at_pull_off: if retract { pressure_at_pull_off } else { None },
    })
}

fn one(
    problem: &mut Problem,
    law: &AdhesionLaw,
    delta: f64,
    set: &AdhesiveSettings,
    state: &mut AdhesiveState,
    branch: Branch,
) -> Result<AdhesiveStep> {
    let grid = CellGrid { rows: problem.rows, cols: problem.cols, periodic: problem.boundary == Boundary::Periodic };
    let r = solve_adhesive(&mut problem.influence, grid, &problem.separation, law, delta, set, state)?;
    let contact: Vec<bool> = state.cg.p.iter().map(|&q| q > 0.0).collect();
    let patches = count_patches(&contact, problem.rows, problem.cols, problem.boundary == Boundary::Periodic);
    let a = problem.influence.cell_area;
    Ok(AdhesiveStep {
        branch,
        report: r,
        patches,
        contact_area: r.contact_points as f64 * a,
        attractive_area: r.attractive_points as f64 * a,
    })
}

/// The number of 4-connected sets of `true` cells on a rows × cols grid (wrapping around when
/// `periodic`), by union-find.
pub fn count_patches(on: &[bool], rows: usize, cols: usize, periodic: bool) -> usize {
    let mut parent: Vec<usize> = (0..on.len()).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let join = |a: usize, b: usize, parent: &mut Vec<usize>| {
        let (ra, rb) = (find(parent, a), find(parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    };
    for r in 0..rows {
        for c in 0..cols {
            let i = r * cols + c;
            if !on[i] {
                continue;
            }
            let right = if c + 1 < cols {
                Some(i + 1)
            } else if periodic && cols > 1 {
                Some(r * cols)
            } else {
                None
            };
            let down = if r + 1 < rows {
                Some(i + cols)
            } else if periodic && rows > 1 {
                Some(c)
            } else {
                None
            };
            for j in [right, down].into_iter().flatten() {
                if on[j] {
                    join(i, j, &mut parent);
                }
            }
        }
    }
    (0..on.len()).filter(|&i| on[i] && find(&mut parent, i) == i).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patches_are_counted_with_and_without_wrap() {
        // 3 x 4: a patch on the left edge and one on the right edge, joined only by the wrap.
        let on = [true, false, false, true, true, false, false, true, false, false, true, false];
        assert_eq!(count_patches(&on, 3, 4, false), 3);
        assert_eq!(count_patches(&on, 3, 4, true), 2);
        assert_eq!(count_patches(&[false; 12], 3, 4, true), 0);
    }
}
