//! The values the single-step commands print, as data: one definition shared by the
//! `rockfrag` binary and the Python package (`crates/python`), so that both give the
//! same keys, columns and numbers.
//!
//! - `rockfrag ims`: [`ims_table_json`] and [`ims_table_csv`] from [`ims_json`] and [`ims_csv_row`] (the columns of
//!   [`IntensityMeasures::COLUMNS`], `npts` an integer);
//! - `rockfrag simulate --json`: [`rocking_json`], [`fixed_base_json`] and [`fibre_json`];
//! - `rockfrag pushover`: [`pushover_csv`], [`pushover_json`], [`fibres_json`];
//! - `rockfrag sample --csv`: [`population_csv`] and, with `--design`, [`design_cases_csv`];
//! - `rockfrag fragility --csv`: [`curves_csv`];
//! - `rockfrag design`: [`sweep_csv`] and [`design_json`]; `rockfrag risk`:
//!   [`lognormal_risk_json`] and [`damage_state_risk_json`];
//! - `rockfrag fit`: [`fit_json`], [`cv_ols_json`], [`cv_logistic_json`], [`firth_json`];
//!   `rockfrag fragility-fit`: [`fragility_fit_json`];
//! - `rockfrag simulate --history`: [`history_csv`]; `rockfrag spectrum`: [`spectrum_csv`];
//! - `rockfrag synth`'s `motions.csv`: [`crate::motion_files::motions_csv`].
//!
//! Every float goes through [`crate::format::num`] (CSV) or
//! [`crate::format::json_num`] (JSON): the shortest round-trip representation, empty
//! or `null` where not finite.
use crate::format::{json_num, num};
use crate::{Context, Result};
use rockfrag_dynamics::{FibreColumnResponse, FixedBaseResponse, HistoryPoint, ImpactRule, RockingResponse};
use rockfrag_fragility::{
    CurvePoint, DesignDecision, DesignPoint, HazardCurve, ModelSet, SampleCase, damage_state_rates,
    probability_in_years,
};
use rockfrag_learn::{ClassifierCv, FirthFit, Fit, FragilityFit, RegressionCv};
use rockfrag_motions::IntensityMeasures;
use rockfrag_sampling::{Bridge, ColumnSection, Population};
use serde_json::{Map, Value, json};
use statrs::distribution::{ContinuousCDF, Normal};
use std::path::Path;

/// One record's IMs as the JSON object of `rockfrag ims --json` (without `file`):
/// the keys of [`IntensityMeasures::COLUMNS`] in order, `npts` an integer.
pub fn ims_json(m: &IntensityMeasures) -> Map<String, Value> {
    let mut obj = Map::new();
    for (k, v) in IntensityMeasures::COLUMNS.iter().zip(m.values()) {
        let val = if *k == "npts" { Value::from(m.npts) } else { json_num(v) };
        obj.insert((*k).into(), val);
    }
    obj
}

/// Records' IMs as `rockfrag ims --json` prints them: one object a record, `file` first.
pub fn ims_table_json(rows: &[(String, IntensityMeasures)]) -> Value {
    Value::Array(
        rows.iter()
            .map(|(file, m)| {
                let mut obj = Map::new();
                obj.insert("file".into(), Value::String(file.clone()));
                obj.extend(ims_json(m));
                Value::Object(obj)
            })
            .collect(),
    )
}

/// Records' IMs as `rockfrag ims --csv` prints them: `file`, then [`IntensityMeasures::COLUMNS`].
pub fn ims_table_csv(rows: &[(String, IntensityMeasures)]) -> Result<String> {
    let mut header = vec!["file"];
    header.extend(IntensityMeasures::COLUMNS);
    table_csv(
        &header,
        rows.iter().map(|(file, m)| {
            let mut rec = vec![file.clone()];
            rec.extend(ims_csv_row(m));
            rec
        }),
    )
}

/// A response spectrum as `rockfrag spectrum --csv` prints it (PSA in g).
pub fn spectrum_csv(s: &rockfrag_motions::ResponseSpectrum) -> Result<String> {
    let g = rockfrag_motions::STANDARD_GRAVITY_M_S2;
    table_csv(
        &["period_s", "sd_m", "psv_m_s", "psa_g"],
        (0..s.periods_s.len())
            .map(|i| vec![num(s.periods_s[i]), num(s.sd_m[i]), num(s.psv_m_s[i]), num(s.psa_m_s2[i] / g)]),
    )
}

