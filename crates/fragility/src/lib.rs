//! Fragility of rocking-isolated single-column bridges (sections 4.1, 4.3 and 5 of the
//! study). A [`ModelSet`] holds the five fitted models of the rocking bridge (P(U),
//! P(O|U), drift given full contact, drift given rocking, uplift ratio given rocking)
//! and the as-built drift model, over named dimensionless [`Predictor`]s of a
//! [`Scenario`]. [`fragility_curves`] convolves demand and lognormal [`Capacities`] by
//! the paper's Monte Carlo ([`exceedance_mc`], thread-count independent) or in closed
//! form, and combines them by total probability ([`total_probability`], Eqs. (5)-(7));
//! [`alpha_sweep`] answers the design question of section 5. Built-in sets:
//! [`ModelSet::paper`] (Eqs. (10)-(15) as printed) and [`ModelSet::paper_corrected`]
//! (the sign of Eq. (15)'s omega_p term flipped; see its docs).
//!
//! ```
//! use rockfrag_fragility::*;
//! let pts = fragility_curves(&ModelSet::paper(), &Capacities::default(), &SampleCase::default(),
//!     &[0.1, 0.5, 1.0], Method::ClosedForm).unwrap();
//! assert!(pts[0].p_uplift < pts[2].p_uplift);
//! ```
#![deny(missing_docs)]

mod capacity;
mod curves;
pub mod decision;
mod error;
mod models;
mod montecarlo;
mod predictors;
mod risk;

pub use capacity::{Capacities, Capacity};
pub use curves::{
    AdmissibleRange, CurvePoint, DESIGN_ALPHA_COUNT, DESIGN_ALPHA_RANGE_RAD, DesignPoint, Method, SampleCase,
    SampleFooting, alpha_grid, common_normals, fragility_curves, fragility_curves_with, increasing_medians,
    named_range, pgv_levels, scenario_point, total_probability,
};
pub use decision::{
    DEFAULT_DECISION_TOLERANCE, DecisionRule, DesignAnswer, DesignDecision, HAZUS_REPAIR_COST_RATIOS, alpha_sweep,
    decide,
};
pub use error::{FragilityError, Result};
pub use models::{ClassModel, DemandModel, LinearPredictor, ModelSet, STUDY_PAPER_FORM_RON, STUDY_STEPWISE_RON};
pub use montecarlo::{CommonNormals, exceedance_closed, exceedance_mc};
pub use predictors::{Predictor, Scenario, evaluate};
pub use risk::{HAZARD_EXAMPLE_CSV, HazardCurve, damage_state_rates, probability_in_years};
