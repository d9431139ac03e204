//! The files of an assessment: `assess.csv`, `curves.csv`, `decision.json`,
//! `surrogate.csv` (with `--models`) and the exports.
//!
//! **Exports** (the damage states a portfolio uses):
//! - as built: DS1-DS4 of the column's drift (0.7 / 1.5 / 2.5 / 5 %, collapse counted
//!   in every state);
//! - rocking at each alpha: DS1 = column DS1 or impact damage (theta/alpha past 0.25) or
//!   overturning (`p_any`), DS2 and DS3 = column DS2 and DS3 or overturning, DS4 =
//!   column DS4 or overturning;
//! - one function per taxonomy, `asbuilt` and `rocking_a0p1047` (alpha in rad to 4
//!   decimals, the point written `p`: OpenQuake's IDs take letters, digits, `_`, `-`, `:`); a taxonomy with a state the stripes cannot fit (never or always
//!   reached, or separated) is left out and named in `export_notes` of `decision.json`;
//!   where a higher state's fitted median falls at or below a lower one's, the lower takes
//!   the higher's less 1e-6 (conservative; noted there too): medians must increase.
//! - OpenQuake NRML 0.5 `fragilityModel`, continuous `logncdf`: OpenQuake's `mean` and
//!   `stddev` are those of the lognormal IML itself, mean = theta exp(beta^2 / 2),
//!   stddev = mean sqrt(exp(beta^2) - 1), in OpenQuake's units (PGV cm/s, SA g);
//!   minIML a thousandth of the lowest stripe (OpenQuake holds the curve at its minIML
//!   value below it: at the lowest stripe itself every weak site would take its damage) and maxIML five times the highest
//!   stripe (the lognormal extrapolated that far; OpenQuake holds it constant beyond).
//! - pelicun (DamageAndLossModelLibrary CSV): `ID,Incomplete,Demand-Type,Demand-Unit,
//!   Demand-Offset,Demand-Directional,LS1-Family,LS1-Theta_0,LS1-Theta_1,...`,
//!   `lognormal` with Theta_0 the median and Theta_1 beta, units as pelicun names them
//!   (`mps`, `g`).

use super::fit::DirectCurve;
use crate::Result;
use crate::assessment::Assessment;
use crate::format::num;
use crate::io::write_atomic;
use crate::options::Export;
use std::path::Path;

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

