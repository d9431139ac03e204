//! The slenderness decision of section 5, explained (issue 18): for every alpha of the
//! sweep, which criterion binds, where and by how much; the two readings of the paper's
//! answer; and, beyond the paper, the alpha a designer would pick on a hazard curve.
//!
//! - **Criteria** (section 5): rocking overturning P_O (Eq. (7)) against as-built
//!   collapse (DS4), and rocking column damage P_C (Eq. (5), DS1 capacity) against
//!   as-built DS1, over the PGV levels. A criterion's margin is its largest excess
//!   max(P_rocking - P_asbuilt) with the PGV where it occurs and the ratio there.
//! - **Admissible** (the report's reading): both criteria hold at every PGV.
//! - **Paper reading** (the wording of section 5): the lower end is the smallest alpha at
//!   which overturning falls below as-built collapse at every PGV; the upper end is the
//!   alpha at which the rocking column-damage probability P_C is smallest over alpha
//!   (P_C averaged over the PGV levels, which are log-spaced, i.e. over ln PGV). The
//!   range is [lower, upper] when lower <= upper, else none.
//! - **Risk-optimal alpha**: the admissible alpha that minimises the mean annual
//!   frequency of losing the bridge (overturning for rocking), reported when at that
//!   alpha rocking is lost less often than the as-built column reaches DS4; otherwise
//!   none. An optimum is only ever offered inside the admissible range (issue 42): with
//!   no admissible alpha there is none. [`DesignDecision::least_overturning_alpha`]
//!   keeps the unconstrained minimum, as a diagnostic.
//! - **Cost-optimal alpha**: the admissible alpha that minimises the expected annual
//!   repair-cost ratio with the HAZUS bridge repair-cost ratios ([`HAZUS_REPAIR_COST_RATIOS`]):
//!   as built, sum_k RCR_k (P(DS_k) - P(DS_k+1)); rocking, 1.0 P_O + RCR_slight
//!   ((P_C - P_O) + (P_I - P_O)): overturning is complete damage, column damage and
//!   impact (footing) damage without overturning are slight repairs each.
//!
//! Rates integrate the curves over the hazard curve's rate decrements with 8 sub-points
//! per hazard segment in ln IM ([`HazardCurve::integration_points_with`]).
//!
//! **Tolerance and the range of the data** ([`DecisionRule`], issue 39). A criterion
//! fails only where its excess P_rocking - P_as-built is larger than a stated absolute
//! tolerance, and only at PGV levels within the range of the data the curves were
//! fitted to. The default tolerance, 0.01 ([`DEFAULT_DECISION_TOLERANCE`]), is the
//! binomial standard error of an observed share near 1 % from 100 records
//! (sqrt(0.01 x 0.99 / 100) = 0.00995): an excess below it is below what a study of
//! that size can observe at any stripe, and the curves' tails that cross there (two
//! lognormals at PGV 0.02-0.05 m/s, 1e-5 to 4e-4 apart, where no case was observed)
//! are an artefact of the curves' forms, not a finding. The sweep's spacing is the
//! resolution of each end ([`DesignDecision::alpha_step_rad`]); [`RangeEnds`] says,
//! for each end, the alpha beyond it and the criterion, level and margin that fail
//! there.

use crate::capacity::Capacities;
use crate::curves::{
    AdmissibleRange, CurvePoint, DesignPoint, Method, SampleCase, common_normals, fragility_curves_with,
};
use crate::error::{FragilityError, Result};
use crate::models::ModelSet;
use crate::risk::HazardCurve;

/// HAZUS-MH bridge repair-cost (damage) ratios, best estimates, for slight, moderate,
/// extensive and complete damage (FEMA, HAZUS-MH MR4 Earthquake Model Technical Manual,
/// Table 7.11): 0.03, 0.08, 0.25 and 1.0 (complete: replacement).
pub const HAZUS_REPAIR_COST_RATIOS: [f64; 4] = [0.03, 0.08, 0.25, 1.0];

/// Sub-points per hazard segment of the decision's rate integrals.
pub const DECISION_HAZARD_SUBPOINTS: usize = 8;

/// The default tolerance of a criterion, absolute probability (module docs).
pub const DEFAULT_DECISION_TOLERANCE: f64 = 0.01;

/// How the criteria are read (module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DecisionRule {
    /// A criterion fails only where P_rocking - P_as-built exceeds this (absolute
    /// probability, in [0, 1)).
    pub tolerance: f64,
    /// The IM range of the data, (from, to) in the unit of the levels (PGV: m/s): the
    /// criteria are read only at levels within it; None: at every level.
    pub data_range: Option<(f64, f64)>,
}

