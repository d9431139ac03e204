//! Fragility curves of fitted model sets on the study's PGV grid, their bootstrap
//! bands, the slenderness design and the Monte Carlo check: the computations that the
//! figures, the design tables and `fragility.csv` share.

use crate::Result;
use crate::config::StudyConfig;
use rockfrag_fragility::{
    Capacities, CommonNormals, CurvePoint, DESIGN_ALPHA_COUNT, DESIGN_ALPHA_RANGE_RAD, DecisionRule, DesignPoint,
    Method, ModelSet, SampleCase, alpha_grid, alpha_sweep, common_normals, fragility_curves_with, pgv_levels,
};
use std::f64::consts::PI;

/// The Fig. 21 slenderness values.
pub const FIG21_ALPHAS: [(f64, &str); 8] = [
    (PI / 30.0, "pi/30"),
    (PI / 24.0, "pi/24"),
    (PI / 20.0, "pi/20"),
    (PI / 15.0, "pi/15"),
    (PI / 12.0, "pi/12"),
    (PI / 10.0, "pi/10"),
    (PI / 9.0, "pi/9"),
    (PI / 8.0, "pi/8"),
];

/// Fragility computations shared by the figures and the design table.
#[derive(Debug)]
pub struct Curves<'a> {
    /// PGV levels, m/s.
    pub pgvs: Vec<f64>,
    /// Method.
    pub method: Method,
    cache: Option<CommonNormals>,
    caps: &'a Capacities,
    /// Bootstrap replicates of the paper-form set (bands; empty: none).
    pub boot: &'a [ModelSet],
}

impl<'a> Curves<'a> {
    /// Sets up the PGV grid and, for Monte Carlo, the common variates.
    pub fn new(pgvs: Vec<f64>, method: Method, caps: &'a Capacities, boot: &'a [ModelSet]) -> Curves<'a> {
        Curves { pgvs, method, cache: common_normals(method), caps, boot }
    }

    /// Curves of every bootstrap replicate at `case` (closed form).
    pub fn replicates(&self, case: &SampleCase) -> Result<Vec<Vec<CurvePoint>>> {
        self.replicates_of(self.boot, case)
    }

    /// Curves of the replicate sets `sets` at `case` (closed form).
    pub fn replicates_of(&self, sets: &[ModelSet], case: &SampleCase) -> Result<Vec<Vec<CurvePoint>>> {
        use rayon::prelude::*;
        sets.par_iter()
            .map(|m| Ok(fragility_curves_with(m, self.caps, case, &self.pgvs, Method::ClosedForm, None)?))
            .collect()
    }

    /// Curves of `models` at `case`.
    pub fn at(&self, models: &ModelSet, case: &SampleCase) -> Result<Vec<CurvePoint>> {
        Ok(fragility_curves_with(models, self.caps, case, &self.pgvs, self.method, self.cache.as_ref())?)
    }
}

/// The 90 % percentile band (PGV, 5 %, 95 %) of column `f` over replicate curves.
pub fn band_of(reps: &[Vec<CurvePoint>], f: fn(&CurvePoint) -> f64) -> Vec<(f64, f64, f64)> {
    if reps.is_empty() {
        return Vec::new();
    }
    let vals: Vec<Vec<f64>> = reps.iter().map(|c| c.iter().map(f).collect()).collect();
    let (lo, hi) = rockfrag_learn::bootstrap::percentile_band(&vals, 0.05, 0.95);
    reps[0].iter().zip(lo.iter().zip(&hi)).map(|(p, (l, h))| (p.pgv_m_s, *l, *h)).collect()
}

/// PGV levels of the configuration, m/s.
pub fn levels(cfg: &StudyConfig) -> Result<Vec<f64>> {
    Ok(pgv_levels(cfg.pgv_from_m_s, cfg.pgv_to_m_s, cfg.pgv_levels)?)
}

/// The design sweep of section 5 for a model set at the Fig. 21 bridge over pi/30 to
/// pi/8 (46 values, closed form), the criteria read with `rule`: (table rows,
/// admissible range).
pub fn design(
    models: &ModelSet,
    caps: &Capacities,
    pgvs: &[f64],
    rule: &DecisionRule,
) -> Result<(Vec<DesignPoint>, rockfrag_fragility::AdmissibleRange)> {
    let (lo, hi) = DESIGN_ALPHA_RANGE_RAD;
    let alphas = alpha_grid(lo, hi, DESIGN_ALPHA_COUNT);
    Ok(alpha_sweep(models, caps, &SampleCase::default(), &alphas, pgvs, Method::ClosedForm, rule)?)
}

