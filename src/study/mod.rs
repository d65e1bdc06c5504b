//! End-to-end studies from a TOML configuration: [`config`] (the study file, strict parsing
//! with errors naming key and line), [`run`] (the stages: surfaces, static contact, fits, ...),
//! [`cache`] (resumable stages by input hash), [`report`] (figures, report.md), [`tables`] (the tables),
//! [`fit_output`] (the files of one fit).
//! Solvers are built by name with `crate::solvers::solver_by_name`.

pub mod cache;
pub mod compare;
pub mod config;
pub mod dynamics;
pub mod fit_output;
pub mod report;
pub mod run;
pub mod tables;

pub use config::StudyConfig;
pub use run::{run_static, CaseRun, Progress, RunOptions, Silent, StudyResults};
