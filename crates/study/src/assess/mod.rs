//! `rockfrag assess` as the study uses it: the `rockfrag-assess` crate (direct
//! multiple-stripe analysis of one bridge, its curves, decision and outputs), with the
//! two parts that need a study beside it: [`request`] (the flags of the CLI and Python
//! resolved against the study's motion sets and default population) and [`direct`]
//! (the study's check of the Fig. 21 bridge by direct simulation).

pub use rockfrag_assess::*;

pub mod direct;
pub mod request;
pub mod site;