impl Default for DecisionRule {
    /// [`DEFAULT_DECISION_TOLERANCE`], every level.
    fn default() -> Self {
        DecisionRule { tolerance: DEFAULT_DECISION_TOLERANCE, data_range: None }
    }
}

impl DecisionRule {
    /// The default tolerance within `data_range`.
    pub fn within(data_range: (f64, f64)) -> DecisionRule {
        DecisionRule { data_range: Some(data_range), ..Default::default() }
    }

    /// Checks the tolerance and the range.
    pub fn validate(&self) -> Result<()> {
        if !(self.tolerance.is_finite() && (0.0..1.0).contains(&self.tolerance)) {
            return Err(FragilityError::Invalid {
                what: "decision tolerance",
                value: self.tolerance,
                reason: "must lie in [0, 1)",
            });
        }
        if let Some((lo, hi)) = self.data_range
            && !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi >= lo)
        {
            return Err(FragilityError::Invalid {
                what: "decision data range (from)",
                value: lo,
                reason: "the range must be finite, positive and increasing",
            });
        }
        Ok(())
    }

    /// The levels of `pgvs` within the data range (a relative 1e-9 of slack at its
    /// ends); an error naming the range when none is.
    pub fn levels(&self, pgvs: &[f64]) -> Result<Vec<f64>> {
        self.validate()?;
        let Some((lo, hi)) = self.data_range else { return Ok(pgvs.to_vec()) };
        let v: Vec<f64> = pgvs.iter().copied().filter(|&x| x >= lo * (1.0 - 1e-9) && x <= hi * (1.0 + 1e-9)).collect();
        if v.is_empty() {
            return Err(FragilityError::Invalid {
                what: "decision levels",
                value: pgvs.first().copied().unwrap_or(f64::NAN),
                reason: "no level lies within the range of the data",
            });
        }
        Ok(v)
    }

    /// Whether an excess fails the criterion.
    pub fn fails(&self, excess: f64) -> bool {
        excess > self.tolerance
    }
}

/// What sets one end of an admissible range.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RangeEnd {
    /// The end, rad.
    pub alpha_rad: f64,
    /// The first alpha of the sweep beyond it (None: the end of the sweep).
    pub beyond_rad: Option<f64>,
    /// What fails there: `overturning`, `column damage`, `both`, or `end of the sweep`.
    pub criterion: String,
    /// The failing criterion's margin there (the larger excess when both fail).
    pub margin: Option<Margin>,
}

/// What sets each end of an admissible range.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RangeEnds {
    /// The smallest admissible alpha and the alpha below it.
    pub lower: RangeEnd,
    /// The largest admissible alpha and the alpha above it.
    pub upper: RangeEnd,
}

/// One criterion at one alpha.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Margin {
    /// Largest excess max over PGV of (rocking - as-built); <= 0: the criterion holds.
    pub max_excess: f64,
    /// PGV of the largest excess, m/s.
    pub pgv_m_s: f64,
    /// The rocking probability there.
    pub rocking: f64,
    /// The as-built probability there.
    pub asbuilt: f64,
}

impl Margin {
    /// rocking / as-built at the PGV of the largest excess (None when as-built is 0).
    pub fn ratio(&self) -> Option<f64> {
        (self.asbuilt > 0.0).then(|| self.rocking / self.asbuilt)
    }

    /// Overturning P_O against as-built DS4 along `curve`.
    pub fn overturn(curve: &[CurvePoint]) -> Margin {
        Margin::of(curve, |p| p.p_overturn, |p| p.asbuilt[3])
    }

    /// Column damage P_C against as-built DS1 along `curve`.
    pub fn column(curve: &[CurvePoint]) -> Margin {
        Margin::of(curve, |p| p.p_column, |p| p.asbuilt[0])
    }

    fn of(curve: &[CurvePoint], rocking: fn(&CurvePoint) -> f64, asbuilt: fn(&CurvePoint) -> f64) -> Margin {
        let mut best = Margin { max_excess: f64::NEG_INFINITY, pgv_m_s: f64::NAN, rocking: 0.0, asbuilt: 0.0 };
        for p in curve {
            let (r, a) = (rocking(p), asbuilt(p));
            if r - a > best.max_excess {
                best = Margin { max_excess: r - a, pgv_m_s: p.pgv_m_s, rocking: r, asbuilt: a };
            }
        }
        best
    }
}

