//! A site assessment's files: `site.json` (everything, with the comparisons),
//! `stripes.csv` (every stripe's records and factors), `targets.csv` (the target and
//! the selection per stripe and period), `scaling_bias.csv`, the figures
//! (`site_spectra.svg`, `site_bias.svg`) and `site.md`, the answer first.

use crate::error::{Result, SiteError};
use crate::pool::Origin;
use crate::run::{Comparison, SiteAssessment};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

fn put(dir: &Path, name: &str, text: &str) -> Result<String> {
    rockfrag_assess::io::write_atomic(&dir.join(name), text)?;
    Ok(name.to_string())
}

fn origin(o: Origin) -> String {
    match o {
        Origin::Recorded => "recorded".into(),
        Origin::Site => "site-scenario".into(),
        Origin::Stripe(l) => format!("stripe-{l}-batch"),
    }
}

/// `alpha` as `0.2094 (pi/15.0)`.
pub fn alpha_text(a: Option<f64>) -> String {
    a.map(|x| format!("{x:.4} rad (pi/{:.1})", PI / x)).unwrap_or_else(|| "none".into())
}

/// An admissible range as text.
pub fn range_text(r: &rockfrag_fragility::AdmissibleRange) -> String {
    match r {
        Some((lo, hi)) if (lo - hi).abs() < 1e-12 => format!("pi/{:.1} ({lo:.4} rad)", PI / lo),
        Some((lo, hi)) => format!("pi/{:.1} to pi/{:.1} ({lo:.4}-{hi:.4} rad)", PI / lo, PI / hi),
        None => "none".into(),
    }
}

/// Writes every file (module docs); returns their names.
pub fn write(s: &SiteAssessment, cmp: &[Comparison], dir: &Path) -> Result<Vec<String>> {
    let mut files = Vec::new();
    let json = serde_json::json!({
        "site": s,
        "decision": s.assessment.decisions[0],
        "comparisons": cmp,
    });
    let text = serde_json::to_string_pretty(&json).map_err(|e| SiteError::Invalid(format!("site.json: {e}")))?;
    files.push(put(dir, "site.json", &text)?);
    let mut c = String::from("stripe,pgv_m_s,record,origin,pulse_like,unscaled_pgv_m_s,scale_factor\n");
    for sel in &s.selections {
        for &(i, f) in &sel.picks {
            let e = &s.pool[i];
            let _ = writeln!(
                c,
                "{},{},{},{},{},{},{f}",
                sel.level,
                sel.level_m_s,
                e.name,
                origin(e.origin),
                e.pulse_like,
                e.pgv_m_s
            );
        }
    }
    files.push(put(dir, "stripes.csv", &c)?);
    let mut t = String::from(
        "stripe,pgv_m_s,period_s,target_mean_ln_sa_g,target_sd_ln_sa,selected_mean_ln_sa_g,selected_sd_ln_sa,ks_distance,ks_p_value\n",
    );
    for (tg, sel) in s.targets.iter().zip(&s.selections) {
        let m = &sel.matched;
        for k in 0..s.periods_s.len() {
            let _ = writeln!(
                t,
                "{},{},{},{},{},{},{},{},{}",
                sel.level,
                tg.level_m_s,
                s.periods_s[k],
                tg.spectrum.mean_ln_sa_g[k],
                tg.spectrum.sd_ln_sa[k],
                m.mean_ln_sa[k],
                m.sd_ln_sa[k],
                m.ks_distance[k],
                m.ks_p_value[k]
            );
        }
    }
    files.push(put(dir, "targets.csv", &t)?);
    let mut b = String::from(
        "stripe,pgv_m_s,alpha_rad,n_scaled,n_unscaled,scale_min,scale_max,quantity,scaled_mean,unscaled_mean,ratio,ratio_p05,ratio_p95\n",
    );
    for r in &s.bias {
        for (q, v) in [("p_o", &r.p_o), ("p_o_mid", &r.p_o_mid), ("asbuilt_ds4", &r.asbuilt_ds4)] {
            let o = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
            let _ = writeln!(
                b,
                "{},{},{},{},{},{},{},{q},{},{},{},{},{}",
                r.level,
                r.level_m_s,
                r.alpha_rad,
                r.counts[0],
                r.counts[1],
                r.scale_range[0],
                r.scale_range[1],
                v.scaled,
                v.unscaled,
                o(v.ratio),
                o(v.band.map(|b| b.0)),
                o(v.band.map(|b| b.1))
            );
        }
    }
    files.push(put(dir, "scaling_bias.csv", &b)?);
    files.push(put(dir, "site_spectra.svg", &crate::figures::spectra_svg(s))?);
    files.push(put(dir, "site_bias.svg", &crate::figures::bias_svg(s))?);
    files.push(put(dir, "site.md", &markdown(s, cmp))?);
    Ok(files)
}