/// One record's IMs as the cells of `rockfrag ims --csv` after `file`.
pub fn ims_csv_row(m: &IntensityMeasures) -> Vec<String> {
    IntensityMeasures::COLUMNS
        .iter()
        .zip(m.values())
        .map(|(k, v)| if *k == "npts" { m.npts.to_string() } else { num(v) })
        .collect()
}

fn opt(x: Option<f64>) -> Value {
    x.map(json_num).unwrap_or(Value::Null)
}

/// A rocking analysis as `rockfrag simulate --json` prints it. A footing that never
/// uplifted has peak rotation 0 (not a missing value).
pub fn rocking_json(r: &RockingResponse, rule: ImpactRule) -> Value {
    json!({
        "class": r.class.as_str(),
        "impact_rule": rule.as_str(),
        "u_max_m": json_num(r.u_max_m),
        "drift_ratio": json_num(r.drift_ratio),
        "theta_max_rad": json_num(r.theta_max_rad),
        "theta_ratio": json_num(r.theta_ratio),
        "landings_flat": r.landings_flat,
        "landings_corner": r.landings_corner,
        "truncated_sequences": r.truncated_sequences,
        "coarse_sampling": r.coarse_sampling,
        "impacts": r.impacts,
        "impacts_1pct": r.impacts_1pct,
        "uplift_time_s": opt(r.uplift_time_s),
        "overturn_time_s": opt(r.overturn_time_s),
        "energy_gain_impacts": r.energy_gain_impacts,
    })
}

/// The SDOF as-built column as `rockfrag simulate --fixed-base --json` prints it.
pub fn fixed_base_json(r: &FixedBaseResponse) -> Value {
    json!({"u_max_m": json_num(r.u_max_m), "drift_ratio": json_num(r.drift_ratio),
           "ductility": json_num(r.ductility), "residual_m": json_num(r.residual_m)})
}

/// The fibre as-built column as `rockfrag simulate --fixed-base --column fibre --json`
/// prints it (`axial_load_n` the gravity load applied, N).
pub fn fibre_json(r: &FibreColumnResponse, axial_load_n: f64, p_delta: bool) -> Value {
    json!({
        "column": "fibre",
        "u_max_m": json_num(r.u_max_m),
        "drift_ratio": json_num(r.drift_ratio),
        "residual_m": json_num(r.residual_m),
        "residual_drift_ratio": json_num(r.residual_drift_ratio),
        "collapsed": r.collapsed,
        "collapse_time_s": r.collapse_time_s.map(json_num),
        "omega_n_rad_s": json_num(r.omega_n_rad_s),
        "axial_load_kn": json_num(axial_load_n / 1e3),
        "p_delta": p_delta,
    })
}

/// A pushover as `rockfrag pushover --csv` prints it (forces in kN, moments in kN m).
pub fn pushover_csv(pts: &[rockfrag_dynamics::PushoverPoint]) -> Result<String> {
    table_csv(
        &["drift_ratio", "base_shear_kn", "base_moment_knm", "base_curvature_1_m", "axial_displacement_m"],
        pts.iter().map(|p| {
            vec![
                num(p.drift_ratio),
                num(p.base_shear_n / 1e3),
                num(p.base_moment_nm / 1e3),
                num(p.base_curvature_1_m),
                num(p.axial_displacement_m),
            ]
        }),
    )
}

/// A pushover as `rockfrag pushover` prints it (JSON, `points`).
pub fn pushover_json(pts: &[rockfrag_dynamics::PushoverPoint]) -> Value {
    let rows: Vec<Value> = pts
        .iter()
        .map(|p| {
            json!({"drift_ratio": json_num(p.drift_ratio), "base_shear_kn": json_num(p.base_shear_n / 1e3),
                   "base_moment_knm": json_num(p.base_moment_nm / 1e3),
                   "base_curvature_1_m": json_num(p.base_curvature_1_m),
                   "axial_displacement_m": json_num(p.axial_displacement_m)})
        })
        .collect();
    json!({ "points": rows })
}