/// One alpha of the decision sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AlphaDecision {
    /// Slenderness, rad.
    pub alpha_rad: f64,
    /// Overturning against as-built DS4.
    pub overturn: Margin,
    /// Column damage against as-built DS1.
    pub column: Margin,
    /// `neither`, `overturning`, `column damage` or `both`: the criteria that fail.
    pub binding: String,
    /// P_C averaged over the PGV levels.
    pub mean_p_column: f64,
    /// Mean annual frequency of overturning, 1/yr.
    pub overturn_rate: f64,
    /// Mean annual frequency of as-built DS4, 1/yr.
    pub asbuilt_ds4_rate: f64,
    /// Expected annual repair-cost ratio of the rocking bridge, 1/yr.
    pub rocking_cost: f64,
    /// Expected annual repair-cost ratio of the as-built bridge, 1/yr.
    pub asbuilt_cost: f64,
}

/// The decision of one model set and route.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DesignDecision {
    /// The sweep.
    pub rows: Vec<AlphaDecision>,
    /// Both criteria at every PGV: (smallest, largest) admissible alpha.
    #[serde(with = "crate::curves::named_range")]
    pub admissible: AdmissibleRange,
    /// The smallest alpha at which overturning is below as-built DS4 at every PGV
    /// (within the tolerance), rad: the lower end of the paper's reading.
    pub overturning_holds_from_rad: Option<f64>,
    /// The alpha of the smallest mean P_C over the sweep, rad: the upper end of the
    /// paper's reading when it is not below the lower end (it may be; then there is no
    /// reading).
    pub least_column_damage_rad: Option<f64>,
    /// The paper's reading of section 5 (module docs): [overturning_holds_from_rad,
    /// least_column_damage_rad] when the first is not above the second, else none.
    #[serde(with = "crate::curves::named_range")]
    pub paper_reading: AdmissibleRange,
    /// The admissible alpha of the least overturning rate (when rocking is then lost
    /// less often than the as-built column reaches DS4); None without an admissible alpha.
    pub risk_optimal_alpha: Option<f64>,
    /// The alpha of the least overturning rate over the whole sweep, admissible or not
    /// (a diagnostic, never offered as a design).
    pub least_overturning_alpha: f64,
    /// The admissible alpha of the least expected repair cost; None without an
    /// admissible alpha.
    pub cost_optimal_alpha: Option<f64>,
    /// Rocking at the cost-optimal alpha costs less a year than the as-built bridge
    /// (false without one).
    pub rocking_cheaper: bool,
    /// The rule the criteria were read with.
    pub rule: DecisionRule,
    /// The first and last level the criteria were read at.
    pub levels_read: (f64, f64),
    /// The largest spacing of the alpha sweep, rad: the resolution of each end.
    pub alpha_step_rad: f64,
    /// What sets each end of the admissible range (None without one).
    pub ends: Option<RangeEnds>,
}

/// What each key of a decision's JSON (`decision.json`, `design --json`, the study's
/// `decision`) means, written into the JSON beside the values (issue 42: every key is
/// defined where it is printed). All alphas in rad.
pub const DECISION_KEY_DEFINITIONS: &[(&str, &str)] = &[
    (
        "admissible",
        "[smallest, largest] alpha at which both criteria of section 5 hold at every PGV level read \
         (overturning P_O against as-built DS4, rocking column damage P_C against as-built DS1, each within \
         the tolerance); null when no alpha is admissible. This is the answer.",
    ),
    (
        "paper_reading",
        "The wording of section 5: [overturning_holds_from_rad, least_column_damage_rad] when the first is not \
         above the second, else null. A comparison with the paper, not the answer.",
    ),
    (
        "overturning_holds_from_rad",
        "The smallest alpha at which P_O is below as-built DS4 at every level read (within the tolerance).",
    ),
    (
        "least_column_damage_rad",
        "The alpha of the smallest mean P_C over the sweep, admissible or not; it may lie below \
         overturning_holds_from_rad, and then paper_reading is null.",
    ),
    (
        "risk_optimal_alpha",
        "The admissible alpha of the least mean annual rate of overturning on the example hazard curve, when \
         rocking is then lost less often than the as-built column reaches DS4; null otherwise or without an \
         admissible alpha.",
    ),
    (
        "least_overturning_alpha",
        "The alpha of the least overturning rate over the whole sweep, admissible or not: a diagnostic, not a design.",
    ),
    (
        "cost_optimal_alpha",
        "The admissible alpha of the least expected annual repair-cost ratio (HAZUS-MH repair-cost ratios); null \
         without an admissible alpha.",
    ),
    ("rocking_cheaper", "At cost_optimal_alpha rocking costs less a year than the as-built bridge."),
    ("tolerance", "The absolute excess of probability a criterion may have before it fails."),
];

