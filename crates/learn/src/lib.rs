//! Statistical learning of the rockfrag study (section 4.1): Gaussian GLMs in log space
//! by the normal equations ([`fit_ols`], Eqs. (8), (12)-(15)), weighted logistic
//! regression by IRLS in its normal equations ([`fit_logistic`], Eqs. (9)-(11); both sum
//! their rows in fixed blocks, in parallel on large tables), forward-backward
//! [`stepwise`] selection by p-value, AIC or BIC, seeded k-fold cross-validation
//! ([`cv_ols`], [`cv_logistic`]) and the minority-weight sensitivity of Fig. 11
//! ([`weight_sensitivity`]). Conventions follow statsmodels (OLS p-values from Student's
//! t with n - p degrees of freedom; logistic standard errors from the inverse of
//! X' diag(w p (1 - p)) X; weighted log-likelihood).
//! The crate knows nothing of bridges.
//!
//! ```
//! use rockfrag_learn::{fit_ols, Dataset};
//! let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
//! let y: Vec<f64> = x.iter().map(|v| 1.0 + 2.0 * v + if (*v as i32) % 2 == 0 { 0.1 } else { -0.1 }).collect();
//! let d = Dataset::new(vec!["x".into(), "y".into()], vec![x, y]).unwrap();
//! let f = fit_ols(&d, "y", &["x".into()]).unwrap();
//! assert!((f.coefficients[1] - 2.0).abs() < 0.01);
//! ```
#![deny(missing_docs)]

pub mod bootstrap;
mod calibration;
mod cv;
mod data;
mod error;
mod firth;
mod fragility_fit;
mod linear;
mod logistic;
mod rows;
pub mod seed;
mod select;
pub mod separation;
mod stepwise;
mod stripe_fit;

pub use calibration::{ReliabilityBin, brier, prior_corrected, reliability};
pub use cv::{ClassifierCv, RegressionCv, WeightPoint, cv_logistic, cv_ols, group_kfold, kfold, weight_sensitivity};
pub use data::Dataset;
pub use error::{LearnError, Result};
pub use firth::{FirthFit, fit_firth, fit_firth_estimate};
pub use fragility_fit::{FragilityFit, Link, fit_fragility};
pub use linear::{OlsFit, fit_ols};
pub use logistic::{LogisticFit, Weights, accuracy_recall, fit_logistic, fit_logistic_from, sigmoid};
pub use select::{
    HeldOutLoss, SelectionStep, cv_forward_select, cv_forward_select_with, cv_gaussian_loss, cv_log_loss,
    oof_linear_predictors,
};
pub use separation::{Separation, detect_separation, detect_separation_columns};
pub use stepwise::{Criterion, Family, Fit, Step, Stepwise, fit, stepwise};
pub use stripe_fit::{StripeFragility, fit_stripe_fragility};
