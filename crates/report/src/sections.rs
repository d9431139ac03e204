//! Stages 6-7: fragility curves, the slenderness design, figures and `report.md`.

use crate::plot::{Chart, Series, Style, render_svg};
use rockfrag_fragility::{
    Capacities, CommonNormals, CurvePoint, Method, ModelSet, SampleCase, alpha_sweep, common_normals,
    fragility_curves_with, pgv_levels,
};
use rockfrag_study::Result;
use rockfrag_study::fit::{Learned, ModelReport};
use std::f64::consts::PI;
use std::fmt::Write;
use std::path::Path;

/// The paper's published values, for side-by-side tables.
#[derive(Debug)]
pub struct PaperValues;

impl PaperValues {
    /// (key, equation, CV metric text, error term text); the printed coefficients are
    /// those of `rockfrag_fragility::ModelSet::paper`.
    pub const EQS: [(&'static str, &'static str, &'static str, &'static str); 6] = [
        ("p_uplift", "Eq. (10)", "accuracy 94 %, recall 96 %", "-"),
        ("p_overturn_given_uplift", "Eq. (11)", "accuracy 81 %, recall 81 % (w = 0.9 n1/n2)", "-"),
        ("drift_full_contact", "Eq. (12)", "CV R^2 0.81", "variance 0.18"),
        ("drift_rocking", "Eq. (13)", "CV R^2 0.89", "variance 0.03"),
        ("theta_rocking", "Eq. (14)", "CV R^2 0.72", "variance 0.40"),
        ("drift_asbuilt", "Eq. (15)", "CV R^2 0.90", "dispersion 0.35 (variance 0.1225)"),
    ];
}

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

