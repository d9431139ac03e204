//! The study's one answer (issue 42): which route the study trusts, and that route's
//! admissible slenderness, optima and confidence, decided in one place and read by
//! everything that states an answer (`summary.json`'s `answer`, the report's summary,
//! the line `rockfrag study` ends with, `cargo xtask reproduce`, the README check).
//!
//! The rule, in order:
//! 1. With the held-out validation (issue 39) the route is its verdict: the surrogate
//!    (the study's paper form, PSDM route) when that set passes the targets on every
//!    held-out bridge, else direct simulation of the Fig. 21 bridge.
//! 2. Without a validation but with the direct check, direct simulation: it does not
//!    depend on any regression, and nothing has checked the surrogates.
//! 3. With neither, the surrogate, marked unchecked.
//!
//! Every other route is a comparison, shown with the reason it is not the answer. An
//! optimum (risk or cost) is only ever that of an admissible alpha
//! ([`rockfrag_fragility::decision`]); without an admissible alpha there is none.

use super::decision::DecisionSet;
use crate::assess::direct::DirectSummary;
use serde::{Deserialize, Serialize};

/// The route a study's answer comes from.
pub const DIRECT_ROUTE: &str = "direct simulation";
/// See [`DIRECT_ROUTE`].
pub const SURROGATE_ROUTE: &str = "surrogate";

/// An alpha range with named ends, rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlphaRange {
    /// Smallest alpha, rad.
    pub from_rad: f64,
    /// Largest alpha, rad.
    pub to_rad: f64,
}

/// What sets one end of the answer's range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnswerEnd {
    /// The end, rad.
    pub alpha_rad: f64,
    /// What fails beyond it (`overturning`, `column damage`, `both`, `end of the sweep`).
    pub criterion: String,
    /// The first alpha of the sweep beyond it, rad (None at the end of the sweep).
    pub beyond_rad: Option<f64>,
    /// The failing excess there (rocking minus as built).
    pub excess: Option<f64>,
    /// The PGV of that excess, m/s.
    pub at_pgv_m_s: Option<f64>,
}

/// The study's answer for the Fig. 21 bridge (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyAnswer {
    /// `direct simulation` or `surrogate`.
    pub route: String,
    /// The model set, when the route is the surrogate.
    pub model_set: Option<String>,
    /// Why this route, in a sentence.
    pub why: String,
    /// The admissible slenderness [smallest, largest], rad; None: no admissible alpha.
    pub admissible: Option<AlphaRange>,
    /// What sets the lower and upper end (None without a range).
    pub ends: Option<AnswerEnds>,
    /// The sweep's largest spacing, rad: each end is known to this step.
    pub alpha_step_rad: f64,
    /// The criteria's tolerance, absolute probability.
    pub tolerance: f64,
    /// The admissible alpha of least overturning rate, when rocking is then lost less
    /// often than the as-built column collapses (example hazard curve).
    pub risk_optimal_alpha: Option<f64>,
    /// The admissible alpha of least expected repair cost.
    pub cost_optimal_alpha: Option<f64>,
    /// Rocking costs less a year than as built at the cost-optimal alpha.
    pub rocking_cheaper: bool,
    /// Share of bootstrap replicates with an admissible alpha (None without bootstrap).
    pub any_admissible_share: Option<f64>,
    /// The paper's own answer, for comparison.
    pub paper: AlphaRange,
}

/// What sets the lower and the upper end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnswerEnds {
    /// The smallest admissible alpha.
    pub lower: AnswerEnd,
    /// The largest admissible alpha.
    pub upper: AnswerEnd,
}

/// The paper's answer, pi/15 to pi/10 (section 5).
pub const PAPER_ANSWER_RAD: AlphaRange =
    AlphaRange { from_rad: std::f64::consts::PI / 15.0, to_rad: std::f64::consts::PI / 10.0 };

fn end(e: &rockfrag_fragility::decision::RangeEnd) -> AnswerEnd {
    AnswerEnd {
        alpha_rad: e.alpha_rad,
        criterion: e.criterion.clone(),
        beyond_rad: e.beyond_rad,
        excess: e.margin.map(|m| m.max_excess),
        at_pgv_m_s: e.margin.map(|m| m.pgv_m_s),
    }
}

/// The answer of the surrogate's decision set `s` (the study's paper form, PSDM).
fn from_surrogate(s: &DecisionSet, why: String, share: Option<f64>) -> StudyAnswer {
    let d = &s.decision;
    StudyAnswer {
        route: SURROGATE_ROUTE.into(),
        model_set: Some(s.label.clone()),
        why,
        admissible: d.admissible.map(|(from_rad, to_rad)| AlphaRange { from_rad, to_rad }),
        ends: d.ends.as_ref().map(|e| AnswerEnds { lower: end(&e.lower), upper: end(&e.upper) }),
        alpha_step_rad: d.alpha_step_rad,
        tolerance: d.rule.tolerance,
        risk_optimal_alpha: d.risk_optimal_alpha,
        cost_optimal_alpha: d.cost_optimal_alpha,
        rocking_cheaper: d.rocking_cheaper,
        any_admissible_share: share,
        paper: PAPER_ANSWER_RAD,
    }
}