/// A fibre section's fibres as `rockfrag pushover --fibres` prints them (the
/// parameters of the OpenSees material each fibre reproduces).
pub fn fibres_json(fs: &rockfrag_dynamics::section::FibreSection) -> Value {
    use rockfrag_dynamics::section::FibreMaterial;
    let rows: Vec<Value> = fs
        .fibres()
        .iter()
        .map(|f| {
            let (kind, params): (&str, Vec<f64>) = match &f.material {
                FibreMaterial::Steel(m) => ("Steel02", m.parameters().to_vec()),
                FibreMaterial::Concrete(m) => ("Concrete04", m.parameters().to_vec()),
            };
            json!({"y_m": f.y_m, "area_m2": f.area_m2, "material": kind, "parameters": params})
        })
        .collect();
    json!({"squash_load_kn": fs.squash_load_n() / 1e3, "fibres": rows})
}

/// A CSV text with this header and these rows.
pub fn table_csv<S: AsRef<[u8]>>(header: &[S], rows: impl IntoIterator<Item = Vec<String>>) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.write_record(&r)?;
    }
    let bytes = w.into_inner().map_err(|e| crate::StudyError::Invalid(format!("writing a CSV table: {e}")))?;
    String::from_utf8(bytes).map_err(|e| crate::StudyError::Invalid(format!("a CSV table is not UTF-8: {e}")))
}

/// The population as `rockfrag sample --csv` prints it: [`Bridge::CSV_COLUMNS`].
pub fn population_csv(pop: &Population) -> Result<String> {
    table_csv(&Bridge::CSV_COLUMNS, pop.bridges.iter().map(Bridge::csv_values))
}

/// A population in a few lines, as `rockfrag sample` prints it to stderr: the rank
/// correlation of the Latin hypercube before and after its restructuring, the redrawn
/// bridges, and the 5, 50 and 95 % quantiles of the derived properties.
pub fn population_summary(pop: &Population) -> String {
    let mut out = format!(
        "{} bridges; max |rank correlation| between LHS columns {:.3} before, {:.3} after restructuring\n",
        pop.bridges.len(),
        pop.max_rank_correlation_before,
        pop.max_rank_correlation_after
    );
    if !pop.redrawn.is_empty() {
        let ids: Vec<String> = pop.redrawn.iter().map(|(i, k)| format!("{i} ({k})")).collect();
        out += &format!(
            "{} bridges could not carry their axial load at the first draw and were redrawn (bridge (redraws)): {}\n",
            pop.redrawn.len(),
            ids.join(", ")
        );
    }
    let col = |f: fn(&Bridge) -> f64| pop.bridges.iter().map(f).collect::<Vec<f64>>();
    for (name, v) in [
        ("tn_s", col(|b| b.props.tn_s)),
        ("alpha_rad", col(|b| b.props.alpha_rad)),
        ("fr_rad_s", col(|b| b.props.fr_rad_s)),
        ("omega_n_rad_s", col(|b| b.props.omega_n_rad_s)),
        ("uy_m", col(|b| b.props.uy_m)),
        ("post_yield_ratio", col(|b| b.props.post_yield_ratio)),
        ("ieff_over_ig", col(|b| b.props.ieff_over_ig)),
    ] {
        let q = rockfrag_sampling::quantiles_5_50_95(&v);
        out += &format!("  {name:>17}: 5 % {:.4}, 50 % {:.4}, 95 % {:.4}\n", q[0], q[1], q[2]);
    }
    out
}

/// The bridge-motion design as `rockfrag sample --design` prints it.
pub fn design_cases_csv(d: &rockfrag_sampling::Design) -> Result<String> {
    table_csv(
        &["case_id", "bridge_id", "record", "scale_factor"],
        d.cases.iter().map(|c| {
            vec![c.case_id.to_string(), c.bridge_id.to_string(), c.record.clone(), c.scale_factor.to_string()]
        }),
    )
}