/// The study's decision rule: `cfg.decision_tolerance`, read within the PGV range of
/// the analysed cases of `table` (the scaled PGV of every case with a response).
pub fn decision_rule(cfg: &StudyConfig, table: &crate::table::Table) -> Result<DecisionRule> {
    let pgv = table.floats("pgv_m_s")?;
    let status = table.status()?;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for (v, s) in pgv.iter().zip(status) {
        if *s == crate::table::CaseStatus::Ok && v.is_finite() && *v > 0.0 {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    let data_range = (hi >= lo).then_some((lo, hi));
    let rule = DecisionRule { tolerance: cfg.decision_tolerance, data_range };
    rule.validate()?;
    Ok(rule)
}

/// The paper's Monte Carlo against the closed form on one curve set.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct McCheck {
    /// Largest absolute difference of a Monte Carlo probability (P(CD|FC), P(CD|R),
    /// P(ID|R), as-built DS1-DS4) over the levels.
    pub max_difference: f64,
    /// The largest difference in binomial standard errors sqrt(p (1 - p) / N).
    pub max_standard_errors: f64,
    /// Where the largest difference is (`P(CD|R) at PGV 0.123 m/s`).
    pub at: String,
}

/// Monte Carlo (N = `samples`, common random numbers) against the closed form.
pub fn mc_against_closed(
    models: &ModelSet,
    caps: &Capacities,
    case: &SampleCase,
    pgvs: &[f64],
    samples: usize,
    seed: u64,
) -> Result<McCheck> {
    let mc = Method::MonteCarlo { samples, seed, common: true };
    let a = fragility_curves_with(models, caps, case, pgvs, mc, common_normals(mc).as_ref())?;
    let b = fragility_curves_with(models, caps, case, pgvs, Method::ClosedForm, None)?;
    let (mut worst, mut worst_se, mut at) = (0.0f64, 0.0f64, String::new());
    for (p, q) in a.iter().zip(&b) {
        let cols = [
            ("P(CD|FC)", p.p_cd_fc, q.p_cd_fc),
            ("P(CD|R)", p.p_cd_r, q.p_cd_r),
            ("P(ID|R)", p.p_id_r, q.p_id_r),
            ("as-built DS1", p.asbuilt[0], q.asbuilt[0]),
            ("as-built DS2", p.asbuilt[1], q.asbuilt[1]),
            ("as-built DS3", p.asbuilt[2], q.asbuilt[2]),
            ("as-built DS4", p.asbuilt[3], q.asbuilt[3]),
        ];
        for (name, x, y) in cols {
            let d = (x - y).abs();
            let se = (y * (1.0 - y) / samples as f64).sqrt().max(1.0 / samples as f64);
            if d / se > worst_se {
                worst_se = d / se;
            }
            if d > worst {
                worst = d;
                at = format!("{name} at PGV {:.3} m/s", p.pgv_m_s);
            }
        }
    }
    Ok(McCheck { max_difference: worst, max_standard_errors: worst_se, at })
}

/// A named probability column of a curve point.
pub type Column = fn(&CurvePoint) -> f64;

/// The probability columns of a curve point with their CSV names.
pub fn probability_columns() -> Vec<(&'static str, Column)> {
    vec![
        ("p_uplift", |p| p.p_uplift),
        ("p_overturn_given_uplift", |p| p.p_overturn_given_uplift),
        ("p_cd_fc", |p| p.p_cd_fc),
        ("p_cd_r", |p| p.p_cd_r),
        ("p_id_r", |p| p.p_id_r),
        ("p_column", |p| p.p_column),
        ("p_impact", |p| p.p_impact),
        ("p_overturn", |p| p.p_overturn),
        ("asbuilt_ds1", |p| p.asbuilt[0]),
        ("asbuilt_ds2", |p| p.asbuilt[1]),
        ("asbuilt_ds3", |p| p.asbuilt[2]),
        ("asbuilt_ds4", |p| p.asbuilt[3]),
    ]
}

/// `fragility.csv`: the curves `pts` with, per probability column, `<column>_lo` and
/// `<column>_hi`, the 5 % and 95 % percentiles over the replicate curves `reps` (empty
/// cells without replicates). The one writer of the study's `fragility.csv` and of
/// `rockfrag fragility --bootstrap-cases`.
pub fn banded_curves_csv(pts: &[CurvePoint], reps: &[Vec<CurvePoint>]) -> String {
    use crate::format::num;
    let cols = probability_columns();
    let bands: Vec<Vec<(f64, f64, f64)>> = cols.iter().map(|(_, f)| band_of(reps, *f)).collect();
    let mut csv = String::from("pgv_m_s");
    for (name, _) in &cols {
        csv.push_str(&format!(",{name},{name}_lo,{name}_hi"));
    }
    csv.push('\n');
    for (i, p) in pts.iter().enumerate() {
        csv.push_str(&num(p.pgv_m_s));
        for (k, (_, f)) in cols.iter().enumerate() {
            let (lo, hi) = bands[k].get(i).map(|b| (b.1, b.2)).unwrap_or((f64::NAN, f64::NAN));
            csv.push_str(&format!(",{},{},{}", num(f(p)), num(lo), num(hi)));
        }
        csv.push('\n');
    }
    csv
}

/// The paper-form refit of a cases table at `case` on `pgvs` with its bootstrap band
/// (`rockfrag fragility --bootstrap-cases`): the [`banded_curves_csv`] text.
pub fn bootstrap_cases_curves(
    cfg: &StudyConfig,
    table: &crate::table::Table,
    case: &SampleCase,
    pgvs: &[f64],
) -> Result<String> {
    use super::learning::{Rule, bootstrap, learn};
    rockfrag_learn::bootstrap::check_replicates(cfg.bootstrap)?;
    let learned = learn(cfg, table, None, Rule::Main)?;
    let boot = bootstrap(cfg, table, None, Rule::Main, &learned)?;
    let caps = Capacities::default();
    let curves = Curves::new(pgvs.to_vec(), Method::ClosedForm, &caps, &boot.paper_form);
    Ok(banded_curves_csv(&curves.at(&learned.paper_form, case)?, &curves.replicates(case)?))
}
