//! Stages 5-6 as data: learning, bootstrap and every analysis of the report, gathered
//! into one [`StudyResults`] value (serialisable) that holds every number `report.md`
//! and `summary.json` show. `rockfrag-report` renders the report and the figures from
//! an [`Analysis`]; nothing here formats prose. Pure functions of a typed cases table
//! and the study's inputs: no file is read or written here.

mod analyse;
pub mod answer;
pub mod column_match;
pub mod curves;
pub mod decision;
pub mod im_choice;
pub mod learning;
pub mod named;
pub mod outcomes;
mod results;
pub mod stripes;
pub mod summary;
pub mod validation;

pub use analyse::{HELD_OUT_LABEL, Observed, analyse, observed, paper_form_label};
pub use curves::{
    Column, Curves, FIG21_ALPHAS, McCheck, band_of, banded_curves_csv, bootstrap_cases_curves, design, levels,
    mc_against_closed, probability_columns,
};
pub use results::*;
pub use summary::{AnswerSummary, ClassCounts, OrderedMap, Summary};