/// Fragility curves as `rockfrag fragility --csv` prints them: [`CurvePoint::COLUMNS`].
pub fn curves_csv(pts: &[CurvePoint]) -> Result<String> {
    table_csv(&CurvePoint::COLUMNS, pts.iter().map(|p| p.values().iter().map(|v| num(*v)).collect()))
}

/// The one-line warning for the paper's equations as printed (the CLI prints it on
/// stderr, Python issues it as a `UserWarning`).
pub const PAPER_AS_PRINTED_WARNING: &str = "rockfrag: warning: the paper's Eqs. (10)-(15) as printed: Eq. (15)'s omega_p term has the sign that puts the Fig. 21 bridge's median as-built drift at about 10 % at PGV 0.25 m/s (0.4 % elastic); --models paper-corrected flips it, the default `study` is the default study's refit";

/// A model set by built-in name or RON file (`rockfrag_assess::spec::load_models`).
pub fn load_models(spec: &str) -> Result<ModelSet> {
    Ok(rockfrag_assess::spec::load_models(spec)?)
}

/// Parses `FROM:TO:N` (the `--pgv` and `--alphas` ranges of the CLI, `pgv=` in Python);
/// `what` names the option in the error.
pub fn parse_range(s: &str, what: &str) -> Result<(f64, f64, usize)> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = |why: String| crate::StudyError::Invalid(format!("{what} {s:?}: {why}"));
    if parts.len() != 3 {
        return Err(bad("expected FROM:TO:N".into()));
    }
    let num = |x: &str| x.trim().parse::<f64>().map_err(|_| bad(format!("{x:?} is not a number")));
    let n = parts[2].trim().parse::<usize>().map_err(|_| bad(format!("{:?} is not a count", parts[2])))?;
    Ok((num(parts[0])?, num(parts[1])?, n))
}

/// A population configuration: a RON file, or the paper's (None).
pub fn load_population_config(path: Option<&Path>) -> Result<rockfrag_sampling::PopulationConfig> {
    Ok(match path {
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            rockfrag_sampling::PopulationConfig::from_ron(&text, &p.display().to_string())?
        }
        None => rockfrag_sampling::PopulationConfig::study_default(),
    })
}

/// Reads a `ColumnSection` RON file; errors name the file and the line, column or field.
pub fn read_section(path: &Path) -> Result<ColumnSection> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading section file {}", path.display()))?;
    Ok(ColumnSection::from_ron(&text, &path.display().to_string())?)
}

/// The columns of [`gmm_csv`].
pub const GMM_COLUMNS: [&str; 4] = ["im", "period_s", "median", "ln_std"];

/// A ground-motion model's predictions as `rockfrag gmm --csv` prints them
/// ([`GMM_COLUMNS`]): a `pga` row (median in g), a `pgv` row (m/s), then one `sa` row
/// (g) per period; `period_s` is empty on the PGA and PGV rows.
pub fn gmm_csv(
    gmm: rockfrag_motions::gmm::Gmm,
    scenario: &rockfrag_motions::gmm::GmmScenario,
    periods_s: &[f64],
) -> Result<String> {
    use rockfrag_motions::gmm::Im;
    let mut rows = Vec::with_capacity(periods_s.len() + 2);
    for (name, im) in [("pga", Im::Pga), ("pgv", Im::Pgv)] {
        let p = gmm.predict(scenario, im)?;
        rows.push(vec![name.to_string(), String::new(), num(p.median), num(p.ln_std)]);
    }
    for (t, p) in periods_s.iter().zip(gmm.spectrum(scenario, periods_s)?) {
        rows.push(vec!["sa".to_string(), num(*t), num(p.median), num(p.ln_std)]);
    }
    table_csv(&GMM_COLUMNS, rows)
}

/// A conditional spectrum as `period_s,mean_ln_sa_g,sd_ln_sa` CSV, the format that
/// `rockfrag select --target-spectrum` reads.
pub fn spectrum_target_csv(t: &rockfrag_motions::select::SpectrumTarget) -> Result<String> {
    table_csv(
        &["period_s", "mean_ln_sa_g", "sd_ln_sa"],
        (0..t.periods_s.len()).map(|k| vec![num(t.periods_s[k]), num(t.mean_ln_sa_g[k]), num(t.sd_ln_sa[k])]),
    )
}

