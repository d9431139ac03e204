//! `rockfrag assess`: direct multiple-stripe analysis (Baker 2015) of one bridge, as built
//! and with a rocking footing at each alpha of a sweep, and the slenderness decision read
//! from the directly simulated curves instead of the regression surrogates (issue 30).
//!
//! - [`bridge`]: the bridge (RON, the paper's Fig. 21 bridge, a population bridge) with
//!   one column for both systems.
//! - [`run`]: every record scaled to every level; the as-built column once per (record,
//!   level), the rocking bridge at every alpha and impact rule.
//! - [`fit`]: capacities convolved with the observed demands, the lognormal curves
//!   fitted by maximum likelihood over the stripes, the decision.
//! - [`assessment`]: the whole assessment ([`assess`]), with bootstrap bands (records resampled
//!   with replacement, the same resample for every alpha, level and system) and the
//!   surrogate beside it.
//! - [`output`]: `assess.csv`, `curves.csv`, `decision.json`, `surrogate.csv` and the
//!   exports (OpenQuake NRML, pelicun CSV).

pub mod assessment;
pub mod bridge;
pub mod bridge_file;
mod error;
pub mod fit;
pub mod format;
pub mod ims;
pub mod io;
pub mod options;
pub mod output;
pub mod run;
pub mod spec;
mod surrogate;

pub use assessment::{Assessment, CurveRow, DecisionBootstrap, assess, assess_sets, pick_records};
pub use error::{AssessError, Context, Result};
pub use fit::StripeRow;
pub use surrogate::{LargestDifference, Q_DS4, Q_P_C, Q_P_O, QUANTITIES, SurrogateComparison, SurrogateRow};