/// The overturned share at the top stripe and the bias alpha.
fn top_overturned(ov: &[Vec<f64>], ai: usize) -> String {
    ov.get(ai).and_then(|r| r.last()).map(|v| format!("{:.2}", v)).unwrap_or_else(|| "-".into())
}

/// `site.md` (module docs).
pub fn markdown(s: &SiteAssessment, cmp: &[Comparison]) -> String {
    let h = &s.hazard;
    let a = &s.assessment;
    let d = &a.decisions[0];
    let ai = crate::run::bias_alpha(&a.alphas);
    let footing = if s.other_footing.footing == "massless" {
        "the bridge's concrete block footing"
    } else {
        "the massless footing"
    };
    let mut m = String::new();
    let _ = writeln!(m, "# The answer at the site {:.4}, {:.4}\n\n## Summary\n", h.site.lon_deg, h.site.lat_deg);
    let _ = writeln!(
        m,
        "**On records selected for this site, the bridge admits footing slenderness {}** with {footing} (cost-optimal {}, risk-optimal {}). The site is {:.1} km from the rupture {} (M {:.1}, R_JB {:.1} km, V_s30 {:.0} m/s); {} gives it a median PGV of {:.3} m/s (ln sigma {:.2}) and Shahi and Baker (2014) a pulse probability of {:.2}. Each of the {} stripes holds {} records selected to the conditional spectrum given its PGV, scaled by factors within [{}, {}].\n",
        range_text(&d.admissible),
        alpha_text(d.cost_optimal_alpha),
        alpha_text(d.risk_optimal_alpha),
        h.distances.rrup_km,
        std::path::Path::new(&h.rupture).file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_default(),
        h.magnitude,
        h.distances.rjb_km,
        h.site.vs30_m_s,
        h.gmm.to_uppercase(),
        h.pgv_median_m_s,
        h.pgv_ln_std,
        s.spread.pulse_probability,
        s.targets.len(),
        s.selections.first().map(|x| x.picks.len()).unwrap_or(0),
        a.scale_caps.0,
        a.scale_caps.1
    );
    if let Some(b) = s.bootstrap_any_admissible {
        let best = s
            .bootstrap_admissible_share
            .iter()
            .zip(&a.alphas)
            .max_by(|x, y| x.0.total_cmp(y.0))
            .map(|(sh, al)| format!("; the most often admissible alpha is pi/{:.1}, in {:.0} %", PI / al, 100.0 * sh))
            .unwrap_or_default();
        let _ = writeln!(
            m,
            "Resampling the records (the stripes' {} records, {} bootstrap replicates), an admissible alpha exists in {:.0} % of the replicates{best}.\n",
            a.records.len(),
            a.bootstrap.as_ref().map(|x| x.replicates).unwrap_or(0),
            100.0 * b
        );
    }
    let hz = if s.hazard_curve.is_some() {
        "the site's PGV hazard from the rated ruptures"
    } else {
        "the example PGV hazard curve (no --ruptures)"
    };
    let _ = writeln!(
        m,
        "The same bridge three ways (the risk- and cost-optimal alphas on {hz}; P_O at PGV {:.2} m/s and alpha {:.4} rad):\n",
        a.levels.last().copied().unwrap_or(0.0),
        a.alphas[ai]
    );
    let _ = writeln!(
        m,
        "| motions | scale factors | admissible alpha | cost-optimal | risk-optimal | P_O at the top stripe |\n| --- | --- | --- | --- | --- | --- |"
    );
    let _ = writeln!(
        m,
        "| the site's stripes | {}-{} | {} | {} | {} | {} |",
        a.scale_caps.0,
        a.scale_caps.1,
        range_text(&d.admissible),
        alpha_text(d.cost_optimal_alpha),
        alpha_text(d.risk_optimal_alpha),
        top_overturned(&crate::run::overturned(a), ai)
    );
    let od = &s.other_footing.decision;
    let _ = writeln!(
        m,
        "| the site's stripes, {} footing | {}-{} | {} | {} | {} | {} |",
        s.other_footing.footing,
        a.scale_caps.0,
        a.scale_caps.1,
        range_text(&od.admissible),
        alpha_text(od.cost_optimal_alpha),
        alpha_text(od.risk_optimal_alpha),
        top_overturned(&s.other_footing.overturned, ai)
    );
    for c in cmp {
        let out: usize = c.out_of_range.iter().sum();
        let _ = writeln!(
            m,
            "| {} scaled to every stripe ({out} record-stripes outside the caps) | {}-{} | {} | {} | {} | {} |",
            c.motions,
            c.scale_caps.0,
            c.scale_caps.1,
            range_text(&c.decision.admissible),
            alpha_text(c.decision.cost_optimal_alpha),
            alpha_text(c.decision.risk_optimal_alpha),
            top_overturned(&c.overturned, ai)
        );
    }
    stripes_md(&mut m, s);
    bias_md(&mut m, s);
    m.push_str("\n## The footing\n\n");
    let (own, other) =
        if s.other_footing.footing == "massless" { ("block", "massless") } else { ("massless", "block") };
    let _ = writeln!(
        m,
        "On the same records: with the {own} footing {}; with the {other} footing {}.\n",
        binding_text(d),
        binding_text(&s.other_footing.decision)
    );
    m.push_str(FOOTING_NOTE);
    m
}