/// The three numbers of `summary.json`'s `design_answer` for one model set (radians).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DesignAnswer {
    /// [lo, hi] or null.
    pub admissible: AdmissibleRange,
    /// [lo, hi] or null.
    pub paper_reading: AdmissibleRange,
    /// Value or null.
    pub risk_optimal_alpha: Option<f64>,
}

impl DesignDecision {
    /// The answer of `summary.json`.
    pub fn answer(&self) -> DesignAnswer {
        DesignAnswer {
            admissible: self.admissible,
            paper_reading: self.paper_reading,
            risk_optimal_alpha: self.risk_optimal_alpha,
        }
    }
}

/// Expected repair-cost ratio given the curve point (module docs): (rocking, as built).
pub fn repair_cost_ratios(p: &CurvePoint) -> (f64, f64) {
    let r = HAZUS_REPAIR_COST_RATIOS;
    let rock =
        r[3] * p.p_overturn + r[0] * ((p.p_column - p.p_overturn).max(0.0) + (p.p_impact - p.p_overturn).max(0.0));
    let a = p.asbuilt;
    let asb = (0..4).map(|k| r[k] * (a[k] - if k < 3 { a[k + 1] } else { 0.0 }).max(0.0)).sum();
    (rock, asb)
}

/// The curves of a decision route: curve points of a case at the given PGVs.
pub type CurveFn<'a> = dyn Fn(&SampleCase, &[f64]) -> Result<Vec<CurvePoint>> + Sync + 'a;

/// The failing criteria's name: `neither`, `overturning`, `column damage` or `both`.
pub fn binding_name(overturn_fails: bool, column_fails: bool) -> &'static str {
    match (overturn_fails, column_fails) {
        (false, false) => "neither",
        (true, false) => "overturning",
        (false, true) => "column damage",
        (true, true) => "both",
    }
}

/// The decision over `alphas` (module docs) for the bridge `case` (its alpha replaced),
/// the criteria over the levels of `pgvs` within `rule`'s data range and with its
/// tolerance, the rates on `hazard`, with `curves` giving the route's probabilities.
pub fn decide(
    curves: &CurveFn,
    case: &SampleCase,
    alphas: &[f64],
    pgvs: &[f64],
    hazard: &HazardCurve,
    rule: &DecisionRule,
) -> Result<DesignDecision> {
    let pgvs = rule.levels(pgvs)?;
    let (pts, w) = hazard.integration_points_with(DECISION_HAZARD_SUBPOINTS);
    let mut rows = Vec::with_capacity(alphas.len());
    for &a in alphas {
        let c = SampleCase { alpha_rad: a, ..*case };
        let curve = curves(&c, &pgvs)?;
        let (overturn, column) = (Margin::overturn(&curve), Margin::column(&curve));
        let binding = binding_name(rule.fails(overturn.max_excess), rule.fails(column.max_excess));
        let mean_p_column = curve.iter().map(|p| p.p_column).sum::<f64>() / curve.len().max(1) as f64;
        let hz = curves(&c, &pts)?;
        let sum = |f: &dyn Fn(&CurvePoint) -> f64| hz.iter().zip(&w).map(|(p, w)| w * f(p)).sum::<f64>();
        rows.push(AlphaDecision {
            alpha_rad: a,
            overturn,
            column,
            binding: binding.to_string(),
            mean_p_column,
            overturn_rate: sum(&|p| p.p_overturn),
            asbuilt_ds4_rate: sum(&|p| p.asbuilt[3]),
            rocking_cost: sum(&|p| repair_cost_ratios(p).0),
            asbuilt_cost: sum(&|p| repair_cost_ratios(p).1),
        });
    }
    Ok(summarise(rows, *rule, (pgvs[0], pgvs[pgvs.len() - 1])))
}

fn argmin<'a>(
    rows: impl IntoIterator<Item = &'a AlphaDecision>,
    f: impl Fn(&AlphaDecision) -> f64,
) -> Option<&'a AlphaDecision> {
    rows.into_iter().fold(None, |best: Option<&AlphaDecision>, r| match best {
        Some(b) if f(b) <= f(r) => Some(b),
        _ => Some(r),
    })
}

/// What sets one end: the row beyond it (None at the end of the sweep).
fn range_end(end: &AlphaDecision, beyond: Option<&AlphaDecision>) -> RangeEnd {
    let Some(b) = beyond else {
        return RangeEnd {
            alpha_rad: end.alpha_rad,
            beyond_rad: None,
            criterion: "end of the sweep".to_string(),
            margin: None,
        };
    };
    let margin = match b.binding.as_str() {
        "overturning" => Some(b.overturn),
        "column damage" => Some(b.column),
        "both" => Some(if b.overturn.max_excess >= b.column.max_excess { b.overturn } else { b.column }),
        _ => None,
    };
    RangeEnd { alpha_rad: end.alpha_rad, beyond_rad: Some(b.alpha_rad), criterion: b.binding.clone(), margin }
}

