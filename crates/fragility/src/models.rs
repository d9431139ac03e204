//! Model sets: the five models of the rocking bridge plus the as-built drift model.

use crate::error::{FragilityError, Result};
use crate::predictors::{Predictor, Scenario, evaluate};

/// A linear predictor b0 + sum b_j x_j over named predictors.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearPredictor {
    /// Intercept.
    pub intercept: f64,
    /// (predictor, coefficient) pairs.
    pub terms: Vec<(Predictor, f64)>,
}

impl LinearPredictor {
    /// b0 + sum b_j x_j(sc).
    pub fn eval(&self, sc: &Scenario, model: &str) -> Result<f64> {
        let mut v = self.intercept;
        for (p, b) in &self.terms {
            v += b * evaluate(*p, sc, model)?;
        }
        Ok(v)
    }
}

/// Logistic class model, Eq. (9): P = 1 / (1 + exp(-eta)).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassModel {
    /// The linear predictor eta.
    pub eta: LinearPredictor,
}

impl ClassModel {
    /// Class probability.
    pub fn probability(&self, sc: &Scenario, model: &str) -> Result<f64> {
        Ok(rockfrag_learn::sigmoid(self.eta.eval(sc, model)?))
    }
}

/// Lognormal demand model: ln(EDP) = b' x + e, e ~ N(0, variance) (Eqs. (12)-(15)).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemandModel {
    /// Mean of ln(EDP).
    pub mean: LinearPredictor,
    /// Variance of the model error.
    pub variance: f64,
}

impl DemandModel {
    /// (mean, standard deviation) of ln(EDP).
    pub fn ln_moments(&self, sc: &Scenario, model: &str) -> Result<(f64, f64)> {
        Ok((self.mean.eval(sc, model)?, self.variance.sqrt()))
    }
}

/// The study's model set (section 4, Fig. 9) plus the as-built drift model.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSet {
    /// Name.
    pub name: String,
    /// Provenance and caveats.
    pub notes: String,
    /// P(U), Eq. (10).
    pub p_uplift: ClassModel,
    /// P(O|U), Eq. (11).
    pub p_overturn_given_uplift: ClassModel,
    /// ln(u_max / H_e) given full contact, Eq. (12).
    pub drift_full_contact: DemandModel,
    /// ln(u_max / H_e) given rocking, Eq. (13).
    pub drift_rocking: DemandModel,
    /// ln(theta_max / alpha) given rocking, Eq. (14).
    pub theta_rocking: DemandModel,
    /// ln(u_max / H_e) of the as-built fixed-base column, Eq. (15).
    pub drift_asbuilt: DemandModel,
}

fn lp(intercept: f64, terms: &[(Predictor, f64)]) -> LinearPredictor {
    LinearPredictor { intercept, terms: terms.to_vec() }
}

/// `models_paper_form.ron` of the default study (`cargo xtask reproduce`, paper-like
/// motions), embedded: the `study` model set. `cargo xtask reproduce --check` fails
/// when a fresh run's file differs, and `--bless` replaces it.
pub const STUDY_PAPER_FORM_RON: &str = include_str!("../data/study_paper_form.ron");

/// `models.ron` (the stepwise models) of the default study: the `study-stepwise` set.
pub const STUDY_STEPWISE_RON: &str = include_str!("../data/study_stepwise.ron");

impl ModelSet {
    /// Eqs. (10)-(15) with the printed coefficients; error variances 0.18, 0.03, 0.40 and
    /// the as-built dispersion 0.35 (variance 0.1225). Eq. (15) as printed gives a median
    /// drift of about 10 % at PGV = 0.25 m/s for the Fig. 21 bridge (an elastic estimate
    /// gives about 0.4 %): see [`ModelSet::paper_corrected`].
    pub fn paper() -> ModelSet {
        use Predictor::*;
        ModelSet {
            name: "paper".into(),
            notes: "Eqs. (10)-(15) of the study as printed.".into(),
            p_uplift: ClassModel { eta: lp(8.51, &[(LnPgvOverGTanA, 3.33)]) },
            p_overturn_given_uplift: ClassModel { eta: lp(1.50, &[(LnFrPgvOverGTanA, 3.92)]) },
            drift_full_contact: DemandModel { mean: lp(-0.41, &[(LnPgvOverWnHe, 0.90)]), variance: 0.18 },
            drift_rocking: DemandModel {
                mean: lp(0.13, &[(LnGTanAOverWn2He, 0.77), (LnPgvOverFrHe, 0.36)]),
                variance: 0.03,
            },
            theta_rocking: DemandModel {
                mean: lp(0.97, &[(LnOmegaVTerm, -2.66), (LnTanA, -1.43), (LnFrCav2OverG, 0.15), (LnFrPgvOverG, 1.18)]),
                variance: 0.40,
            },
            drift_asbuilt: DemandModel {
                mean: lp(3.92, &[(LnPgvOverWnHe, 1.11), (LnOmegaPTerm, -0.86), (LnGOverWn2He, 0.50), (LnZeta, -0.25)]),
                variance: 0.35 * 0.35,
            },
        }
    }