/// `site.md`'s section on the stripes.
fn stripes_md(m: &mut String, s: &SiteAssessment) {
    let a = &s.assessment;
    m.push_str("\n## The site's stripes\n\n");
    let _ = writeln!(
        *m,
        "The pool: {} recorded motions, {} simulated for the site scenario (R_rup {:.1} km) and {} simulated in the stripes' batches (Dabaghi and Der Kiureghian 2018, the site's V_s30, magnitude and directivity geometry). The target periods are {:.2}-{:.2} s (T_n = {:.2} s). The KS columns give the smallest p-value over the periods of the selected ln Sa against the conditional normal, and the p-values of CAV_2 and omega_v against their distributions given PGV (from the site scenario's simulated motions; reported, not enforced).\n",
        s.pool_counts[0],
        s.pool_counts[1],
        s.site_scenario_km,
        s.pool_counts[2],
        s.periods_s[0],
        s.periods_s[s.periods_s.len() - 1],
        2.0 * PI / a.bridge.omega_n_rad_s
    );
    m.push_str("| stripe | PGV (m/s) | epsilon | pulse, target | pulse, selected | scale factors | recorded / site / batch | pulse period, selected median (s) | smallest KS p (ln Sa) | KS p CAV_2 | KS p omega_v | binding |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (t, sel) in s.targets.iter().zip(&s.selections) {
        let mm = &sel.matched;
        let pmin = mm.ks_p_value.iter().copied().fold(1.0, f64::min);
        let kp = |x: Option<(f64, f64)>| x.map(|v| format!("{:.2}", v.1)).unwrap_or_else(|| "-".into());
        let _ = writeln!(
            *m,
            "| {} | {:.3} | {:.2} | {:.2} | {:.2} | {:.2}-{:.2} (median {:.2}) | {} / {} / {} | {} | {:.2} | {} | {} | {} |",
            sel.level,
            t.level_m_s,
            t.epsilon,
            t.pulse_probability,
            mm.pulse_share,
            mm.scale_factors[0],
            mm.scale_factors[2],
            mm.scale_factors[1],
            mm.by_origin[0],
            mm.by_origin[1],
            mm.by_origin[2],
            mm.pulse_period_median_s.map(|v| format!("{v:.2}")).unwrap_or_else(|| "-".into()),
            pmin,
            kp(mm.cav2_ks),
            kp(mm.omega_v_ks),
            if sel.binding.is_empty() { "-".to_string() } else { sel.binding.join("; ") }
        );
    }
    let tp = s.targets.first().map(|t| t.pulse_period.mean.exp()).unwrap_or(0.0);
    let _ = writeln!(
        *m,
        "\nThe pulse periods of the simulated pulse-like records (the recorded ones have none in their metadata) against Shahi and Baker's (2011) median {tp:.2} s at M {:.1} (ln sigma 0.61).",
        s.hazard.magnitude
    );
    m.push_str("\n![The selected records against each stripe's conditional spectrum](site_spectra.svg)\n\n");
}

