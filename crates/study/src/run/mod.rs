//! Running a study: its inputs (population, motion set, design), every case analysed
//! and streamed to the cases table with resume, shards and their merge, and the motion
//! set stored once in the study directory.

mod case;
pub mod decision;
mod inputs;
pub mod merge;
pub mod motion_store;
mod shard;

pub use case::{case_ims, header, rocking_bridge};
pub use inputs::{Inputs, fibre_initial_stiffness_n_m, match_rocking_column, prepare, prepare_in, write_motions};
pub use merge::{Merged, merge};
pub use motion_store::StoreOutcome;
pub use shard::{RunOptions, Shard, prepare_dir, record_run, run_cases, run_shard};