    /// [`ModelSet::paper`] with the sign of Eq. (15)'s omega_p term flipped
    /// (+0.86 ln((w_p + w_n) / (w_n w_p))): the reading under which the Fig. 21 bridge's
    /// median as-built drift at PGV = 0.25 m/s is 0.4 %, as an elastic estimate gives,
    /// instead of 10 %. Everything else is as printed.
    pub fn paper_corrected() -> ModelSet {
        let mut m = ModelSet::paper();
        m.name = "paper_corrected".into();
        m.notes = "Eqs. (10)-(15) as printed, except the omega_p term of Eq. (15) with its sign flipped.".into();
        if let Some(t) = m.drift_asbuilt.mean.terms.iter_mut().find(|t| t.0 == Predictor::LnOmegaPTerm) {
            t.1 = -t.1;
        }
        m
    }

    /// The six models by key, in the order of Eqs. (10)-(15): `p_uplift`,
    /// `p_overturn_given_uplift`, `drift_full_contact`, `drift_rocking`, `theta_rocking`,
    /// `drift_asbuilt`.
    pub const KEYS: [&'static str; 6] = [
        "p_uplift",
        "p_overturn_given_uplift",
        "drift_full_contact",
        "drift_rocking",
        "theta_rocking",
        "drift_asbuilt",
    ];

    /// The linear predictor of the model `key` (one of [`ModelSet::KEYS`]).
    pub fn predictor(&self, key: &str) -> Option<&LinearPredictor> {
        Some(match key {
            "p_uplift" => &self.p_uplift.eta,
            "p_overturn_given_uplift" => &self.p_overturn_given_uplift.eta,
            "drift_full_contact" => &self.drift_full_contact.mean,
            "drift_rocking" => &self.drift_rocking.mean,
            "theta_rocking" => &self.theta_rocking.mean,
            "drift_asbuilt" => &self.drift_asbuilt.mean,
            _ => return None,
        })
    }

    /// The coefficients of the model `key`, intercept first, then the terms in order
    /// (for [`ModelSet::paper`]: the printed coefficients of Eqs. (10)-(15)).
    pub fn coefficients(&self, key: &str) -> Option<Vec<f64>> {
        self.predictor(key).map(|lp| std::iter::once(lp.intercept).chain(lp.terms.iter().map(|t| t.1)).collect())
    }

    /// The names of the built-in sets: `study` (the default of `rockfrag fragility`,
    /// `design` and `risk`: the paper's equation forms refitted by the default study,
    /// whose decision the study reports), `study-stepwise` (the default study's stepwise
    /// models), `paper-as-printed` (alias `paper`) and `paper-corrected` (alias
    /// `paper_corrected`).
    pub const BUILTIN: [&'static str; 4] = ["study", "study-stepwise", "paper-as-printed", "paper-corrected"];

    /// A built-in set by name ([`ModelSet::BUILTIN`]).
    pub fn builtin(name: &str) -> Result<ModelSet> {
        match name {
            "study" => ModelSet::from_ron(STUDY_PAPER_FORM_RON, "the default study's models_paper_form.ron"),
            "study-stepwise" => ModelSet::from_ron(STUDY_STEPWISE_RON, "the default study's models.ron"),
            "paper" | "paper-as-printed" => Ok(ModelSet::paper()),
            "paper_corrected" | "paper-corrected" => Ok(ModelSet::paper_corrected()),
            other => Err(FragilityError::UnknownModelSet(other.to_string())),
        }
    }

    /// The default study's paper-form refit ([`ModelSet::builtin`]`("study")`).
    pub fn study() -> ModelSet {
        ModelSet::builtin("study").expect("the embedded study models read")
    }

    /// Whether the set is the paper's equations as printed, whose Eq. (15) has the sign
    /// of the omega_p term that gives about 10 % as-built drift at PGV 0.25 m/s for the
    /// Fig. 21 bridge (callers warn).
    pub fn is_paper_as_printed(&self) -> bool {
        *self == ModelSet::paper()
    }

    /// Parses a RON model set; errors carry the position.
    pub fn from_ron(text: &str, source_name: &str) -> Result<ModelSet> {
        let m: ModelSet = rockfrag_config::from_ron(text, source_name).map_err(|e| FragilityError::Parse(e.0))?;
        for (name, d) in [
            ("drift_full_contact", &m.drift_full_contact),
            ("drift_rocking", &m.drift_rocking),
            ("theta_rocking", &m.theta_rocking),
            ("drift_asbuilt", &m.drift_asbuilt),
        ] {
            if !(d.variance.is_finite() && d.variance >= 0.0) {
                return Err(FragilityError::Invalid {
                    what: name,
                    value: d.variance,
                    reason: "an error variance must be finite and >= 0",
                });
            }
        }
        Ok(m)
    }

    /// RON text of the set (pretty).
    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default()).unwrap_or_default()
    }
}
