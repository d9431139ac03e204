//! `summary.json`: the study's headline numbers, serialised from these types and read
//! back with them by `cargo xtask reproduce --check`.

use rockfrag_dynamics::ResponseClass;
use serde::{Deserialize, Serialize};

/// A map that keeps its insertion order in JSON (`{"a": .., "b": ..}`), read back in
/// the file's order.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderedMap<V>(pub Vec<(String, V)>);

impl<V> Default for OrderedMap<V> {
    fn default() -> Self {
        OrderedMap(Vec::new())
    }
}

impl<V> OrderedMap<V> {
    /// The value of `key`.
    pub fn get(&self, key: &str) -> Option<&V> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
}

impl<V: Serialize> Serialize for OrderedMap<V> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for OrderedMap<V> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Visit<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> serde::de::Visitor<'de> for Visit<V> {
            type Value = OrderedMap<V>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut a: A) -> std::result::Result<Self::Value, A::Error> {
                let mut v = Vec::new();
                while let Some((k, x)) = a.next_entry()? {
                    v.push((k, x));
                }
                Ok(OrderedMap(v))
            }
        }
        d.deserialize_map(Visit(std::marker::PhantomData))
    }
}

/// Counts of the three response classes (Fig. 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ClassCounts {
    /// Never uplifted.
    pub full_contact: usize,
    /// Uplifted, did not overturn.
    pub rocking: usize,
    /// Overturned.
    pub overturned: usize,
}

impl ClassCounts {
    /// Counts of a class column.
    pub fn of(classes: &[Option<ResponseClass>]) -> ClassCounts {
        let count = |k: ResponseClass| classes.iter().filter(|x| **x == Some(k)).count();
        ClassCounts {
            full_contact: count(ResponseClass::FullContact),
            rocking: count(ResponseClass::Rocking),
            overturned: count(ResponseClass::Overturned),
        }
    }
}

/// Class counts as in `summary.json`.
pub type Classes = ClassCounts;

/// One fitted model in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelSummary {
    /// Predictors in order.
    pub predictors: Vec<String>,
    /// [intercept, ...].
    pub coefficients: Vec<Option<f64>>,
    /// Cross-validated R^2 (OLS).
    pub cv_r2: Option<f64>,
    /// Cross-validated accuracy and recall (logistic).
    pub cv_accuracy_recall: Option<(Option<f64>, Option<f64>)>,
    /// Residual variance (OLS).
    pub residual_variance: Option<f64>,
}

/// Balance point of the P(O|U) minority weight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Balance {
    /// Factor of n0 / n1.
    pub factor: Option<f64>,
    /// CV accuracy.
    pub accuracy: Option<f64>,
    /// CV recall.
    pub recall: Option<f64>,
}

/// A model the study could not fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NotFitted {
    /// Model key.
    pub model: String,
    /// Why.
    pub reason: String,
}

/// One impact rule in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleSummary {
    /// Classes.
    pub classes: Classes,
    /// Impacts over all cases.
    pub impacts: f64,
    /// Chatter sequences ended at their accumulation point.
    pub truncated_sequences: f64,
}

/// One model set's answer to the design question (radians; null: none). The PSDM
/// route, as the paper's (`rockfrag_fragility::decision`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnswerSummary {
    /// Both criteria over the whole PGV range.
    pub admissible: Option<[f64; 2]>,
    /// The paper's wording in section 5.
    pub paper_reading: Option<[f64; 2]>,
    /// The alpha of the least overturning rate on the example hazard curve, when rocking
    /// is then lost less often than the as-built column reaches DS4.
    pub risk_optimal_alpha: Option<f64>,
}