/// The readings of a sweep (module docs) whose bindings were read with `rule` at the
/// levels from `levels_read.0` to `levels_read.1`.
pub fn summarise(rows: Vec<AlphaDecision>, rule: DecisionRule, levels_read: (f64, f64)) -> DesignDecision {
    let ok: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].binding == "neither").collect();
    let admissible = (!ok.is_empty()).then(|| (rows[ok[0]].alpha_rad, rows[ok[ok.len() - 1]].alpha_rad));
    let ends = (!ok.is_empty()).then(|| {
        let (lo, hi) = (ok[0], ok[ok.len() - 1]);
        RangeEnds {
            lower: range_end(&rows[lo], lo.checked_sub(1).map(|i| &rows[i])),
            upper: range_end(&rows[hi], rows.get(hi + 1)),
        }
    });
    let alpha_step_rad = rows.windows(2).map(|p| (p[1].alpha_rad - p[0].alpha_rad).abs()).fold(0.0, f64::max);
    let overturning_holds_from_rad = rows.iter().find(|r| !rule.fails(r.overturn.max_excess)).map(|r| r.alpha_rad);
    let least_column_damage_rad = argmin(&rows, |r| r.mean_p_column).map(|r| r.alpha_rad);
    let paper_reading = match (overturning_holds_from_rad, least_column_damage_rad) {
        (Some(lo), Some(hi)) if lo <= hi => Some((lo, hi)),
        _ => None,
    };
    let least = argmin(&rows, |r| r.overturn_rate);
    // The optima only among the admissible alphas (module docs).
    let risk = argmin(ok.iter().map(|&i| &rows[i]), |r| r.overturn_rate);
    let risk_optimal_alpha = risk.filter(|r| r.overturn_rate < r.asbuilt_ds4_rate).map(|r| r.alpha_rad);
    let cost = argmin(ok.iter().map(|&i| &rows[i]), |r| r.rocking_cost);
    DesignDecision {
        admissible,
        overturning_holds_from_rad,
        least_column_damage_rad,
        paper_reading,
        risk_optimal_alpha,
        least_overturning_alpha: least.map(|r| r.alpha_rad).unwrap_or(f64::NAN),
        cost_optimal_alpha: cost.map(|r| r.alpha_rad),
        rocking_cheaper: cost.is_some_and(|r| r.rocking_cost < r.asbuilt_cost),
        rule,
        levels_read,
        alpha_step_rad,
        ends,
        rows,
    }
}

