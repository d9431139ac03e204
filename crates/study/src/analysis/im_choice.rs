//! Which IM to condition on: efficiency and sufficiency of candidate IMs for each
//! demand model (Luco and Cornell 2007; Padgett, Nielson and DesRoches 2008).
//!
//! Efficiency: the dispersion beta_D|IM, the residual standard deviation of the one-IM
//! regression ln EDP = a + b ln IM over the model's cases (smaller is more efficient).
//! Sufficiency: the p-value of the slope of those residuals regressed on the scenario's
//! magnitude M, on ln R_rup (where the motion set records them) and on the scale factor
//! ln SF (a p-value above 0.05: no evidence that the residuals depend on it).

use crate::Result;
use crate::run::Inputs;
use crate::table::Table;
use rockfrag_dynamics::ResponseClass;
use rockfrag_learn::{Dataset, fit_ols};
use rockfrag_motions::{STANDARD_GRAVITY_M_S2, sa_at_period_m_s2};
use serde::Serialize;

/// One row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct ImRow {
    /// IM name.
    pub im: String,
    /// beta_D|IM.
    pub beta: f64,
    /// p-values of the residuals against M, ln R and ln SF (None: not available).
    #[serde(serialize_with = "super::named::sufficiency")]
    pub p: [Option<f64>; 3],
}

fn slope_p(x: &[f64], r: &[f64]) -> Option<f64> {
    let ok: Vec<usize> = (0..x.len()).filter(|&i| x[i].is_finite() && r[i].is_finite()).collect();
    if ok.len() < 10 {
        return None;
    }
    let xs: Vec<f64> = ok.iter().map(|&i| x[i]).collect();
    let spread = xs.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)) - xs.iter().fold(f64::INFINITY, |m, v| m.min(*v));
    if spread <= 1e-12 {
        return None;
    }
    let d = Dataset::new(vec!["x".into(), "r".into()], vec![xs, ok.iter().map(|&i| r[i]).collect()]).ok()?;
    fit_ols(&d, "r", &["x".into()]).ok().map(|f| f.p_values[1])
}

/// Sa(T_n) of each case's scaled motion, g (5 % damping).
pub fn sa_tn(inp: &Inputs) -> Result<Vec<f64>> {
    use rayon::prelude::*;
    inp.cases
        .par_iter()
        .map(|c| {
            let tn = inp.bridges[c.bridge_id].props.tn_s;
            Ok(sa_at_period_m_s2(&inp.records[c.record_index], tn, 0.05)? * c.scale_factor / STANDARD_GRAVITY_M_S2)
        })
        .collect()
}

/// The candidate IMs of one demand model, sorted by beta (None: too few cases).
#[derive(Debug, Clone, Serialize)]
pub struct ImModel {
    /// The demand model (`drift given full contact, Eq. (12)`, ...).
    pub model: String,
    /// Its cases.
    pub cases: usize,
    /// The rows, most efficient first; None when fewer than 15 cases.
    pub rows: Option<Vec<ImRow>>,
}

/// Where the best PGV-based IM stands for one model.
#[derive(Debug, Clone, Serialize)]
pub struct PgvVerdict {
    /// The demand model.
    pub model: String,
    /// The best PGV-based IM.
    pub pgv_im: String,
    /// Its rank by beta (1 = most efficient).
    pub rank: usize,
    /// IMs ranked.
    pub of: usize,
    /// Its beta.
    pub beta: f64,
    /// The most efficient IM and its beta.
    pub best_im: String,
    /// beta of the most efficient IM.
    pub best_beta: f64,
    /// No p-value at or below 0.05.
    pub sufficient: bool,
}

/// Efficiency and sufficiency of candidate IMs.
#[derive(Debug, Clone, Serialize)]
pub struct ImChoice {
    /// Per demand model.
    pub models: Vec<ImModel>,
    /// PGV's standing per model.
    pub verdicts: Vec<PgvVerdict>,
}