/// The as-built column in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AsBuiltSummary {
    /// `fibre` or `sdof`.
    pub model: String,
    /// Cases past the median capacity of DS1-DS4.
    pub past_ds: [usize; 4],
    /// Collapsed cases.
    pub collapsed: usize,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The study's one answer: the trusted route's (`analysis::answer`); first, so that
    /// `summary.json` leads with it.
    #[serde(default)]
    pub answer: Option<super::answer::StudyAnswer>,
    /// Classes under the main rule.
    pub classes: Classes,
    /// Rows whose analyses failed.
    pub failed: usize,
    /// The paper's forms refitted.
    pub paper_form: OrderedMap<ModelSummary>,
    /// Stepwise models.
    pub stepwise: OrderedMap<ModelSummary>,
    /// Balance point of P(O|U).
    pub balance: Option<Balance>,
    /// Models not fitted.
    pub not_fitted: Vec<NotFitted>,
    /// Admissible alpha range of every model set, rad (null: none).
    pub admissible_alpha: OrderedMap<Option<[f64; 2]>>,
    /// Every rule run.
    pub impact_rules: OrderedMap<RuleSummary>,
    /// The main rule.
    pub impact_rule: String,
    /// Every model set's answer (PSDM route).
    #[serde(default)]
    pub design_answer: OrderedMap<AnswerSummary>,
    /// Every as-built model run (the study's first).
    #[serde(default)]
    pub asbuilt: Vec<AsBuiltSummary>,
    /// The Fig. 21 bridge's answer by direct multiple-stripe simulation (null when the
    /// configuration runs no direct check).
    #[serde(default)]
    pub design_answer_direct: Option<AnswerSummary>,
    /// Rocking / as-built column drift over the full-contact cases: 10, 50, 90 %.
    #[serde(default)]
    pub full_contact_drift_ratio: Option<[f64; 3]>,
    /// The same against the calibrated SDOF as-built column (1 to solver tolerance with
    /// the hysteretic rocking column), where the study runs it.
    #[serde(default)]
    pub full_contact_drift_ratio_sdof: Option<[f64; 3]>,
    /// The rocking column's sensitivity rows, the study's own first (`crate::sensitivity`;
    /// empty without `column_sensitivity`).
    #[serde(default)]
    pub rocking_columns: Vec<ColumnRow>,
    /// The held-out validation (null when the configuration runs none).
    #[serde(default)]
    pub validation: Option<ValidationSummary>,
    /// Classes of the training cases where the decision is made (null without them).
    #[serde(default)]
    pub decision_cases: Option<ClassCounts>,
}

/// The held-out validation in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValidationSummary {
    /// Held-out bridges.
    pub bridges: usize,
    /// `surrogate` or `direct simulation`: the route of the study's answer.
    pub trusted_route: String,
    /// Per model set: bridges within the targets, largest mean and max |difference| of
    /// P_O, P_C and DS4, largest reliability-bin gap, passes.
    pub sets: OrderedMap<SetSummary>,
}

