//! The integration tests of this crate as one test binary (issue 32: one link of the
//! library stack instead of one per file; each file is a module).

mod analysis;
mod assess;
mod assess_exports;
mod hysteretic_column;