/// A hazard curve: `example` (the shipped example curve) or a CSV file of
/// `im,annual_rate` (errors name the file and line).
pub fn load_hazard(spec: &str) -> Result<HazardCurve> {
    if spec == "example" {
        return Ok(HazardCurve::example());
    }
    let text = std::fs::read_to_string(spec).with_context(|| format!("reading {spec}"))?;
    Ok(HazardCurve::from_csv(&text, spec)?)
}

/// The design sweep as `rockfrag design` prints it (CSV).
pub fn sweep_csv(pts: &[DesignPoint]) -> Result<String> {
    let pi = std::f64::consts::PI;
    table_csv(
        &["alpha_rad", "alpha_over_pi", "max_overturn_excess", "max_column_excess", "admissible"],
        pts.iter().map(|p| {
            vec![
                num(p.alpha_rad),
                num(p.alpha_rad / pi),
                num(p.max_overturn_excess),
                num(p.max_column_excess),
                p.admissible.to_string(),
            ]
        }),
    )
}

/// The design answer as `rockfrag design --json` prints it: the keys of `summary.json`'s
/// `design_answer`, the cost-optimal alpha and every alpha's binding criterion.
pub fn design_json(model_set: &str, d: &DesignDecision) -> Value {
    let pair = |x: Option<(f64, f64)>| x.map(|x| json!([json_num(x.0), json_num(x.1)]));
    let rows: Vec<Value> = d
        .rows
        .iter()
        .map(|r| {
            json!({
                "alpha_rad": json_num(r.alpha_rad),
                "binding": r.binding,
                "overturn_excess": json_num(r.overturn.max_excess),
                "overturn_pgv_m_s": json_num(r.overturn.pgv_m_s),
                "column_excess": json_num(r.column.max_excess),
                "column_pgv_m_s": json_num(r.column.pgv_m_s),
                "overturn_rate": json_num(r.overturn_rate),
                "asbuilt_ds4_rate": json_num(r.asbuilt_ds4_rate),
                "rocking_cost": json_num(r.rocking_cost),
                "asbuilt_cost": json_num(r.asbuilt_cost),
            })
        })
        .collect();
    json!({
        "model_set": model_set,
        "admissible": pair(d.admissible),
        "paper_reading": pair(d.paper_reading),
        "risk_optimal_alpha": d.risk_optimal_alpha.map(json_num),
        "overturning_holds_from_rad": d.overturning_holds_from_rad.map(json_num),
        "least_column_damage_rad": d.least_column_damage_rad.map(json_num),
        "least_overturning_alpha": json_num(d.least_overturning_alpha),
        "cost_optimal_alpha": d.cost_optimal_alpha.map(json_num),
        "rocking_cheaper": d.rocking_cheaper,
        "tolerance": json_num(d.rule.tolerance),
        "levels_read_m_s": [json_num(d.levels_read.0), json_num(d.levels_read.1)],
        "alpha_step_rad": json_num(d.alpha_step_rad),
        "ends": d.ends.as_ref().map(|e| json!({"lower": end_json(&e.lower), "upper": end_json(&e.upper)})),
        "alphas": rows,
        "definitions": Value::Object(
            rockfrag_fragility::decision::DECISION_KEY_DEFINITIONS
                .iter()
                .map(|(k, v)| (k.to_string(), Value::from(*v)))
                .collect()
        ),
    })
}

/// What sets one end of an admissible range, as `design --json` prints it.
fn end_json(e: &rockfrag_fragility::decision::RangeEnd) -> Value {
    json!({
        "alpha_rad": json_num(e.alpha_rad),
        "beyond_rad": e.beyond_rad.map(json_num),
        "criterion": e.criterion,
        "excess": e.margin.map(|m| json_num(m.max_excess)),
        "pgv_m_s": e.margin.map(|m| json_num(m.pgv_m_s)),
    })
}

/// A mean annual rate and its probability in 50 years, as `rockfrag risk --json` prints them.
fn rate_json(l: f64) -> Value {
    json!({"annual_rate": json_num(l), "p_50_years": json_num(probability_in_years(l, 50.0))})
}

