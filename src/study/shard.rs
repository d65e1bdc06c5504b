//! The split of a study into shards, for many processes or the tasks of a batch job array
//! (`study FILE -o DIR --shard I/N`).
//!
//! The DAG: a *chain* is one surface realisation (surface i, realisation r) with everything
//! that depends on it alone: the surface stage, the static solve and fit of every case on
//! that surface at r, and, for r = 0, the dynamics, map and `[adhesion]` stages of those cases
//! (they take their exponent n from realisation 0). Chains share no stage, so no shard waits for
//! another. A measured surface is one chain (it stands for every seed). The dynamics stages
//! tied to no case (Model II at given exponents, phase portraits) are one more chain of their
//! own. The merge (the whole study without `--shard`) then reads every stage and writes the
//! report: the report, tables and cases of a single-process run, byte for byte, because every
//! stage is content-addressed ([`super::cache`]) and a run continues from a stage as read
//! back from its JSON whether it computed it or not.
//!
//! The split: the chains are balanced over N shards by the size budget's work estimate
//! ([`super::estimate`]: the surface and the static solves, and the adhesive static sweeps of
//! `[adhesion]`; the dynamics are not counted, they are seconds against the solves' minutes), longest first onto the least loaded shard
//! (Graham's LPT rule: the largest load is within 4/3 of the best possible; Graham 1969).
//! Ties go to the lower index, so the same file and flags give the same shards on every
//! machine.

use super::config::StudyConfig;
use std::collections::BTreeSet;

/// Nominal work (flops) of one dynamics curve tied to no case (a continuation of a few
/// hundred periods): only to place that chain, which is small.
const CURVE_WORK: f64 = 1e9;

/// What one chain holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum ChainKind {
    /// Surface index (config order) and realisation.
    Surface { surface: usize, realisation: usize },
    /// The dynamics stages tied to no case.
    CaseFree,
}

/// One chain and its estimated work and memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chain {
    pub kind: ChainKind,
    /// Floating-point operations (the size budget's estimate).
    pub flops: f64,
    /// Peak memory (bytes).
    pub bytes: f64,
}

/// The chains a process computes.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Selection {
    chains: BTreeSet<(usize, usize)>,
    /// The dynamics stages tied to no case.
    pub case_free: bool,
}

impl Selection {
    /// Whether chain (surface i, realisation r) is selected.
    pub fn contains(&self, surface: usize, realisation: usize) -> bool {
        self.chains.contains(&(surface, realisation))
    }

    /// One chain alone.
    pub fn one(kind: ChainKind) -> Selection {
        let mut s = Selection::default();
        match kind {
            ChainKind::Surface { surface, realisation } => {
                s.chains.insert((surface, realisation));
            }
            ChainKind::CaseFree => s.case_free = true,
        }
        s
    }
}

/// The chains of a study and the shard of each.
#[derive(Debug, Clone)]
pub struct Plan {
    pub chains: Vec<Chain>,
    /// Shard of each chain.
    pub owner: Vec<usize>,
    pub shards: usize,
}

/// The chains of `cfg` with `seeds` realisations solved by `solver`, in config order
/// (surfaces, then realisations), the case-free chain last when there is one.
pub fn chains(cfg: &StudyConfig, seeds: usize, quick: bool, solver: &str) -> Vec<Chain> {
    let mut out = Vec::new();
    for (i, s) in cfg.surface.iter().enumerate() {
        let cases: Vec<usize> = (0..cfg.case.len()).filter(|&c| cfg.case[c].surface == s.name).collect();
        let (mut flops, mut bytes) = (0.0, 0.0_f64);
        for &c in &cases {
            if let Some(e) = super::estimate::case(cfg, c, quick, solver) {
                flops += e.flops;
                bytes = bytes.max(e.bytes);
            }
        }
        // The `[adhesion]` series runs in the chain of its case's realisation 0.
        let adhesion = cfg
            .adhesion
            .as_ref()
            .and_then(|a| a.case_index(cfg))
            .filter(|c| cases.contains(c))
            .and_then(|_| super::estimate::adhesion(cfg, quick));
        let realisations = if s.measured.is_some() { 1 } else { seeds };
        for r in 0..realisations {
            let (mut flops, mut bytes) = (flops, bytes);
            if let Some(a) = adhesion.filter(|_| r == 0) {
                flops += a.flops;
                bytes = bytes.max(a.bytes);
            }
            out.push(Chain { kind: ChainKind::Surface { surface: i, realisation: r }, flops, bytes });
        }
    }
    if let Some(d) = &cfg.dynamics {
        let curves = d.model2.as_ref().map_or(0, |m| m.run.iter().map(|r| r.exponents.len()).sum::<usize>())
            + d.phase.as_ref().map_or(0, |p| p.exponents.len() * p.u0.len());
        if curves > 0 {
            out.push(Chain { kind: ChainKind::CaseFree, flops: curves as f64 * CURVE_WORK, bytes: 0.0 });
        }
    }
    out
}

