//! `rockfrag-study`: the study of *Seismic fragilities of single-column highway bridges
//! with rocking column-footing* as a library, with no command line and no printing.
//!
//! Stages: (1) population and design, (2) IMs, (3) rocking and as-built time-history
//! analyses of every case, (4) `cases.csv` (streamed, resumable, shardable, merged
//! byte-identically), (5) learning and bootstrap, (6) every analysis of the report
//! (curves, design, outcome fragility, IM choice, stripes) into one [`StudyResults`],
//! and (7) the report, rendered by `rockfrag-report` from those results through the
//! [`Renderer`] it implements. [`Study`] is the one entry point that runs the stages,
//! all at once or one at a time. Every output is written
//! to a temporary name and renamed; `cases.csv` is built from `cases.partial.csv`,
//! appended as cases complete, so a resumed run gives byte-identical outputs.
//!
//! Progress goes through the [`Progress`] trait (the CLI wires a progress bar to it);
//! errors are [`StudyError`]s that name the file, case or value.
//!
//! ```no_run
//! use rockfrag_study::{NoProgress, Shard, Study, StudyConfig, run::RunOptions};
//! let study = Study::new(StudyConfig::default_study());
//! let out = std::path::Path::new("out");
//! // Shard 0 of 4 of the study (the plans run this on a cluster), then the merge.
//! study.run_shard(out, Shard::parse("0/4")?, RunOptions::default(), &NoProgress)?;
//! # Ok::<(), rockfrag_study::StudyError>(())
//! ```

pub mod analysis;
pub mod assess;
pub mod commands;
pub mod config;
mod error;
pub mod format;
pub mod io;
pub mod motion_files;
pub mod motion_set;
pub mod outputs;
pub mod pipeline;
pub mod plan;
mod progress;
pub mod run;
pub mod screen;
pub mod selection;
pub mod sensitivity;
pub mod table;
pub mod validation;

pub use analysis::{Analysis, StudyResults};
pub use config::{CONFIG_FILE, StudyConfig, config_hash, config_ron};
pub use error::{Context, Result, StudyError};
pub use pipeline::{Renderer, Study, StudyOptions, StudyOutcome};
pub use progress::{NoProgress, Progress};
pub use run::{Inputs, Shard};