/// `rockfrag risk` of one lognormal fragility (median in the hazard's IM units,
/// dispersion beta) against `hazard`.
pub fn lognormal_risk_json(hazard: &HazardCurve, median: f64, beta: f64) -> Result<Value> {
    if !(median.is_finite() && median > 0.0 && beta.is_finite() && beta > 0.0) {
        return Err(crate::StudyError::Invalid(format!(
            "the fragility median and dispersion must be positive, got {median} and {beta}"
        )));
    }
    let nd = Normal::standard();
    Ok(rate_json(hazard.mean_annual_frequency(|x| nd.cdf((x / median).ln() / beta))))
}

/// `rockfrag risk` of every damage state of a model set at a sample case.
pub fn damage_state_risk_json(models: &ModelSet, case: &SampleCase, hazard: &HazardCurve) -> Result<Value> {
    let mut m = Map::new();
    m.insert("models".into(), json!(models.name));
    for (k, l) in damage_state_rates(models, case, hazard)? {
        m.insert(k, rate_json(l));
    }
    Ok(Value::Object(m))
}

/// A rocking time history as `rockfrag simulate --history` writes it.
pub fn history_csv(h: &[HistoryPoint]) -> Result<String> {
    table_csv(
        &["t_s", "u_m", "theta_rad", "u_dot_m_s", "theta_dot_rad_s", "pivot"],
        h.iter().map(|p| {
            vec![
                p.t_s.to_string(),
                p.u_m.to_string(),
                p.theta_rad.to_string(),
                p.u_dot_m_s.to_string(),
                p.theta_dot_rad_s.to_string(),
                p.pivot.to_string(),
            ]
        }),
    )
}

/// Coefficient-like values keyed by name, `intercept` first.
fn keyed(names: &[String], v: &[f64]) -> Value {
    let mut m = Map::new();
    m.insert("intercept".into(), json_num(v[0]));
    for (n, x) in names.iter().zip(&v[1..]) {
        m.insert(n.clone(), json_num(*x));
    }
    Value::Object(m)
}

/// A fit as `rockfrag fit --json` prints it (`selected` after a stepwise selection).
pub fn fit_json(n: usize, model: &Fit, selected: Option<&[String]>) -> Map<String, Value> {
    let mut out = Map::new();
    out.insert("n".into(), json!(n));
    out.insert("predictors".into(), json!(model.predictors()));
    let (names, coef, se, pv) = match model {
        Fit::Ols(f) => (&f.predictors, &f.coefficients, &f.std_errors, &f.p_values),
        Fit::Logistic(f) => (&f.predictors, &f.coefficients, &f.std_errors, &f.p_values),
    };
    out.insert("coefficients".into(), keyed(names, coef));
    out.insert("std_errors".into(), keyed(names, se));
    out.insert("p_values".into(), keyed(names, pv));
    let stats: Vec<(&str, f64)> = match model {
        Fit::Ols(f) => vec![
            ("r2", f.r2),
            ("adj_r2", f.adj_r2),
            ("residual_variance", f.residual_variance),
            ("log_likelihood", f.log_likelihood),
            ("aic", f.aic),
            ("bic", f.bic),
        ],
        Fit::Logistic(f) => vec![
            ("log_likelihood", f.log_likelihood),
            ("accuracy", f.accuracy),
            ("recall", f.recall),
            ("aic", f.aic),
            ("bic", f.bic),
        ],
    };
    for (k, v) in stats {
        out.insert(k.into(), json_num(v));
    }
    if let Some(s) = selected {
        out.insert("selected".into(), json!(s));
    }
    out
}

/// The `cv` object of `rockfrag fit --folds K --json` for an OLS fit.
pub fn cv_ols_json(k: usize, seed: u64, c: &RegressionCv) -> Value {
    json!({"folds": k, "seed": seed, "r2": json_num(c.r2), "rmse": json_num(c.rmse),
           "residual_variance_mean": json_num(c.residual_variance_mean)})
}

/// The `cv` object of `rockfrag fit --folds K --json` for a logistic fit.
pub fn cv_logistic_json(k: usize, seed: u64, c: &ClassifierCv) -> Value {
    json!({"folds": k, "seed": seed, "accuracy": json_num(c.accuracy), "recall": json_num(c.recall),
           "accuracy_folds": c.accuracy_folds, "recall_folds": c.recall_folds, "failed_folds": c.failed_folds})
}

