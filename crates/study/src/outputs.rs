//! The values the single-step commands print, as data: one definition shared by the
//! `rockfrag` binary and the Python package (`crates/python`), so that both give the
//! same keys, columns and numbers.
//!
//! - `rockfrag ims`: [`ims_json`] and [`ims_csv_row`] (the columns of
//!   [`IntensityMeasures::COLUMNS`], `npts` an integer);
//! - `rockfrag simulate --json`: [`rocking_json`], [`fixed_base_json`] and [`fibre_json`];
//! - `rockfrag sample --csv`: [`population_csv`];
//! - `rockfrag fragility --csv`: [`curves_csv`];
//! - `rockfrag synth`'s `motions.csv`: [`crate::motion_files::motions_csv`].
//!
//! Every float goes through [`crate::format::num`] (CSV) or
//! [`crate::format::json_num`] (JSON): the shortest round-trip representation, empty
//! or `null` where not finite.
use crate::format::{json_num, num};
use crate::{Context, Result};
use rockfrag_dynamics::{FibreColumnResponse, FixedBaseResponse, ImpactRule, RockingResponse};
use rockfrag_fragility::{CurvePoint, ModelSet};
use rockfrag_motions::IntensityMeasures;
use rockfrag_sampling::{Bridge, ColumnSection, Population};
use serde_json::{Map, Value, json};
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

/// Fragility curves as `rockfrag fragility --csv` prints them: [`CurvePoint::COLUMNS`].
pub fn curves_csv(pts: &[CurvePoint]) -> Result<String> {
    table_csv(&CurvePoint::COLUMNS, pts.iter().map(|p| p.values().iter().map(|v| num(*v)).collect()))
}

/// A model set: `paper`, `paper_corrected` (built in) or a RON file (a study's
/// `models.ron`); a name that is neither is refused with the built-in names.
pub fn load_models(spec: &str) -> Result<ModelSet> {
    if spec == "paper" || spec == "paper_corrected" {
        return Ok(ModelSet::builtin(spec)?);
    }
    let path = Path::new(spec);
    if !path.exists() {
        return Ok(ModelSet::builtin(spec)?);
    }
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(ModelSet::from_ron(&text, &path.display().to_string())?)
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
}
