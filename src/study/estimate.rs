//! The size budget of a study ([`crate::budget`]): the memory and work of each case's surface
//! and static solve, from the study file's sizes, before anything is computed. The whole
//! study's estimate is checked against the limits; the per-chain estimates balance its shards
//! ([`super::shard`]).

use super::config::{SpaceName, StudyConfig};
use crate::budget::{self, Estimate};
use crate::solvers::Model;
use crate::surface::SurfaceKind;

/// The solve of a contact case by a solver of `model`: a meshed block (FE), or the surface of
/// a half-space only.
pub fn solve(model: Model, dim: f64, n: f64, refine: f64, layers: f64, order: f64, steps: f64) -> Estimate {
    match model {
        Model::Mesh => budget::contact(dim, n, refine, layers, order, steps),
        Model::HalfSpace { padded } => budget::half_space(dim, n, steps, padded),
    }
}

/// One realisation of case `c` solved by `solver`: its surface, then the static solve (about 6
/// files). None when the case names no surface of the file.
pub fn case(cfg: &StudyConfig, c: usize, quick: bool, solver: &str) -> Option<Estimate> {
    let i = cfg.surface_index(&cfg.case[c].surface).ok()?;
    // The grid the solver gets (a measured file may keep its own grid for a half-space solver).
    let n = cfg.grid_for(i, quick, solver) as f64;
    let waves = match cfg.surface_kind(i, 0) {
        Ok(SurfaceKind::Wm(p)) if p.waves().is_finite() => p.waves(),
        _ => 1.0,
    };
    let dim = if cfg.statics.space == SpaceName::TwoD { 2.0 } else { 3.0 };
    let m = &cfg.statics.mesh;
    let (layers, steps) = if quick {
        (m.layers.min(cfg.quick.layers), cfg.statics.steps.min(cfg.quick.steps))
    } else {
        (m.layers, cfg.statics.steps)
    };
    let model = crate::solvers::model(solver);
    let one = budget::surface(n, waves).then(solve(
        model,
        dim,
        n,
        m.refinement as f64,
        layers as f64,
        m.order as f64,
        steps as f64,
    ));
    Some(one.with_files(6.0))
}

/// Half-space solves of an adhesive approach-retract sweep per approach step of the
/// non-adhesive schedule: the approach from out of the law's reach and the retract back
/// down until the surfaces separate hold about 2-4 states per approach step (75 states for 20
/// steps in `bench --section adhesion`), each solved by several convex-concave outer iterations
/// with warm-started inner CGs: 3.4 times the CG iterations of the non-adhesive CG on the same
/// states there (1609 against 468 on 512²). 4 × 3.4, rounded up.
pub const ADHESIVE_STEP_FACTOR: f64 = 14.0;

/// The `[adhesion]` series of the study: one adhesive static sweep per w on its case's grid
/// ([`ADHESIVE_STEP_FACTOR`] × the case's steps of half-space work, whatever the solver of the
/// study: the series is always solved by the BEM), with about 4 stage files per w (the static
/// and dynamics stages and their figures); the dynamics are not counted (seconds). None without
/// `[adhesion]` or when it names no case of the file.
pub fn adhesion(cfg: &StudyConfig, quick: bool) -> Option<Estimate> {
    let spec = cfg.adhesion.as_ref()?;
    let c = spec.case_index(cfg)?;
    let i = cfg.surface_index(&cfg.case[c].surface).ok()?;
    let n = cfg.grid_for(i, quick, "bem") as f64;
    let steps = if quick { cfg.statics.steps.min(cfg.quick.steps) } else { cfg.statics.steps };
    let dim = if cfg.statics.space == SpaceName::TwoD { 2.0 } else { 3.0 };
    let one = budget::half_space(dim, n, ADHESIVE_STEP_FACTOR * steps as f64, false).with_files(4.0);
    let works = spec.works().len().max(1) as f64;
    Some(one.times(works))
}

/// `seeds` realisations of every case of the study (the static stage), and the `[adhesion]`
/// series.
pub fn study(cfg: &StudyConfig, seeds: usize, quick: bool, solver: &str) -> Estimate {
    let statics = (0..cfg.case.len())
        .filter_map(|c| case(cfg, c, quick, solver))
        .fold(Estimate::default(), |total, one| total.then(one.times(seeds as f64)));
    match adhesion(cfg, quick) {
        Some(a) => statics.then(a),
        None => statics,
    }
}