/// A Firth fit as `rockfrag fit --firth --json` prints it.
pub fn firth_json(f: &FirthFit) -> Value {
    json!({
        "n": f.n, "predictors": f.predictors, "method": "firth",
        "coefficients": keyed(&f.predictors, &f.coefficients),
        "std_errors": keyed(&f.predictors, &f.std_errors),
        "ci_95_lower": keyed(&f.predictors, &f.ci_lower),
        "ci_95_upper": keyed(&f.predictors, &f.ci_upper),
        "p_values": keyed(&f.predictors, &f.p_values),
        "penalized_log_likelihood": json_num(f.penalized_log_likelihood),
        "log_likelihood": json_num(f.log_likelihood),
    })
}

/// A fragility function fitted to binary outcomes as `rockfrag fragility-fit --json`
/// prints it (`link` `probit` or `logit`; the covariates in their order).
pub fn fragility_fit_json(f: &FragilityFit, link: &str, covariates: &[String]) -> Value {
    let mut names = vec!["ln_im".to_string()];
    names.extend(covariates.iter().cloned());
    json!({
        "n": f.n,
        "failures": f.failures,
        "link": link,
        "median": json_num(f.median),
        "beta": json_num(f.beta),
        "se_median": json_num(f.se_median),
        "se_beta": json_num(f.se_beta),
        "log_likelihood": json_num(f.log_likelihood),
        "coefficients": keyed(&names, &f.coefficients),
        "std_errors": keyed(&names, &f.std_errors),
        "covariate_means": covariates.iter().cloned().zip(f.covariate_means.iter().map(|v| json_num(*v))).collect::<Map<String, Value>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_table_quotes_and_orders_cells() {
        let t = table_csv(&["a", "b"], vec![vec!["1".into(), "x,y".into()]]).unwrap();
        assert_eq!(t, "a,b\n1,\"x,y\"\n");
    }

    #[test]
    fn ims_keys_are_the_csv_columns_with_npts_an_integer() {
        let rec = rockfrag_motions::Record::new("r", 0.01, (0..400).map(|i| (i as f64 * 0.1).sin()).collect()).unwrap();
        let m = IntensityMeasures::compute(&rec, &Default::default()).unwrap();
        let obj = ims_json(&m);
        let keys: Vec<&str> = obj.keys().map(String::as_str).collect();
        assert_eq!(keys, IntensityMeasures::COLUMNS.to_vec());
        assert_eq!(obj["npts"], Value::from(400));
        let row = ims_csv_row(&m);
        assert_eq!(row[IntensityMeasures::COLUMNS.iter().position(|c| *c == "npts").unwrap()], "400");
        // Every float cell reads back to the JSON number exactly.
        for (k, cell) in IntensityMeasures::COLUMNS.iter().zip(&row) {
            if let Some(x) = obj[*k].as_f64() {
                assert_eq!(cell.parse::<f64>().unwrap(), x, "{k}");
            }
        }
    }

    #[test]
    fn ranges_parse_and_bad_ones_are_named() {
        assert_eq!(parse_range("0.02:2.0:50", "--pgv").unwrap(), (0.02, 2.0, 50));
        for (bad, why) in [("0.1:1", "FROM:TO:N"), ("a:1:3", "\"a\" is not a number"), ("0.1:1:x", "not a count")] {
            let e = parse_range(bad, "--pgv").unwrap_err().to_string();
            assert!(e.starts_with("--pgv") && e.contains(why), "{e}");
        }
    }

    #[test]
    fn unknown_model_set_names_the_built_in_ones() {
        let e = load_models("no-such-set").unwrap_err().to_string();
        assert!(e.contains("paper"), "{e}");
    }

    #[test]
    fn design_sweep_csv_rows() {
        let pts = [DesignPoint {
            alpha_rad: std::f64::consts::PI / 4.0,
            max_overturn_excess: -0.5,
            max_column_excess: f64::NAN,
            admissible: true,
        }];
        assert_eq!(
            sweep_csv(&pts).unwrap(),
            "alpha_rad,alpha_over_pi,max_overturn_excess,max_column_excess,admissible\n0.7853981633974483,0.25,-0.5,,true\n"
        );
    }

    /// Cornell's closed form: a power-law hazard lambda(x) = k0 x^-k and a lognormal
    /// fragility (median m, dispersion beta) give k0 m^-k exp(k^2 beta^2 / 2).
    #[test]
    fn lognormal_risk_against_the_closed_form() {
        let (k0, k, m, beta) = (1e-4, 2.0, 0.5, 0.4);
        let mut csv = String::from("im,annual_rate\n");
        for j in 0..=400 {
            let x = 10f64.powf(-3.0 + 5.0 * j as f64 / 400.0);
            csv += &format!("{x},{}\n", k0 * x.powf(-k));
        }
        let h = HazardCurve::from_csv(&csv, "power law").unwrap();
        let v = lognormal_risk_json(&h, m, beta).unwrap();
        let exact = k0 * m.powf(-k) * (k * k * beta * beta / 2.0).exp();
        let got = v["annual_rate"].as_f64().unwrap();
        assert!((got / exact - 1.0).abs() < 5e-3, "{got} against {exact}");
        let p50 = v["p_50_years"].as_f64().unwrap();
        assert!((p50 - (1.0 - (-50.0 * got).exp())).abs() < 1e-15);
        for (med, b) in [(0.0, 0.4), (0.5, -1.0), (f64::NAN, 0.4)] {
            let e = lognormal_risk_json(&h, med, b).unwrap_err().to_string();
            assert!(e.contains("must be positive"), "{e}");
        }
    }

    #[test]
    fn fit_json_keys_and_values() {
        let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let y: Vec<f64> =
            x.iter().map(|v| 1.0 + 2.0 * v + if (*v as usize).is_multiple_of(2) { 0.1 } else { -0.1 }).collect();
        let d = rockfrag_learn::Dataset::new(vec!["x".into(), "y".into()], vec![x, y]).unwrap();
        let f = rockfrag_learn::fit(&d, "y", &["x".into()], rockfrag_learn::Family::Gaussian).unwrap();
        let out = fit_json(10, &f, Some(&["x".to_string()]));
        let keys: Vec<&str> = out.keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            [
                "n",
                "predictors",
                "coefficients",
                "std_errors",
                "p_values",
                "r2",
                "adj_r2",
                "residual_variance",
                "log_likelihood",
                "aic",
                "bic",
                "selected"
            ]
        );
        let Fit::Ols(o) = &f else { unreachable!() };
        assert_eq!(out["coefficients"]["x"].as_f64().unwrap(), o.coefficients[1]);
        assert_eq!(out["coefficients"]["intercept"].as_f64().unwrap(), o.coefficients[0]);
        assert_eq!(out["r2"].as_f64().unwrap(), o.r2);
    }

    #[test]
    fn pushover_and_history_tables() {
        let p = rockfrag_dynamics::PushoverPoint {
            drift_ratio: 0.01,
            base_shear_n: 1500.0,
            base_moment_nm: 2500.0,
            base_curvature_1_m: 0.002,
            axial_displacement_m: -0.001,
        };
        assert_eq!(
            pushover_csv(&[p]).unwrap(),
            "drift_ratio,base_shear_kn,base_moment_knm,base_curvature_1_m,axial_displacement_m\n0.01,1.5,2.5,0.002,-0.001\n"
        );
        assert_eq!(pushover_json(&[p])["points"][0]["base_shear_kn"].as_f64(), Some(1.5));
    }

    #[test]
    fn population_summary_lines() {
        let mut cfg = rockfrag_sampling::PopulationConfig::study_default();
        cfg.n = 30;
        let pop = rockfrag_sampling::sample_population(&cfg).unwrap();
        let s = population_summary(&pop);
        assert!(s.starts_with("30 bridges; max |rank correlation|"), "{s}");
        for name in ["tn_s", "alpha_rad", "fr_rad_s", "omega_n_rad_s", "uy_m", "post_yield_ratio", "ieff_over_ig"] {
            assert_eq!(s.lines().filter(|l| l.trim_start().starts_with(&format!("{name}:"))).count(), 1, "{name}");
        }
    }
}