fn from_direct(x: &DirectSummary, why: String) -> StudyAnswer {
    StudyAnswer {
        route: DIRECT_ROUTE.into(),
        model_set: None,
        why,
        admissible: x.admissible.map(|r| AlphaRange { from_rad: r.from_rad, to_rad: r.to_rad }),
        ends: x.ends.as_ref().map(|e| AnswerEnds { lower: end(&e.lower), upper: end(&e.upper) }),
        alpha_step_rad: x.alpha_step_rad,
        tolerance: x.tolerance,
        risk_optimal_alpha: x.risk_optimal_alpha,
        cost_optimal_alpha: x.cost_optimal_alpha,
        rocking_cheaper: x.rocking_cheaper,
        any_admissible_share: x.any_admissible_share,
        paper: PAPER_ANSWER_RAD,
    }
}

/// The study's answer (module docs): `surrogate` is the study's paper-form PSDM
/// decision set with its bootstrap share of an admissible range; `direct` the direct
/// check; `validation` the held-out verdict's (route, reason).
pub fn study_answer(
    surrogate: &DecisionSet,
    surrogate_share: Option<f64>,
    direct: Option<&DirectSummary>,
    validation: Option<(&str, &str)>,
) -> StudyAnswer {
    match (validation, direct) {
        (Some((route, why)), _) if route == SURROGATE_ROUTE => from_surrogate(surrogate, why.into(), surrogate_share),
        (Some((_, why)), Some(x)) => from_direct(x, why.into()),
        (Some((_, why)), None) => from_surrogate(
            surrogate,
            format!("{why}; but the configuration runs no direct check, so this is the surrogates' answer, unchecked"),
            surrogate_share,
        ),
        (None, Some(x)) => from_direct(
            x,
            "no held-out validation of the surrogates was run (`validation` or `--validate`), and the direct \
             simulation does not depend on them"
                .into(),
        ),
        (None, None) => from_surrogate(
            surrogate,
            "the configuration runs neither the direct check nor the held-out validation: the surrogates' answer, \
             unchecked"
                .into(),
            surrogate_share,
        ),
    }
}

/// `pi/X` with one decimal.
pub fn pi_of(alpha_rad: f64) -> String {
    format!("pi/{:.1}", std::f64::consts::PI / alpha_rad)
}

impl StudyAnswer {
    /// The one line that states the answer (`rockfrag study`'s last line, `xtask`).
    pub fn line(&self) -> String {
        let route = match &self.model_set {
            Some(s) => format!("{} ({s})", self.route),
            None => self.route.clone(),
        };
        match self.admissible {
            Some(AlphaRange { from_rad: a, to_rad: b }) => {
                let opt = match self.cost_optimal_alpha {
                    Some(c) => format!("; cost-optimal {}", pi_of(c)),
                    None => String::new(),
                };
                format!(
                    "admissible footing slenderness of the Fig. 21 bridge, by {route}: {} to {} ({a:.3}-{b:.3} rad, each end to {:.3} rad){opt} (the paper: pi/15 to pi/10)",
                    pi_of(a),
                    pi_of(b),
                    self.alpha_step_rad
                )
            }
            None => format!(
                "admissible footing slenderness of the Fig. 21 bridge, by {route}: none in the sweep (the paper: pi/15 to pi/10)"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_names_route_range_and_step() {
        let a = StudyAnswer {
            route: DIRECT_ROUTE.into(),
            model_set: None,
            why: String::new(),
            admissible: Some(AlphaRange { from_rad: std::f64::consts::PI / 13.8, to_rad: std::f64::consts::PI / 8.0 }),
            ends: None,
            alpha_step_rad: 0.041,
            tolerance: 0.01,
            risk_optimal_alpha: None,
            cost_optimal_alpha: Some(std::f64::consts::PI / 10.0),
            rocking_cheaper: true,
            any_admissible_share: None,
            paper: PAPER_ANSWER_RAD,
        };
        let l = a.line();
        assert!(l.contains("by direct simulation: pi/13.8 to pi/8.0 (0.228-0.393 rad, each end to 0.041 rad)"), "{l}");
        assert!(l.contains("cost-optimal pi/10.0"), "{l}");
        let none = StudyAnswer { admissible: None, ..a };
        assert!(none.line().contains("none in the sweep"), "{}", none.line());
    }
}