/// `site.md`'s section on the scaling bias.
fn bias_md(m: &mut String, s: &SiteAssessment) {
    m.push_str("## How much scaling moves the answer\n\n");
    if s.bias.is_empty() {
        m.push_str("No stripe has 10 simulated motions within 10 % of its PGV, so the scaling bias is not measured at this site.\n");
    } else {
        let _ = writeln!(
            *m,
            "At each stripe below, the site scenario's own simulated motions scaled to the level (scaled) against simulated motions of the same model and rupture whose PGV is within 10 % of it, unscaled. A ratio above 1 means scaling overstates the probability. Intervals: 5-95 % of 1000 bootstrap replicates.\n"
        );
        let _ = writeln!(
            *m,
            "| PGV (m/s) | scaled / unscaled motions | scale factors | P_O at pi/{:.1}: scaled, unscaled, ratio (5-95 %) | P_O where it is near 0.5: alpha, scaled, unscaled, ratio (5-95 %) | as-built DS4: scaled, unscaled, ratio (5-95 %) |\n| --- | --- | --- | --- | --- | --- |",
            PI / s.bias[0].alpha_rad
        );
        let rt = |r: &crate::bias::Ratio| match (r.ratio, r.band) {
            (Some(v), Some((a, b))) => format!("{v:.2} ({a:.2}-{b:.2})"),
            (Some(v), None) => format!("{v:.2}"),
            _ => "-".into(),
        };
        for r in &s.bias {
            let q = |r: &crate::bias::Ratio| format!("{:.3}, {:.3}, {}", r.scaled, r.unscaled, rt(r));
            let _ = writeln!(
                *m,
                "| {:.3} | {} / {} | {:.2}-{:.2} | {} | pi/{:.1}: {} | {} |",
                r.level_m_s,
                r.counts[0],
                r.counts[1],
                r.scale_range[0],
                r.scale_range[1],
                q(&r.p_o),
                PI / r.alpha_mid_rad,
                q(&r.p_o_mid),
                q(&r.asbuilt_ds4)
            );
        }
        m.push_str("\n![Scaling bias](site_bias.svg)\n");
    }
}

/// Where each criterion binds along the sweep, as text.
pub fn binding_text(d: &rockfrag_fragility::decision::DesignDecision) -> String {
    let alphas = |name: &str| -> Vec<f64> {
        d.rows.iter().filter(|r| r.binding == name || r.binding == "both").map(|r| r.alpha_rad).collect()
    };
    let over = alphas("overturning").into_iter().reduce(f64::max);
    let col = alphas("column damage").into_iter().reduce(f64::min);
    let o = over
        .map(|a| format!("overturning binds up to pi/{:.1}", PI / a))
        .unwrap_or_else(|| "overturning never binds".into());
    let c = col
        .map(|a| format!("column damage from pi/{:.1}", PI / a))
        .unwrap_or_else(|| "column damage never binds".into());
    format!("{o} and {c} (admissible: {})", range_text(&d.admissible))
}

/// Why the block is the default, and where the difference comes from.
pub const FOOTING_NOTE: &str = "Why the two differ. The paper's Eqs. (1)-(4) take the footing as massless: the deck and the column rock on the footing's corners, and the footing adds neither mass nor rotary inertia. rockfrag's default is the footing as what it is, a concrete block of the bridge's own dimensions (`Footing::Block`). Its weight adds to the restoring moment about the corner and its inertia to the overturning one (the uplift condition, Eq. (3)): the block lifts at a larger ground acceleration, so the column carries more before it is isolated, and column damage binds at a smaller slenderness. Its mass and rotary inertia about the corner enter the equations of motion and the impact (the angular momentum about the new corner conserved with the deck's), so the rocking body is heavier and slower, and it overturns less. The block is the default because a real footing has that mass: leaving it out overstates overturning and understates the column's demand, so the massless answer is neither conservative nor unconservative as a whole.\n";
