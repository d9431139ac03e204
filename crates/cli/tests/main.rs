//! The integration tests of this crate as one test binary (issue 32: one link of the
//! library stack instead of one per file; each file is a module).

mod assess;
mod assess_site;
mod column;
mod gmm;
mod motion_sets;
mod motion_store;
mod network;
mod new_user;
mod outdir;
mod portfolio;
mod readme;
mod shards;
mod simulate;
mod study;
