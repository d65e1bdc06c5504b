//! End-to-end studies from a TOML configuration: [`config`] (the study file, strict parsing
//! with errors naming key and line), [`run`] (the stages: surfaces, static contact, fits, ...),
//! [`cache`] (resumable stages by input hash), [`shard`] (a study split over processes or a
//! batch job array), [`estimate`] (its size budget), [`report`] (figures, report.md), [`tables`] (the tables),
//! [`fit_output`] (the files of one fit), [`map`](mod@map) (the (Ω, F̂) maps),
//! [`adhesion`] (a series in the work of adhesion through to the dynamics).
//! Solvers are built by name with `crate::solvers::solver_by_name`.

pub mod adhesion;
pub mod cache;
pub mod compare;
pub mod compare_files;
pub mod config;
pub mod dynamics;
pub mod estimate;
pub mod fit_output;
pub mod map;
pub mod report;
pub mod run;
pub mod shard;
pub mod slurm;
pub mod summary;
pub mod tables;

pub use config::StudyConfig;
pub use run::{run_static, CaseRun, Progress, RunOptions, Silent, StudyResults};
