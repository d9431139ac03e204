//! `rockfrag-network`: every bridge of a network its own fragility and its own footing
//! from the study's surrogates (`rockfrag portfolio fragility`), which bridges to
//! retrofit for a budget on correlated ground-motion fields (`rockfrag portfolio
//! optimise`), and direct simulation of the chosen bridges on a cluster (`rockfrag
//! portfolio assess`), issue 40.
#![deny(missing_docs)]

pub mod cluster;
pub mod design;
mod error;
pub mod export;
pub mod known;
pub mod map;
pub mod optimise;
pub mod request;
pub mod surrogate;
pub mod text;

pub use error::{NetworkError, Result};