/// The slenderness design of section 5: for each alpha, whether rocking overturning P_O
/// stays below the as-built DS4 probability and rocking column damage P_C below the
/// as-built DS1 probability, within `rule`'s tolerance, at every PGV of `pgvs` within
/// its data range (with Monte Carlo the tolerance is at least 1e-3, which absorbs the
/// noise where both are near 0 or 1). Returns the sweep and the admissible range
/// (smallest and largest admissible alpha), if any.
pub fn alpha_sweep(
    models: &ModelSet,
    caps: &Capacities,
    case: &SampleCase,
    alphas: &[f64],
    pgvs: &[f64],
    method: Method,
    rule: &DecisionRule,
) -> Result<(Vec<DesignPoint>, AdmissibleRange)> {
    let pgvs = &rule.levels(pgvs)?;
    let tol = match method {
        Method::ClosedForm => rule.tolerance,
        Method::MonteCarlo { .. } => rule.tolerance.max(1e-3),
    };
    let mut pts = Vec::with_capacity(alphas.len());
    let cache = common_normals(method);
    for &a in alphas {
        let c = SampleCase { alpha_rad: a, ..*case };
        let curve = fragility_curves_with(models, caps, &c, pgvs, method, cache.as_ref())?;
        let mo = Margin::overturn(&curve).max_excess;
        let mc = Margin::column(&curve).max_excess;
        pts.push(DesignPoint {
            alpha_rad: a,
            max_overturn_excess: mo,
            max_column_excess: mc,
            admissible: mo <= tol && mc <= tol,
        });
    }
    let adm: Vec<f64> = pts.iter().filter(|p| p.admissible).map(|p| p.alpha_rad).collect();
    let range = if adm.is_empty() { None } else { Some((adm[0], adm[adm.len() - 1])) };
    Ok((pts, range))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(p_o: f64, p_c: f64, p_i: f64, a: [f64; 4]) -> CurvePoint {
        CurvePoint {
            pgv_m_s: 1.0,
            p_uplift: 0.0,
            p_overturn_given_uplift: 0.0,
            p_cd_fc: 0.0,
            p_cd_r: 0.0,
            p_id_r: 0.0,
            p_column: p_c,
            p_impact: p_i,
            p_overturn: p_o,
            asbuilt: a,
        }
    }

    #[test]
    fn increasing_medians_by_hand() {
        // DS2 below DS1 and DS4 below DS3: DS3 first takes DS4's less 1e-6, then DS1
        // takes DS2's (which did not move).
        let mut s = [(0.5, 0.4), (0.4, 0.6), (0.9, 0.3), (0.8, 0.5)];
        let c = crate::curves::increasing_medians(&mut s);
        assert_eq!(c, vec![(2, 0.9, 0.8 * (1.0 - 1e-6)), (0, 0.5, 0.4 * (1.0 - 1e-6))]);
        assert!(s.windows(2).all(|w| w[1].0 > w[0].0));
        assert_eq!(s.map(|x| x.1), [0.4, 0.6, 0.3, 0.5], "betas untouched");
    }

    #[test]
    fn repair_costs_by_hand() {
        // As built: 0.03 (0.9 - 0.5) + 0.08 (0.5 - 0.2) + 0.25 (0.2 - 0.1) + 1.0 (0.1).
        let p = point(0.05, 0.3, 0.2, [0.9, 0.5, 0.2, 0.1]);
        let (r, a) = repair_cost_ratios(&p);
        assert!((a - (0.012 + 0.024 + 0.025 + 0.1)).abs() < 1e-15, "{a}");
        // Rocking: 1.0 (0.05) + 0.03 ((0.3 - 0.05) + (0.2 - 0.05)).
        assert!((r - (0.05 + 0.03 * 0.4)).abs() < 1e-15, "{r}");
    }

    /// Criteria read with no tolerance at every level.
    const EXACT: DecisionRule = DecisionRule { tolerance: 0.0, data_range: None };

    fn row(alpha: f64, o: f64, c: f64, mean_pc: f64, rate_o: f64, rate4: f64, cost: f64) -> AlphaDecision {
        let m = |x: f64| Margin { max_excess: x, pgv_m_s: 1.0, rocking: 0.0, asbuilt: 0.0 };
        AlphaDecision {
            alpha_rad: alpha,
            overturn: m(o),
            column: m(c),
            binding: match (o > 0.0, c > 0.0) {
                (false, false) => "neither",
                (true, false) => "overturning",
                (false, true) => "column damage",
                (true, true) => "both",
            }
            .into(),
            mean_p_column: mean_pc,
            overturn_rate: rate_o,
            asbuilt_ds4_rate: rate4,
            rocking_cost: cost,
            asbuilt_cost: 0.5,
        }
    }

    #[test]
    fn readings_of_a_hand_made_sweep() {
        // Overturning holds from alpha 0.2 on, column damage only at 0.2 and 0.25; P_C is
        // least at 0.3; overturning rate falls with alpha, below the as-built DS4 rate of
        // 1e-3 from 0.25 on; cost least at 0.25.
        let rows = vec![
            row(0.1, 0.2, 0.1, 0.5, 1e-2, 1e-3, 0.9),
            row(0.15, 0.05, 0.0, 0.4, 5e-3, 1e-3, 0.7),
            row(0.2, -0.01, -0.02, 0.3, 2e-3, 1e-3, 0.6),
            row(0.25, -0.02, -0.01, 0.25, 8e-4, 1e-3, 0.4),
            row(0.3, -0.03, 0.02, 0.2, 5e-4, 1e-3, 0.45),
        ];
        let d = summarise(rows, EXACT, (1.0, 1.0));
        assert_eq!(d.admissible, Some((0.2, 0.25)));
        assert_eq!(d.overturning_holds_from_rad, Some(0.2));
        assert_eq!(d.least_column_damage_rad, Some(0.3));
        assert_eq!(d.paper_reading, Some((0.2, 0.3)));
        // The optima among the admissible alphas only: the least overturning rate over
        // the sweep is at 0.3 (column damage fails there), the admissible one at 0.25.
        assert_eq!(d.least_overturning_alpha, 0.3);
        assert_eq!(d.risk_optimal_alpha, Some(0.25));
        assert_eq!(d.cost_optimal_alpha, Some(0.25));
        assert!(d.rocking_cheaper);
        // A sweep where overturning never falls below: no lower end, no reading.
        let d = summarise(
            vec![row(0.1, 0.2, -0.1, 0.5, 1e-2, 1e-3, 0.9), row(0.2, 0.1, -0.1, 0.4, 5e-3, 1e-3, 0.8)],
            EXACT,
            (1.0, 1.0),
        );
        assert_eq!(
            (d.admissible, d.overturning_holds_from_rad, d.paper_reading, d.risk_optimal_alpha),
            (None, None, None, None)
        );
        // No admissible alpha, so no optimum is offered; the diagnostic minimum stays.
        assert_eq!(d.cost_optimal_alpha, None);
        assert_eq!(d.least_overturning_alpha, 0.2);
        assert!(!d.rocking_cheaper);
    }

    /// Curves designed by hand: P_O = PGV (0.3 - alpha), P_C = PGV alpha, P_I = P_O,
    /// as built P(DS1..DS4) = PGV (0.25, 0.2, 0.15, 0.1). So overturning exceeds DS4 for
    /// alpha < 0.2 (largest at the largest PGV), column damage exceeds DS1 for
    /// alpha > 0.25, and alpha in [0.2, 0.25] is admissible.
    fn hand_curves(case: &SampleCase, pgvs: &[f64]) -> Result<Vec<CurvePoint>> {
        let a = case.alpha_rad;
        Ok(pgvs
            .iter()
            .map(|&v| CurvePoint {
                pgv_m_s: v,
                ..point(v * (0.3 - a), v * a, v * (0.3 - a), [0.25 * v, 0.2 * v, 0.15 * v, 0.1 * v])
            })
            .collect())
    }

    #[test]
    fn decide_on_hand_designed_curves() {
        let hazard = HazardCurve::example();
        let alphas = [0.1, 0.15, 0.22, 0.24, 0.3];
        let d = decide(&hand_curves, &SampleCase::default(), &alphas, &[0.5, 1.0], &hazard, &EXACT).unwrap();
        let binding: Vec<&str> = d.rows.iter().map(|r| r.binding.as_str()).collect();
        assert_eq!(binding, ["overturning", "overturning", "neither", "neither", "column damage"]);
        assert_eq!(d.admissible, Some((0.22, 0.24)));
        // alpha 0.1: overturning's largest excess 1.0 (0.2 - 0.1) at PGV 1, P_O / DS4 = 2.
        let r0 = &d.rows[0];
        assert!((r0.overturn.max_excess - 0.1).abs() < 1e-15 && r0.overturn.pgv_m_s == 1.0);
        assert!((r0.overturn.ratio().unwrap() - 2.0).abs() < 1e-14);
        // Column damage below DS1: its largest (least negative) excess at PGV 0.5.
        assert!((r0.column.max_excess - 0.5 * (0.1 - 0.25)).abs() < 1e-15 && r0.column.pgv_m_s == 0.5);
        // alpha 0.3: column damage 1.0 (0.3 - 0.25) at PGV 1, P_C / DS1 = 1.2.
        let r4 = &d.rows[4];
        assert!((r4.column.max_excess - 0.05).abs() < 1e-15 && (r4.column.ratio().unwrap() - 1.2).abs() < 1e-14);
        for (r, &a) in d.rows.iter().zip(&alphas) {
            assert_eq!(r.alpha_rad, a);
            assert!((r.mean_p_column - 0.75 * a).abs() < 1e-15, "{}", r.mean_p_column);
        }
        // Rates: the hazard integral of PGV, E, times the slopes.
        let (pts, w) = hazard.integration_points_with(DECISION_HAZARD_SUBPOINTS);
        let e: f64 = pts.iter().zip(&w).map(|(x, w)| x * w).sum();
        for (r, &a) in d.rows.iter().zip(&alphas) {
            assert!((r.overturn_rate - e * (0.3 - a)).abs() < 1e-12 * e, "{} vs {}", r.overturn_rate, e * (0.3 - a));
            assert!((r.asbuilt_ds4_rate / (e * 0.1) - 1.0).abs() < 1e-12);
        }
        // The readings: overturning first holds at 0.22; the least mean P_C is at 0.1,
        // below it, so the paper's reading (lower end <= upper end) has no range here;
        // the least overturning rate at the widest footing, below the as-built DS4 rate.
        assert_eq!(
            (d.overturning_holds_from_rad, d.least_column_damage_rad, d.paper_reading),
            (Some(0.22), Some(0.1), None)
        );
        // The least rate over the sweep at the widest footing (column damage fails
        // there); the risk-optimal alpha is the admissible one of least rate, 0.24.
        assert_eq!((d.least_overturning_alpha, d.risk_optimal_alpha), (0.3, Some(0.24)));
    }

    #[test]
    fn tolerance_data_range_and_the_ends_of_the_range() {
        // The hand curves: P_O - P_DS4 = PGV (0.2 - alpha), P_C - P_DS1 = PGV (alpha - 0.25).
        let hazard = HazardCurve::example();
        let alphas = [0.17, 0.19, 0.22, 0.24, 0.26, 0.28];
        // Exactly: 0.22-0.24 admissible; 0.19 fails on overturning by 0.01 at PGV 1, 0.26
        // on column damage by 0.01 at PGV 1.
        let d = decide(&hand_curves, &SampleCase::default(), &alphas, &[0.5, 1.0], &hazard, &EXACT).unwrap();
        assert_eq!(d.admissible, Some((0.22, 0.24)));
        let e = d.ends.as_ref().unwrap();
        assert_eq!(
            (e.lower.alpha_rad, e.lower.beyond_rad, e.lower.criterion.as_str()),
            (0.22, Some(0.19), "overturning")
        );
        let m = e.lower.margin.unwrap();
        assert!((m.max_excess - 0.01).abs() < 1e-12 && m.pgv_m_s == 1.0, "{m:?}");
        assert_eq!(
            (e.upper.alpha_rad, e.upper.beyond_rad, e.upper.criterion.as_str()),
            (0.24, Some(0.26), "column damage")
        );
        assert!((e.upper.margin.unwrap().max_excess - 0.01).abs() < 1e-12);
        assert!((d.alpha_step_rad - 0.03).abs() < 1e-12 && d.levels_read == (0.5, 1.0));
        // A tolerance of 0.015 lets both excesses of 0.01 pass: 0.19-0.26; 0.17 fails by
        // 0.03 > 0.015 and 0.28 by 0.03.
        let tol = DecisionRule { tolerance: 0.015, data_range: None };
        let d = decide(&hand_curves, &SampleCase::default(), &alphas, &[0.5, 1.0], &hazard, &tol).unwrap();
        assert_eq!(d.admissible, Some((0.19, 0.26)));
        assert_eq!(d.overturning_holds_from_rad, Some(0.19));
        let e = d.ends.unwrap();
        assert_eq!((e.lower.beyond_rad, e.upper.beyond_rad), (Some(0.17), Some(0.28)));
        // Reading only PGV 0.5 (the data's range): the excesses halve, to 0.015 at 0.17
        // and 0.28, within a tolerance of 0.016, so the range reaches the sweep's ends.
        let within = DecisionRule { tolerance: 0.016, data_range: Some((0.4, 0.6)) };
        let d = decide(&hand_curves, &SampleCase::default(), &alphas, &[0.5, 1.0], &hazard, &within).unwrap();
        assert_eq!(d.levels_read, (0.5, 0.5));
        assert_eq!(d.admissible, Some((0.17, 0.28)));
        let e = d.ends.unwrap();
        assert_eq!((e.lower.beyond_rad, e.lower.criterion.as_str()), (None, "end of the sweep"));
        // No level in the range, a negative tolerance, a reversed range: errors.
        let none = DecisionRule { tolerance: 0.01, data_range: Some((3.0, 4.0)) };
        assert!(decide(&hand_curves, &SampleCase::default(), &alphas, &[0.5, 1.0], &hazard, &none).is_err());
        assert!(DecisionRule { tolerance: -0.1, data_range: None }.validate().is_err());
        assert!(DecisionRule { tolerance: f64::NAN, data_range: None }.validate().is_err());
        assert!(DecisionRule { tolerance: 0.0, data_range: Some((2.0, 1.0)) }.validate().is_err());
        assert_eq!(DecisionRule::default().tolerance, DEFAULT_DECISION_TOLERANCE);
    }

    #[test]
    fn margin_ties_and_a_zero_as_built_probability() {
        // Equal excesses at two levels: the first level is the margin's.
        let c = [
            CurvePoint { pgv_m_s: 0.5, ..point(0.75, 0.0, 0.0, [0.0, 0.0, 0.0, 0.25]) },
            CurvePoint { pgv_m_s: 1.0, ..point(0.5, 0.0, 0.0, [0.0, 0.0, 0.0, 0.0]) },
        ];
        let m = Margin::overturn(&c);
        assert_eq!((m.pgv_m_s, m.rocking, m.asbuilt), (0.5, 0.75, 0.25));
        assert_eq!(Margin { max_excess: 0.1, pgv_m_s: 1.0, rocking: 0.1, asbuilt: 0.0 }.ratio(), None);
        assert_eq!(Margin { max_excess: 0.5, pgv_m_s: 1.0, rocking: 0.75, asbuilt: 0.25 }.ratio(), Some(3.0));
    }
}