/// `assess.csv` text (module docs of [`super`]).
pub fn assess_csv(a: &Assessment) -> String {
    let mut s = String::from(
        "alpha_rad,level,im,analysed,out_of_range,full_contact,rocking,overturned,p_o,p_c,p_i,asbuilt_ds1,asbuilt_ds2,asbuilt_ds3,asbuilt_ds4,asbuilt_collapsed,p_c_ds2,p_c_ds3,p_c_ds4,impact_rule\n",
    );
    for r in &a.rows {
        let cells = [
            num(r.alpha_rad),
            r.level.to_string(),
            num(r.im),
            r.analysed.to_string(),
            r.out_of_range.to_string(),
            num(r.full_contact),
            num(r.rocking),
            num(r.overturned),
            num(r.p_o),
            num(r.p_c),
            num(r.p_i),
            num(r.asbuilt[0]),
            num(r.asbuilt[1]),
            num(r.asbuilt[2]),
            num(r.asbuilt[3]),
            num(r.asbuilt_collapsed),
            num(r.p_c_higher[0]),
            num(r.p_c_higher[1]),
            num(r.p_c_higher[2]),
            r.impact_rule.clone(),
        ];
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// `curves.csv` text.
pub fn curves_csv(a: &Assessment) -> String {
    let mut s = String::from(
        "mode,alpha_rad,median,beta,median_lo,median_hi,beta_lo,beta_hi,replicates_fitted,note,impact_rule\n",
    );
    for c in &a.curves {
        let note = c.note.replace([',', '\n'], ";");
        let cells = [
            c.mode.clone(),
            num(c.alpha_rad),
            opt(c.median),
            opt(c.beta),
            opt(c.median_lo),
            opt(c.median_hi),
            opt(c.beta_lo),
            opt(c.beta_hi),
            c.replicates_fitted.to_string(),
            note,
            c.impact_rule.clone(),
        ];
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// `surrogate.csv` text (empty without `--models`).
pub fn surrogate_csv(a: &Assessment) -> Option<String> {
    let sc = a.surrogate.as_ref()?;
    let q = super::surrogate::QUANTITIES;
    let mut h =
        vec!["alpha_rad".to_string(), "level".into(), "im".into(), "own_records".into(), "own_undefined".into()];
    for route in ["direct", "own", "fixed"] {
        h.extend(q.iter().map(|n| format!("{route}_{n}")));
    }
    let mut s = h.join(",") + "\n";
    for r in &sc.rows {
        let mut cells = vec![
            num(r.alpha_rad),
            r.level.to_string(),
            num(r.im),
            r.own_records.to_string(),
            r.own_undefined.to_string(),
        ];
        cells.extend(r.direct.iter().map(|v| num(*v)));
        cells.extend(r.own.iter().map(|v| num(*v)));
        cells.extend((0..q.len()).map(|k| r.fixed.map(|f| num(f[k])).unwrap_or_default()));
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    Some(s)
}

/// A binding criterion per alpha in `decision.json`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Binding {
    /// Slenderness, rad.
    pub alpha_rad: f64,
    /// `neither`, `overturning`, `column damage` or `both`.
    pub binding: String,
    /// Largest P_O - P_DS4.
    pub overturn_excess: f64,
    /// Largest P_C - P_DS1.
    pub column_excess: f64,
}

/// `decision.json`: the `design_answer` keys of `summary.json`, the binding criterion
/// per alpha, the other readings, the bootstrap and the surrogate's answer.
pub fn decision_json(a: &Assessment, export_notes: &[String]) -> serde_json::Value {
    let d = &a.decisions[0];
    let answer = d.answer();
    let binding: Vec<Binding> = d
        .rows
        .iter()
        .map(|r| Binding {
            alpha_rad: r.alpha_rad,
            binding: r.binding.clone(),
            overturn_excess: r.overturn.max_excess,
            column_excess: r.column.max_excess,
        })
        .collect();
    let by_rule: Vec<serde_json::Value> = a
        .rules
        .iter()
        .zip(&a.decisions)
        .map(|(r, d)| serde_json::json!({"impact_rule": r, "design_answer": d.answer()}))
        .collect();
    serde_json::json!({
        "bridge": a.bridge.spec.name,
        "route": "direct simulation",
        "design_answer": answer,
        "binding": binding,
        "overturning_holds_from_rad": d.overturning_holds_from_rad,
        "least_column_damage_rad": d.least_column_damage_rad,
        "least_overturning_alpha": d.least_overturning_alpha,
        "cost_optimal_alpha": d.cost_optimal_alpha,
        "rocking_cheaper": d.rocking_cheaper,
        "impact_rules": by_rule,
        "bootstrap": a.bootstrap,
        "surrogate_design_answer": a.surrogate.as_ref().and_then(|s| s.decision.as_ref().map(|d| d.answer())),
        "surrogate_same_answer": a.surrogate.as_ref().and_then(|s| s.same_answer),
        "export_notes": export_notes,
        "definitions": definitions_json(),
    })
}

/// The decision keys' definitions ([`rockfrag_fragility::decision::DECISION_KEY_DEFINITIONS`])
/// and those of this file's own keys, as one JSON object.
pub fn definitions_json() -> serde_json::Value {
    let mut m: serde_json::Map<String, serde_json::Value> = rockfrag_fragility::decision::DECISION_KEY_DEFINITIONS
        .iter()
        .map(|(k, v)| (k.to_string(), serde_json::Value::from(*v)))
        .collect();
    for (k, v) in [
        ("route", "How the answer was reached: the bridge simulated directly at every stripe (not a surrogate)."),
        ("design_answer", "admissible, paper_reading and risk_optimal_alpha of the main impact rule."),
        (
            "binding",
            "Per alpha of the sweep: the criteria that fail and their largest excesses (rocking minus as built).",
        ),
        ("surrogate_design_answer", "The same decision from the given regression models at this bridge: a comparison."),
        ("surrogate_same_answer", "The surrogate's admissible range and paper reading equal the direct ones."),
    ] {
        m.insert(k.to_string(), serde_json::Value::from(v));
    }
    serde_json::Value::Object(m)
}

/// The NRML model's description: what it is and what its damage states mean (module
/// docs), which `rockfrag portfolio` repeats on its page.
pub fn nrml_description(bridge: &str) -> String {
    format!(
        "rockfrag assess: {bridge} as built and rocking, direct multiple-stripe fragilities. Damage states: as built \
         (asbuilt), ds1-ds4 = column drift past 0.7 / 1.5 / 2.5 / 5 %, collapse counted in every state; rocking \
         (rocking_aXpXXXX, alpha in rad), ds1 = column damage (drift past 0.7 %), impact damage (theta/alpha past \
         0.25) or overturning, ds2 and ds3 = column drift past 1.5 and 2.5 % or overturning, ds4 = column drift past \
         5 % or overturning"
    )
}

/// One exported fragility function: taxonomy and (median, beta) per state, in the IM's
/// unit.
struct Function {
    id: String,
    states: Vec<(f64, f64)>,
}

fn functions(a: &Assessment) -> (Vec<Function>, Vec<String>) {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    let c = &a.main_curves;
    let mut take = |id: String, curves: Vec<&DirectCurve>| {
        let bad: Vec<String> = curves
            .iter()
            .enumerate()
            .filter(|(_, c)| c.fit.is_none())
            .map(|(k, c)| format!("DS{} ({})", k + 1, c.note))
            .collect();
        if bad.is_empty() {
            let mut states: Vec<(f64, f64)> = curves.iter().filter_map(|c| c.fit.map(|f| (f.median, f.beta))).collect();
            // Fitted one state at a time, a higher state's median can fall below a lower
            // one's: `increasing_medians` moves the lower state just below it.
            for (k, old, new) in rockfrag_fragility::increasing_medians(&mut states) {
                notes.push(format!(
                    "{id}: DS{}'s fitted median {} lay at or above DS{}'s {}; DS{} takes {} (1e-6 below)",
                    k + 1,
                    num(old),
                    k + 2,
                    num(states[k + 1].0),
                    k + 1,
                    num(new)
                ));
            }
            out.push(Function { id, states });
        } else {
            notes.push(format!("{id} not exported: no fit for {}", bad.join(", ")));
        }
    };
    take("asbuilt".into(), c.asbuilt.iter().take(4).collect());
    for (k, alpha) in a.alphas.iter().enumerate() {
        let r = &c.rocking[k];
        take(format!("rocking_a{}", format!("{alpha:.4}").replace('.', "p")), vec![&r[7], &r[3], &r[4], &r[5]]);
    }
    (out, notes)
}

/// OpenQuake's IMT name and the factor from the stripes' unit to OpenQuake's.
fn oq_imt(a: &Assessment) -> (String, f64) {
    match a.im.as_str() {
        "pgv" => ("PGV".into(), 100.0),
        "sa1" => ("SA(1.0)".into(), 1.0),
        _ => (format!("SA({:.3})", 2.0 * std::f64::consts::PI / a.bridge.omega_n_rad_s), 1.0),
    }
}

/// `fragility.xml` text.
fn nrml(a: &Assessment, f: &[Function]) -> String {
    let (imt, k) = oq_imt(a);
    let lo = a.levels[0] * k;
    let hi = a.levels.last().copied().unwrap_or(a.levels[0]) * k;
    let mut s = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<nrml xmlns=\"http://openquake.org/xmlns/nrml/0.5\">\n",
    );
    s += &format!(
        "  <fragilityModel id=\"rockfrag_{}\" assetCategory=\"buildings\" lossCategory=\"structural\">\n",
        a.bridge.spec.name.replace(' ', "_")
    );
    s += &format!("    <description>{}</description>\n", nrml_description(&a.bridge.spec.name));
    s += "    <limitStates>ds1 ds2 ds3 ds4</limitStates>\n";
    for func in f {
        s += &format!("    <fragilityFunction id=\"{}\" format=\"continuous\" shape=\"logncdf\">\n", func.id);
        s += &format!("      <imls imt=\"{imt}\" minIML=\"{}\" maxIML=\"{}\"/>\n", num(1e-3 * lo), num(5.0 * hi));
        for (i, (m, b)) in func.states.iter().enumerate() {
            let mean = m * k * (b * b / 2.0).exp();
            let sd = mean * ((b * b).exp() - 1.0).sqrt();
            s += &format!("      <params ls=\"ds{}\" mean=\"{}\" stddev=\"{}\"/>\n", i + 1, num(mean), num(sd));
        }
        s += "    </fragilityFunction>\n";
    }
    s += "  </fragilityModel>\n</nrml>\n";
    s
}

/// `fragility_pelicun.csv` text.
fn pelicun(a: &Assessment, f: &[Function]) -> String {
    let (kind, unit) = match a.im.as_str() {
        "pgv" => ("Peak Ground Velocity".to_string(), "mps"),
        "sa1" => ("Spectral Acceleration|1.0".to_string(), "g"),
        _ => (format!("Spectral Acceleration|{:.3}", 2.0 * std::f64::consts::PI / a.bridge.omega_n_rad_s), "g"),
    };
    let mut h = vec!["ID", "Incomplete", "Demand-Type", "Demand-Unit", "Demand-Offset", "Demand-Directional"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    for k in 1..=4 {
        for c in ["Family", "Theta_0", "Theta_1", "DamageStateWeights"] {
            h.push(format!("LS{k}-{c}"));
        }
    }
    let mut s = h.join(",") + "\n";
    for func in f {
        let mut cells = vec![func.id.clone(), "0".into(), kind.clone(), unit.into(), "0".into(), "1".into()];
        for (m, b) in &func.states {
            cells.extend(["lognormal".to_string(), num(*m), num(*b), String::new()]);
        }
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// Writes every file of `a` into `out` (created), with the exports `exports`; returns
/// the file names written.
pub fn write(a: &Assessment, out: &Path, exports: &[Export]) -> Result<Vec<String>> {
    std::fs::create_dir_all(out)?;
    let mut files = Vec::new();
    let mut put = |name: &str, text: String| -> Result<()> {
        write_atomic(&out.join(name), text)?;
        files.push(name.to_string());
        Ok(())
    };
    put("assess.csv", assess_csv(a))?;
    put("curves.csv", curves_csv(a))?;
    if let Some(s) = surrogate_csv(a) {
        put("surrogate.csv", s)?;
    }
    let (funcs, notes) = functions(a);
    if !exports.is_empty() && funcs.is_empty() {
        crate::bail!("--export: no taxonomy can be exported ({})", notes.join("; "));
    }
    for e in exports {
        match e {
            Export::Nrml => put("fragility.xml", nrml(a, &funcs))?,
            Export::Pelicun => put("fragility_pelicun.csv", pelicun(a, &funcs))?,
        }
    }
    let notes = if exports.is_empty() { Vec::new() } else { notes };
    put("decision.json", serde_json::to_string_pretty(&decision_json(a, &notes))? + "\n")?;
    Ok(files)
}