fn g3(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() < 1e-3 || x.abs() >= 1e4 {
        format!("{x:.3e}")
    } else {
        format!("{x:.3}")
    }
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// Fragility computations shared by the figures and the design table.
#[derive(Debug)]
pub struct Curves<'a> {
    /// PGV levels.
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

/// The 90 % percentile band (5 %, 95 %) of column `f` over replicate curves.
pub fn band_of(reps: &[Vec<CurvePoint>], f: fn(&CurvePoint) -> f64) -> Vec<(f64, f64, f64)> {
    if reps.is_empty() {
        return Vec::new();
    }
    let vals: Vec<Vec<f64>> = reps.iter().map(|c| c.iter().map(f).collect()).collect();
    let (lo, hi) = rockfrag_learn::bootstrap::percentile_band(&vals, 0.05, 0.95);
    reps[0].iter().zip(lo.iter().zip(&hi)).map(|(p, (l, h))| (p.pgv_m_s, *l, *h)).collect()
}

/// The shaded 90 % bootstrap band of column `f`.
pub fn shade(reps: &[Vec<CurvePoint>], f: fn(&CurvePoint) -> f64, color: usize) -> Series {
    crate::plot::band(&band_of(reps, f), Some(color))
}

fn paired(mut s: Series, color: usize) -> Series {
    s.color = Some(color);
    s
}

fn line(name: &str, pts: &[CurvePoint], f: fn(&CurvePoint) -> f64, style: Style) -> Series {
    Series { name: name.into(), points: pts.iter().map(|p| (p.pgv_m_s, f(p))).collect(), style, color: None }
}

fn prob_chart(title: &str, series: Vec<Series>) -> Chart {
    Chart::fragility(title, series)
}

fn save(dir: &Path, name: &str, chart: &Chart) -> Result<String> {
    rockfrag_study::run::write_atomic(&dir.join(name), &render_svg(chart))?;
    Ok(name.to_string())
}

/// Figures 10-21 into `dir`; returns markdown that embeds them.
pub fn figures(
    dir: &Path,
    learned: &Learned,
    others: &[(rockfrag_dynamics::ImpactRule, Learned)],
    curves: &Curves,
    data: &crate::Observed,
    stepwise_boot: &[ModelSet],
) -> Result<String> {
    let mut md = String::new();
    let fitted = &learned.paper_form;
    let paper = ModelSet::paper();
    let base = SampleCase::default();
    // Fig. 10 and 12: class probabilities with the data.
    let mut s10 = Vec::new();
    let mut s12 = Vec::new();
    for (k, (a, name)) in [(PI / 30.0, "pi/30"), (PI / 15.0, "pi/15"), (PI / 8.0, "pi/8")].into_iter().enumerate() {
        let case = SampleCase { alpha_rad: a, ..base };
        let c = curves.at(fitted, &case)?;
        let rc = curves.replicates(&case)?;
        s10.push(shade(&rc, |p| p.p_uplift, k));
        s12.push(shade(&rc, |p| p.p_overturn_given_uplift, k));
        s10.push(paired(line(&format!("P(U), alpha = {name}"), &c, |p| p.p_uplift, Style::Line), k));
        s12.push(paired(line(&format!("P(O|U), alpha = {name}"), &c, |p| p.p_overturn_given_uplift, Style::Line), k));
        let c = curves.at(&paper, &SampleCase { alpha_rad: a, ..base })?;
        s10.push(paired(line(&format!("Eq. (10), alpha = {name}"), &c, |p| p.p_uplift, Style::Dashed), k));
        s12.push(paired(
            line(&format!("Eq. (11), alpha = {name}"), &c, |p| p.p_overturn_given_uplift, Style::Dashed),
            k,
        ));
    }
    s10.push(Series {
        name: "cases: uplift 1 / contact 0".into(),
        points: data.uplift.clone(),
        style: Style::Points,
        color: None,
    });
    s12.push(Series {
        name: "uplifted: overturn 1 / rock 0".into(),
        points: data.overturn.clone(),
        style: Style::Points,
        color: None,
    });
    let f10 =
        save(dir, "fig10_p_uplift.svg", &prob_chart("Fig. 10: P(U), refitted (solid) and Eq. (10) (dashed)", s10))?;
    let f12 =
        save(dir, "fig12_p_overturn.svg", &prob_chart("Fig. 12: P(O|U), refitted (solid) and Eq. (11) (dashed)", s12))?;
    // Fig. 11: weight sensitivity.
    let empty = (
        Vec::new(),
        rockfrag_learn::WeightPoint { factor: f64::NAN, weight: f64::NAN, accuracy: f64::NAN, recall: f64::NAN },
    );
    let (pts, best) = learned.weights.as_ref().unwrap_or(&empty);
    let f11 = save(
        dir,
        "fig11_weight_sensitivity.svg",
        &Chart {
            title: format!(
                "Fig. 11: P(O|U) weight sensitivity (balance {:.2} at {:.2} n0/n1)",
                0.5 * (best.accuracy + best.recall),
                best.factor
            ),
            x_label: "weight factor / (n0/n1)".into(),
            y_label: "5-fold CV rate".into(),
            x_log: false,
            y_range: Some((0.0, 1.0)),
            x_range: None,
            diagonal: false,
            series: vec![
                Series {
                    name: "accuracy".into(),
                    points: pts.iter().map(|p| (p.factor, p.accuracy)).collect(),
                    style: Style::Line,
                    color: None,
                },
                Series {
                    name: "recall".into(),
                    points: pts.iter().map(|p| (p.factor, p.recall)).collect(),
                    style: Style::Line,
                    color: None,
                },
            ],
        },
    )?;
    let _ = writeln!(md, "![Fig. 10]({f10})\n\n![Fig. 11]({f11})\n\n![Fig. 12]({f12})\n");
    // Predicted versus actual (out-of-fold): Figs. 13, 15, 18, 20.
    for (key, file, title) in [
        ("drift_full_contact", "fig13_pred_vs_actual_drift_fc.svg", "Fig. 13: ln(u_max/H_e), full contact"),
        ("drift_rocking", "fig15_pred_vs_actual_drift_r.svg", "Fig. 15: ln(u_max/H_e), rocking"),
        ("theta_rocking", "fig18_pred_vs_actual_theta_r.svg", "Fig. 18: ln(theta_max/alpha), rocking"),
        ("drift_asbuilt", "fig20_pred_vs_actual_asbuilt.svg", "Fig. 20: ln(u_max/H_e), as-built"),
    ] {
        let mut series = Vec::new();
        for reps in [&learned.paper_form_reports, &learned.stepwise_reports] {
            if let Some(m) = reps.iter().find(|m| m.key == key) {
                series.push(Series {
                    name: format!("{} (CV R^2 {:.2})", m.how, m.cv_r2.unwrap_or(f64::NAN)),
                    points: m.oof.iter().map(|(p, a)| (*a, *p)).collect(),
                    style: Style::Points,
                    color: None,
                });
            }
        }
        let f = save(
            dir,
            file,
            &Chart {
                title: format!("{title}: 5-fold out-of-fold prediction"),
                x_label: "actual (ln)".into(),
                y_label: "predicted (ln)".into(),
                x_log: false,
                y_range: None,
                x_range: None,
                diagonal: true,
                series,
            },
        )?;
        let _ = writeln!(md, "![{title}]({f})\n");
    }
    // Fig. 14: P(CD|FC) at H_e = 7.9 m for five omega_n.
    let mut s14 = Vec::new();
    for (k, wn) in [5.0, 7.5, 10.0, 15.0, 20.0].into_iter().enumerate() {
        let case = SampleCase { omega_n_rad_s: wn, ..base };
        let c = curves.at(fitted, &case)?;
        s14.push(shade(&curves.replicates(&case)?, |p| p.p_cd_fc, k));
        s14.push(paired(line(&format!("w_n = {wn} rad/s"), &c, |p| p.p_cd_fc, Style::Line), k));
        let c = curves.at(&paper, &SampleCase { omega_n_rad_s: wn, ..base })?;
        s14.push(paired(line(&format!("Eq. (12), w_n = {wn} rad/s"), &c, |p| p.p_cd_fc, Style::Dashed), k));
    }
    let f14 = save(
        dir,
        "fig14_p_cd_fc.svg",
        &prob_chart("Fig. 14: P(CD|FC), slight damage, H_e = 7.9 m (dashed: the paper's)", s14),
    )?;
    // Fig. 16: P(CD|R) with alpha and with omega_n.
    let mut s16 = Vec::new();
    for (k, (a, name)) in
        [(PI / 30.0, "pi/30"), (PI / 15.0, "pi/15"), (PI / 10.0, "pi/10"), (PI / 8.0, "pi/8")].into_iter().enumerate()
    {
        let case = SampleCase { alpha_rad: a, ..base };
        let c = curves.at(fitted, &case)?;
        s16.push(shade(&curves.replicates(&case)?, |p| p.p_cd_r, k));
        s16.push(paired(line(&format!("alpha = {name}"), &c, |p| p.p_cd_r, Style::Line), k));
        let c = curves.at(&paper, &SampleCase { alpha_rad: a, ..base })?;
        s16.push(paired(line(&format!("Eq. (13), alpha = {name}"), &c, |p| p.p_cd_r, Style::Dashed), k));
    }
    for (k, wn) in [5.0, 20.0].into_iter().enumerate() {
        let c = curves.at(fitted, &SampleCase { omega_n_rad_s: wn, ..base })?;
        s16.push(paired(line(&format!("w_n = {wn} rad/s (alpha pi/15)"), &c, |p| p.p_cd_r, Style::Points), 4 + k));
    }
    let f16 = save(dir, "fig16_p_cd_r.svg", &prob_chart("Fig. 16: P(CD|R), slight damage (dashed: the paper's)", s16))?;
    // Fig. 19: P(ID|R) with alpha, f_r, omega_v, CAV_2.
    let mut s19 = Vec::new();
    for (k, (a, name)) in [(PI / 30.0, "pi/30"), (PI / 15.0, "pi/15"), (PI / 8.0, "pi/8")].into_iter().enumerate() {
        let case = SampleCase { alpha_rad: a, ..base };
        let c = curves.at(fitted, &case)?;
        s19.push(shade(&curves.replicates(&case)?, |p| p.p_id_r, k));
        s19.push(paired(line(&format!("alpha = {name}"), &c, |p| p.p_id_r, Style::Line), k));
        let c = curves.at(&paper, &SampleCase { alpha_rad: a, ..base })?;
        s19.push(paired(line(&format!("Eq. (14), alpha = {name}"), &c, |p| p.p_id_r, Style::Dashed), k));
    }
    for (j, (k, name)) in [(1.0, "w_v = f_r"), (10.0, "w_v = 10 f_r")].into_iter().enumerate() {
        let c = curves.at(fitted, &SampleCase { omega_v_rad_s: k * base.fr_rad_s, ..base })?;
        s19.push(paired(line(name, &c, |p| p.p_id_r, Style::Points), 3 + j));
    }
    for (j, cav) in [1.0, 10.0].into_iter().enumerate() {
        let c = curves.at(fitted, &SampleCase { cav2_m_s: cav, ..base })?;
        s19.push(paired(line(&format!("CAV_2 = {cav} m/s"), &c, |p| p.p_id_r, Style::Points), 5 + j));
    }
    let f19 = save(
        dir,
        "fig19_p_id_r.svg",
        &prob_chart("Fig. 19: P(ID|R), theta_max/alpha = 0.25 (dashed: the paper's)", s19),
    )?;
    let _ = writeln!(md, "![Fig. 14]({f14})\n\n![Fig. 16]({f16})\n\n![Fig. 19]({f19})\n");
    // Fig. 21: rocking versus as-built for 8 alpha, per model set.
    let mut sets: Vec<(String, &ModelSet)> =
        vec![("study paper form".into(), &learned.paper_form), ("study stepwise".into(), &learned.stepwise)];
    let corrected = ModelSet::paper_corrected();
    sets.push(("paper (as printed)".into(), &paper));
    sets.push(("paper_corrected".into(), &corrected));
    for (r, a) in others {
        sets.push((format!("study paper form, impact rule {}", r.as_str()), &a.paper_form));
    }
    let _ = writeln!(
        md,
        "Fig. 21 (one pair of panels per model set: overturning against as-built DS4, column damage against as-built DS1):\n"
    );
    for (label, set) in sets {
        let mut so = Vec::new();
        let mut sc = Vec::new();
        let mut first = None;
        let reps_of: Option<&[ModelSet]> = if std::ptr::eq(set, &learned.paper_form) {
            Some(curves.boot)
        } else if std::ptr::eq(set, &learned.stepwise) {
            Some(stepwise_boot)
        } else {
            None
        };
        let banded = reps_of.is_some_and(|r| !r.is_empty());
        for (k, (a, name)) in FIG21_ALPHAS.into_iter().enumerate() {
            let case = SampleCase { alpha_rad: a, ..base };
            let c = curves.at(set, &case)?;
            if banded {
                let rc = curves.replicates_of(reps_of.unwrap_or_default(), &case)?;
                so.push(shade(&rc, |p| p.p_overturn, k));
                sc.push(shade(&rc, |p| p.p_column, k));
            }
            so.push(paired(line(&format!("P_O, alpha = {name}"), &c, |p| p.p_overturn, Style::Line), k));
            sc.push(paired(line(&format!("P_C, alpha = {name}"), &c, |p| p.p_column, Style::Line), k));
            first.get_or_insert(c);
        }
        let c = first.expect("eight alphas");
        let n = FIG21_ALPHAS.len();
        if banded {
            let rc = curves.replicates_of(reps_of.unwrap_or_default(), &base)?;
            so.push(shade(&rc, |p| p.asbuilt[3], n));
            sc.push(shade(&rc, |p| p.asbuilt[0], n));
        }
        so.push(paired(line("as-built DS4", &c, |p| p.asbuilt[3], Style::Dashed), n));
        sc.push(paired(line("as-built DS1", &c, |p| p.asbuilt[0], Style::Dashed), n));
        let slug: String = label.chars().map(|ch| if ch.is_ascii_alphanumeric() { ch } else { '_' }).collect();
        let fo = save(
            dir,
            &format!("fig21_{slug}_overturn.svg"),
            &prob_chart(&format!("Fig. 21: overturning vs as-built DS4, {label}"), so),
        )?;
        let fc = save(
            dir,
            &format!("fig21_{slug}_column.svg"),
            &prob_chart(&format!("Fig. 21: column damage vs as-built DS1, {label}"), sc),
        )?;
        let _ = writeln!(md, "![Fig. 21 {label}]({fo})\n\n![Fig. 21 {label}]({fc})\n");
    }
    Ok(md)
}

/// The design sweep for a model set: (table rows, admissible range).
pub fn design(
    models: &ModelSet,
    caps: &Capacities,
    pgvs: &[f64],
) -> Result<(Vec<rockfrag_fragility::DesignPoint>, rockfrag_fragility::AdmissibleRange)> {
    let alphas: Vec<f64> = (0..=45).map(|i| PI / 30.0 + (PI / 8.0 - PI / 30.0) * i as f64 / 45.0).collect();
    Ok(alpha_sweep(models, caps, &SampleCase::default(), &alphas, pgvs, Method::ClosedForm)?)
}

/// A coefficient table of one model against the paper.
pub fn coefficient_table(m: &ModelReport) -> String {
    let mut s = String::new();
    let paper = ModelSet::paper().coefficients(&m.key);
    let _ = writeln!(s, "| term | this study | std. error | p-value | paper |");
    let _ = writeln!(s, "| --- | --- | --- | --- | --- |");
    let mut terms = vec!["intercept".to_string()];
    terms.extend(m.predictors.iter().cloned());
    for (k, t) in terms.iter().enumerate() {
        let pv = if m.how.starts_with("paper form") {
            paper.as_ref().and_then(|p| p.get(k)).map(|v| format!("{v}")).unwrap_or_default()
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "| `{t}` | {} | {} | {} | {pv} |",
            g3(m.coefficients[k]),
            g3(m.std_errors[k]),
            g3(m.p_values[k])
        );
    }
    s
}

/// Performance line of one model.
pub fn performance(m: &ModelReport) -> String {
    if let Some(i) = m.how.find("Firth") {
        return format!("{} [{}]", performance_numbers(m), &m.how[i..]);
    }
    performance_numbers(m)
}

fn performance_numbers(m: &ModelReport) -> String {
    match (m.cv_r2, m.cv_accuracy_recall) {
        (Some(r2), _) => format!(
            "n = {}, R^2 = {:.3}, 5-fold CV R^2 = {:.3}, residual variance = {:.3}{}",
            m.n,
            m.r2.unwrap_or(f64::NAN),
            r2,
            m.residual_variance.unwrap_or(f64::NAN),
            if m.dropped_rows > 0 {
                format!(
                    " ({} of {} rows dropped: a predictor of the form is ln 0 there, e.g. CAV_2 = 0 for a motion that never exceeds g tan(alpha))",
                    m.dropped_rows,
                    m.n + m.dropped_rows
                )
            } else {
                String::new()
            }
        ),
        (None, Some((a, r))) => format!(
            "n = {}, accuracy {} / recall {} on the fitted data, 5-fold CV accuracy {} / recall {}{}",
            m.n,
            pct(m.accuracy_recall.map_or(f64::NAN, |x| x.0)),
            pct(m.accuracy_recall.map_or(f64::NAN, |x| x.1)),
            pct(a),
            pct(r),
            m.minority_weight.map(|w| format!(", minority weight {w:.2}")).unwrap_or_default()
        ),
        _ => String::new(),
    }
}

/// PGV levels of the config.
pub fn levels(cfg: &rockfrag_study::config::StudyConfig) -> Result<Vec<f64>> {
    Ok(pgv_levels(cfg.pgv_from_m_s, cfg.pgv_to_m_s, cfg.pgv_levels)?)
}

/// Monte Carlo against the closed form on one curve set: the largest difference of the
/// Monte Carlo-estimated probabilities (P(CD|FC), P(CD|R), P(ID|R), as-built DS1-DS4)
/// over the levels, and that difference in binomial standard errors sqrt(p (1 - p) / N).
pub fn mc_against_closed(
    models: &ModelSet,
    caps: &Capacities,
    case: &SampleCase,
    pgvs: &[f64],
    samples: usize,
    seed: u64,
) -> Result<(f64, f64, String)> {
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
    Ok((worst, worst_se, at))
}

/// A named probability column of a curve point.
pub type Column = fn(&CurvePoint) -> f64;

/// `fragility.csv`: the curves `pts` with, per probability column, `<column>_lo` and
/// `<column>_hi`, the 5 % and 95 % percentiles over the replicate curves `reps` (empty
/// cells without replicates). The one writer of the study's `fragility.csv` and of
/// `rockfrag fragility --bootstrap-cases`.
pub fn banded_curves_csv(pts: &[CurvePoint], reps: &[Vec<CurvePoint>]) -> String {
    use rockfrag_study::format::num;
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
    cfg: &rockfrag_study::StudyConfig,
    table: &rockfrag_study::fit::Table,
    case: &SampleCase,
    pgvs: &[f64],
) -> Result<String> {
    use rockfrag_study::fit;
    rockfrag_learn::bootstrap::check_replicates(cfg.bootstrap)?;
    let learned = fit::learn(cfg, table, fit::Rule::Main)?;
    let boot = fit::bootstrap(cfg, table, fit::Rule::Main, &learned)?;
    let caps = Capacities::default();
    let curves = Curves::new(pgvs.to_vec(), Method::ClosedForm, &caps, &boot.paper_form);
    Ok(banded_curves_csv(&curves.at(&learned.paper_form, case)?, &curves.replicates(case)?))
}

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

/// The bootstrap section: `fragility.csv` (the Fig. 21 bridge's curves of the
/// paper-form refit with `<column>_lo` and `<column>_hi`, the 5 % and 95 % bootstrap
/// percentiles), the admissible slenderness over the replicates, and which conclusions
/// survive resampling. Returns the report's markdown.
pub fn uncertainty(
    dir: &Path,
    learned: &Learned,
    boot: &rockfrag_study::fit::Bootstrap,
    curves: &Curves,
    caps: &Capacities,
    pgvs: &[f64],
    reselect: bool,
) -> Result<String> {
    use rayon::prelude::*;
    let mut md = String::new();
    let b = boot.paper_form.len();
    let base = SampleCase::default();
    let c = curves.at(&learned.paper_form, &base)?;
    let reps = curves.replicates(&base)?;
    rockfrag_study::run::write_atomic(&dir.join("fragility.csv"), &banded_curves_csv(&c, &reps))?;
    // Admissible slenderness over the replicates.
    let base_pts = design(&learned.paper_form, caps, pgvs)?;
    let per: Vec<(Vec<bool>, rockfrag_fragility::AdmissibleRange)> = boot
        .paper_form
        .par_iter()
        .map(|m| design(m, caps, pgvs).map(|(pts, r)| (pts.iter().map(|p| p.admissible).collect(), r)))
        .collect::<Result<_>>()?;
    let n_alpha = base_pts.0.len();
    let share: Vec<f64> = (0..n_alpha).map(|k| per.iter().filter(|p| p.0[k]).count() as f64 / b as f64).collect();
    let nonempty: Vec<(f64, f64)> = per.iter().filter_map(|p| p.1).collect();
    let q = |v: &mut Vec<f64>, p: f64| {
        v.sort_by(f64::total_cmp);
        rockfrag_learn::bootstrap::quantile_sorted(v, p)
    };
    let _ = writeln!(md, "\n## Uncertainty: case-resampling bootstrap\n");
    let _ = writeln!(
        md,
        "Every model of the study was refitted on each of B = {b} resamples of the cases ({}; {} logistic refits of separated resamples used Firth's penalised likelihood; {} resamples were left out because a class was too small for a refit or not even Firth's fit converged on their separated minority class). Every fragility figure shades the 90 % band (5 % to 95 % of the replicate curves) of the paper-form refit; `fragility.csv` holds the Fig. 21 bridge's curves with `<column>_lo` and `<column>_hi`.\n",
        if reselect {
            "paper forms with their predictors fixed, the stepwise selection rerun in every resample"
        } else {
            "predictors and minority weight of every model fixed"
        },
        boot.firth_refits,
        boot.skipped
    );
    let frac = nonempty.len() as f64 / b as f64;
    let _ = writeln!(
        md,
        "Admissible slenderness (paper form, section 5 criterion): this study's estimate {}; a non-empty admissible range in {:.0} % of the resamples.",
        match base_pts.1 {
            Some((a0, a1)) => format!("pi/{:.1} to pi/{:.1}", PI / a0, PI / a1),
            None => "none".into(),
        },
        100.0 * frac
    );
    if !nonempty.is_empty() {
        let mut lo: Vec<f64> = nonempty.iter().map(|r| r.0).collect();
        let mut hi: Vec<f64> = nonempty.iter().map(|r| r.1).collect();
        let (l5, l95, h5, h95) = (q(&mut lo, 0.05), q(&mut lo, 0.95), q(&mut hi, 0.05), q(&mut hi, 0.95));
        let _ = writeln!(
            md,
            " Among those, the lower end lies between pi/{:.1} and pi/{:.1} and the upper end between pi/{:.1} and pi/{:.1} (5-95 %).",
            PI / l5,
            PI / l95,
            PI / h5,
            PI / h95
        );
    }
    let sw_nonempty = boot
        .stepwise
        .par_iter()
        .map(|m| design(m, caps, pgvs).map(|(_, r)| r.is_some()))
        .collect::<Result<Vec<bool>>>()?
        .iter()
        .filter(|x| **x)
        .count();
    let _ = writeln!(
        md,
        " For the stepwise models (this study: {}), a non-empty range in {:.0} % of the resamples.",
        match design(&learned.stepwise, caps, pgvs)?.1 {
            Some((a0, a1)) => format!("pi/{:.1} to pi/{:.1}", PI / a0, PI / a1),
            None => "none".into(),
        },
        100.0 * sw_nonempty as f64 / boot.stepwise.len().max(1) as f64
    );
    let _ = writeln!(md, "\n| alpha | share of resamples in which alpha is admissible |\n| --- | --- |");
    for (k, p) in base_pts.0.iter().enumerate().step_by(5) {
        let _ = writeln!(md, "| pi/{:.1} | {:.2} |", PI / p.alpha_rad, share[k]);
    }
    // Which conclusions survive resampling.
    let pgv_at = |x: f64| {
        c.iter()
            .enumerate()
            .min_by(|a, b| (a.1.pgv_m_s - x).abs().total_cmp(&(b.1.pgv_m_s - x).abs()))
            .map(|(i, _)| i)
            .unwrap_or(0)
    };
    let i5 = pgv_at(0.5);
    let col_lower = reps.iter().filter(|r| r[i5].p_column < r[i5].asbuilt[0]).count() as f64 / b as f64;
    let ov_lower = reps.iter().filter(|r| r[i5].p_overturn < r[i5].asbuilt[3]).count() as f64 / b as f64;
    let _ = writeln!(md, "\nConclusions at PGV = {:.2} m/s for the Fig. 21 bridge (alpha = pi/15):\n", c[i5].pgv_m_s);
    let verdict = |x: f64| {
        if x >= 0.95 {
            "survives resampling"
        } else if x <= 0.05 {
            "reversed in resampling"
        } else {
            "does not survive resampling"
        }
    };
    let _ = writeln!(
        md,
        "- rocking column damage P_C below as-built DS1: {:.0} % of resamples ({})",
        100.0 * col_lower,
        verdict(col_lower)
    );
    let _ = writeln!(
        md,
        "- rocking overturning P_O below as-built DS4: {:.0} % of resamples ({})",
        100.0 * ov_lower,
        verdict(ov_lower)
    );
    let _ =
        writeln!(md, "- an admissible slenderness exists: {:.0} % of resamples ({})\n", 100.0 * frac, verdict(frac));
    md.push_str(&risk_section(learned, boot)?);
    Ok(md)
}

/// Mean annual frequencies of the Fig. 21 bridge on the example hazard curve, rocking
/// against as-built, with the 5-95 % bootstrap range.
fn risk_section(learned: &Learned, boot: &rockfrag_study::fit::Bootstrap) -> Result<String> {
    use rayon::prelude::*;
    let hazard = rockfrag_fragility::HazardCurve::example();
    let base = SampleCase::default();
    let main = rockfrag_fragility::damage_state_rates(&learned.paper_form, &base, &hazard)?;
    let reps: Vec<Vec<(String, f64)>> = boot
        .paper_form
        .par_iter()
        .map(|m| rockfrag_fragility::damage_state_rates(m, &base, &hazard).map_err(Into::into))
        .collect::<Result<_>>()?;
    let mut md = String::from(
        "## Risk: mean annual frequency on the example hazard curve\n\nThe Fig. 21 bridge (alpha = pi/15) of the paper-form refit on the example PGV hazard curve (`crates/fragility/data/hazard_example_pgv.md`: a documented PSHA of a hypothetical site 10 km from a characteristic M 7.0 fault, BSSA14), lambda = integral of P(DS | PGV) |d lambda_PGV| (`rockfrag risk`), with the bootstrap's 5-95 % range.\n\n| damage state | annual rate | 5-95 % | 50-year probability |\n| --- | --- | --- | --- |\n",
    );
    for (k, (name, l)) in main.iter().enumerate() {
        let mut v: Vec<f64> = reps.iter().map(|r| r[k].1).collect();
        v.sort_by(f64::total_cmp);
        let (lo, hi) = (
            rockfrag_learn::bootstrap::quantile_sorted(&v, 0.05),
            rockfrag_learn::bootstrap::quantile_sorted(&v, 0.95),
        );
        let _ = writeln!(
            md,
            "| {name} | {l:.3e} | {lo:.2e} to {hi:.2e} | {:.4} |",
            rockfrag_fragility::probability_in_years(*l, 50.0)
        );
    }
    let get = |k: &str| main.iter().find(|m| m.0 == k).map(|m| m.1).unwrap_or(f64::NAN);
    let _ = writeln!(
        md,
        "\nRocking column damage (DS1) against the as-built column's DS1: {:.2e} against {:.2e} a year; rocking overturning against as-built collapse (DS4): {:.2e} against {:.2e}.\n",
        get("rocking_column_ds1"),
        get("asbuilt_ds1"),
        get("rocking_overturn"),
        get("asbuilt_ds4")
    );
    Ok(md)
}