/// One model set's validation in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetSummary {
    /// Bridges within the targets.
    pub bridges_passing: usize,
    /// Largest mean |difference| (P_O, P_C, DS4).
    pub worst_mean: [Option<f64>; 3],
    /// Largest |difference| (P_O, P_C, DS4).
    pub worst_max: [Option<f64>; 3],
    /// Largest counted reliability-bin gap.
    pub worst_bin_gap: Option<f64>,
    /// Passes.
    pub passes: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ordered map keeps the file's key order both ways, and a summary survives a
    /// round trip through JSON (missing numbers as null).
    #[test]
    fn ordered_maps_and_summaries_round_trip() {
        let m = OrderedMap(vec![("zeta".to_string(), 1.0), ("alpha".to_string(), 2.0)]);
        let t = serde_json::to_string(&m).unwrap();
        assert_eq!(t, r#"{"zeta":1.0,"alpha":2.0}"#);
        let back: OrderedMap<f64> = serde_json::from_str(&t).unwrap();
        assert_eq!(back, m);
        assert_eq!(back.get("alpha"), Some(&2.0));
        let s = Summary {
            classes: Classes { full_contact: 1, rocking: 2, overturned: 3 },
            failed: 0,
            paper_form: OrderedMap(vec![(
                "p_uplift".into(),
                ModelSummary {
                    predictors: vec!["ln_pgv_over_g_tan_a".into()],
                    coefficients: vec![Some(8.5), None],
                    cv_r2: None,
                    cv_accuracy_recall: Some((Some(0.9), None)),
                    residual_variance: None,
                },
            )]),
            stepwise: OrderedMap::default(),
            balance: None,
            not_fitted: vec![NotFitted { model: "drift_rocking".into(), reason: "too few".into() }],
            admissible_alpha: OrderedMap(vec![("paper".into(), Some([0.2, 0.3])), ("other".into(), None)]),
            impact_rules: OrderedMap::default(),
            impact_rule: "contact".into(),
            design_answer: OrderedMap(vec![(
                "paper".into(),
                AnswerSummary { admissible: None, paper_reading: Some([0.1, 0.2]), risk_optimal_alpha: Some(0.39) },
            )]),
            asbuilt: vec![AsBuiltSummary { model: "fibre".into(), past_ds: [4, 3, 2, 1], collapsed: 1 }],
            design_answer_direct: Some(AnswerSummary {
                admissible: Some([0.22, 0.31]),
                paper_reading: None,
                risk_optimal_alpha: None,
            }),
            full_contact_drift_ratio: Some([0.7, 0.94, 1.06]),
            full_contact_drift_ratio_sdof: Some([1.0, 1.0, 1.0]),
            rocking_columns: Vec::new(),
            validation: None,
            decision_cases: None,
            answer: None,
        };
        let text = serde_json::to_string_pretty(&s).unwrap();
        assert!(text.contains("\"paper_reading\": [\n        0.1,\n        0.2\n      ]"), "{text}");
        assert!(text.contains("\"coefficients\": [\n        8.5,\n        null\n      ]"), "{text}");
        let back: Summary = serde_json::from_str(&text).unwrap();
        assert_eq!(back, s);
        assert!(text.find("\"paper\"").unwrap() < text.find("\"other\"").unwrap());
    }
}

/// Three quantiles of a distribution (named for the report's templates).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// The lower quantile (5 % or 10 %, as the field says).
    pub low: f64,
    /// The median.
    pub median: f64,
    /// The upper quantile (95 % or 90 %).
    pub high: f64,
}

impl Spread {
    /// From [low, median, high].
    pub fn of(q: [f64; 3]) -> Spread {
        Spread { low: q[0], median: q[1], high: q[2] }
    }
}

/// An alpha range, rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlphaRange {
    /// From, rad.
    pub from_rad: f64,
    /// To, rad.
    pub to_rad: f64,
}

/// One rocking column's sensitivity row (issue 44, `crate::sensitivity`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColumnRow {
    /// The rocking column (`hysteretic`, `fibre-initial` or `caltrans`).
    pub rocking_column: String,
    /// Whether this row is the study's own choice.
    pub main: bool,
    /// Response classes of the cloud under the main impact rule.
    pub classes: ClassCounts,
    /// The population's T_n = 2 pi / w_n of the rocking column: 5, 50 and 95 %, s (the
    /// effective period at yield for `hysteretic`).
    pub tn_s: Spread,
    /// Rocking / as-built (the study's model) drift over the full-contact cases: 10, 50,
    /// 90 %.
    pub full_contact_drift_ratio: Option<Spread>,
    /// The same against the calibrated SDOF as-built column, where it is run.
    pub full_contact_drift_ratio_sdof: Option<Spread>,
    /// Admissible alpha range of the Fig. 21 bridge by direct simulation.
    pub direct_admissible: Option<AlphaRange>,
    /// Admissible alpha range of the paper-form surrogates at the Fig. 21 bridge.
    pub surrogate_admissible: Option<AlphaRange>,
    /// The Fig. 21 bridge's deck mass under this column (w_n = 10 rad/s), t.
    pub fig21_deck_mass_t: Option<f64>,
}