/// The efficiency and sufficiency tables of every demand model.
pub fn im_choice(t: &Table, inp: &Inputs) -> Result<ImChoice> {
    let class = t.class("class")?;
    let (drift, theta, asb) = (t.f("drift_ratio")?, t.f("theta_ratio")?, t.f("asbuilt_drift_ratio")?);
    let (alpha, fr, wn, he) = (t.f("alpha_rad")?, t.f("fr_rad_s")?, t.f("omega_n_rad_s")?, t.f("he_m")?);
    let sf = t.f("scale_factor")?;
    let g = STANDARD_GRAVITY_M_S2;
    // Scenario M and R of each case's record, from its motions.csv row.
    let by_name: std::collections::HashMap<&str, &Vec<String>> =
        inp.motion_rows.iter().map(|r| (r[0].as_str(), r)).collect();
    let rec = t.text("record")?;
    let mr = |col: usize| -> Vec<f64> {
        rec.iter()
            .map(|n| by_name.get(*n).and_then(|r| r.get(col)).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN))
            .collect()
    };
    let h = crate::motion_set::header();
    let at = |n: &str| h.iter().position(|c| c == n).expect("a motions.csv column");
    let (m, r_km) = (mr(at("magnitude")), mr(at("rrup_km")));
    let ln_r: Vec<f64> = r_km.iter().map(|x| if *x > 0.0 { x.ln() } else { f64::NAN }).collect();
    let ln_sf: Vec<f64> = sf.iter().map(|x| x.ln()).collect();
    let sat = sa_tn(inp)?;
    let col = |k: &str| t.f(k);
    let (pga, pgv, sa1, sa02, cav, cav2, ar, iv) = (
        col("pga_g")?,
        col("pgv_m_s")?,
        col("sa_1p0_g")?,
        col("sa_0p2_g")?,
        col("cav_m_s")?,
        col("cav2_m_s")?,
        col("arias_m_s")?,
        col("iv_m2_s")?,
    );
    let n = pgv.len();
    let ims: Vec<(&str, Vec<f64>)> = vec![
        ("PGA", pga.to_vec()),
        ("PGV", pgv.to_vec()),
        ("Sa(T_n)", sat.clone()),
        ("Sa(1.0 s)", sa1.to_vec()),
        ("Sa(0.2 s)", sa02.to_vec()),
        ("CAV", cav.to_vec()),
        ("CAV_2", cav2.to_vec()),
        ("Arias", ar.to_vec()),
        ("I_V", iv.to_vec()),
        ("PGV / (g tan alpha)", (0..n).map(|i| pgv[i] / (g * alpha[i].tan())).collect()),
        ("f_r PGV / (g tan alpha)", (0..n).map(|i| fr[i] * pgv[i] / (g * alpha[i].tan())).collect()),
        ("PGV / (w_n H_e)", (0..n).map(|i| pgv[i] / (wn[i] * he[i])).collect()),
        ("PGV / (f_r H_e)", (0..n).map(|i| pgv[i] / (fr[i] * he[i])).collect()),
        ("Sa(T_n) / (g tan alpha)", (0..n).map(|i| sat[i] / alpha[i].tan()).collect()),
        ("Sa(T_n) / (w_n^2 H_e): the elastic drift", (0..n).map(|i| sat[i] * g / (wn[i] * wn[i] * he[i])).collect()),
    ];
    let models: Vec<(&str, Vec<usize>, Vec<f64>)> = vec![
        (
            "drift given full contact, Eq. (12)",
            (0..n).filter(|&i| class[i] == Some(ResponseClass::FullContact)).collect(),
            drift.iter().map(|v| v.ln()).collect(),
        ),
        (
            "drift given rocking, Eq. (13)",
            (0..n).filter(|&i| class[i] == Some(ResponseClass::Rocking)).collect(),
            drift.iter().map(|v| v.ln()).collect(),
        ),
        (
            "uplift ratio given rocking, Eq. (14)",
            (0..n).filter(|&i| class[i] == Some(ResponseClass::Rocking)).collect(),
            theta.iter().map(|v| v.ln()).collect(),
        ),
        (
            "as-built drift, Eq. (15)",
            (0..n).filter(|&i| class[i].is_some()).collect(),
            asb.iter().map(|v| v.ln()).collect(),
        ),
    ];
    let mut out = Vec::new();
    let mut verdicts = Vec::new();
    for (name, idx, y) in &models {
        if idx.len() < 15 {
            out.push(ImModel { model: name.to_string(), cases: idx.len(), rows: None });
            continue;
        }
        let mut rows: Vec<ImRow> = Vec::new();
        for (im, v) in &ims {
            let ok: Vec<usize> =
                idx.iter().cloned().filter(|&i| v[i] > 0.0 && v[i].is_finite() && y[i].is_finite()).collect();
            if ok.len() < 15 {
                continue;
            }
            let d = Dataset::new(
                vec!["y".into(), "x".into()],
                vec![ok.iter().map(|&i| y[i]).collect(), ok.iter().map(|&i| v[i].ln()).collect()],
            )?;
            let Ok(f) = fit_ols(&d, "y", &["x".into()]) else { continue };
            let res: Vec<f64> = ok.iter().map(|&i| y[i] - f.coefficients[0] - f.coefficients[1] * v[i].ln()).collect();
            let pick = |c: &[f64]| -> Vec<f64> { ok.iter().map(|&i| c[i]).collect() };
            rows.push(ImRow {
                im: im.to_string(),
                beta: f.residual_variance.sqrt(),
                p: [slope_p(&pick(&m), &res), slope_p(&pick(&ln_r), &res), slope_p(&pick(&ln_sf), &res)],
            });
        }
        rows.sort_by(|a, b| a.beta.total_cmp(&b.beta));
        let rank = rows.iter().position(|r| r.im.contains("PGV")).map(|k| k + 1);
        if let (Some(k), Some(best)) = (rank, rows.first()) {
            let pr = &rows[k - 1];
            let sufficient = pr.p.iter().all(|p| p.is_none_or(|v| v > 0.05));
            verdicts.push(PgvVerdict {
                model: name.to_string(),
                pgv_im: pr.im.clone(),
                rank: k,
                of: rows.len(),
                beta: pr.beta,
                best_im: best.im.clone(),
                best_beta: best.beta,
                sufficient,
            });
        }
        out.push(ImModel { model: name.to_string(), cases: idx.len(), rows: Some(rows) });
    }
    Ok(ImChoice { models: out, verdicts })
}