impl Plan {
    /// Balance `chains` over `shards` (≥ 1) shards: longest first onto the least loaded.
    pub fn new(chains: Vec<Chain>, shards: usize) -> Plan {
        let shards = shards.max(1);
        let mut order: Vec<usize> = (0..chains.len()).collect();
        // Longest first; equal work in config order (a stable sort).
        order.sort_by(|&a, &b| chains[b].flops.total_cmp(&chains[a].flops));
        let mut load = vec![0.0_f64; shards];
        let mut owner = vec![0; chains.len()];
        for k in order {
            let s = (0..shards).fold(0, |best, s| if load[s] < load[best] { s } else { best });
            owner[k] = s;
            load[s] += chains[k].flops;
        }
        Plan { chains, owner, shards }
    }

    /// The chains of shard `index`.
    pub fn selection(&self, index: usize) -> Selection {
        let mut s = Selection::default();
        for (c, &o) in self.chains.iter().zip(&self.owner) {
            if o != index {
                continue;
            }
            match c.kind {
                ChainKind::Surface { surface, realisation } => {
                    s.chains.insert((surface, realisation));
                }
                ChainKind::CaseFree => s.case_free = true,
            }
        }
        s
    }

    /// The estimated work (flops) of each shard.
    pub fn loads(&self) -> Vec<f64> {
        let mut load = vec![0.0; self.shards];
        for (c, &o) in self.chains.iter().zip(&self.owner) {
            load[o] += c.flops;
        }
        load
    }

    /// The peak memory (bytes) of each shard: its largest chain.
    pub fn peaks(&self) -> Vec<f64> {
        let mut peak = vec![0.0_f64; self.shards];
        for (c, &o) in self.chains.iter().zip(&self.owner) {
            peak[o] = peak[o].max(c.bytes);
        }
        peak
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain(surface: usize, flops: f64) -> Chain {
        Chain { kind: ChainKind::Surface { surface, realisation: 0 }, flops, bytes: 1.0 }
    }

    /// Every chain in exactly one shard; LPT's bound (largest load ≤ 4/3 of the best) holds on
    /// a case where the best is known; the same chains give the same split.
    #[test]
    fn the_split_is_a_balanced_stable_partition() {
        // Work 7, 6, 5, 4, 3, 3, 2 over 3 shards: the best is 10 (7+3, 6+4, 5+3+2).
        let works = [3.0, 7.0, 2.0, 5.0, 3.0, 6.0, 4.0];
        let chains: Vec<Chain> = works.iter().enumerate().map(|(i, &w)| chain(i, w)).collect();
        let plan = Plan::new(chains.clone(), 3);
        let loads = plan.loads();
        assert_eq!(loads.iter().sum::<f64>(), 30.0);
        let max = loads.iter().cloned().fold(0.0, f64::max);
        assert!(max <= 10.0 * 4.0 / 3.0, "{loads:?}");
        let sels: Vec<Selection> = (0..3).map(|s| plan.selection(s)).collect();
        for i in 0..works.len() {
            assert_eq!(sels.iter().filter(|s| s.contains(i, 0)).count(), 1, "chain {i}");
        }
        assert_eq!(Plan::new(chains, 3).owner, plan.owner);
        // One shard holds everything; more shards than chains leave some empty.
        assert!(Plan::new(vec![chain(0, 1.0), chain(1, 2.0)], 1).owner.iter().all(|&o| o == 0));
        let wide = Plan::new(vec![chain(0, 1.0), chain(1, 2.0)], 5);
        assert_eq!(wide.loads().iter().filter(|&&l| l == 0.0).count(), 3);
    }
}
