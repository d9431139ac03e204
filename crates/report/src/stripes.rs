//! The report's section of a multiple-stripe study: per-stripe counts of the response
//! classes and of the cases out of the scale-factor caps, and the maximum-likelihood
//! fragility functions of uplift and overturning fitted across the stripes (Baker 2015:
//! binomial likelihood of the counts at each level, probit on ln IM; `rockfrag_learn::
//! fit_fragility`, the MLE code of the fragility issue).

use rockfrag_dynamics::ResponseClass;
use rockfrag_learn::{Link, fit_fragility};
use rockfrag_study::Result;
use rockfrag_study::config::Stripes;
use rockfrag_study::fit::{CaseStatus, Table};
use std::fmt::Write as _;

/// Damage states of one analysed case at the median capacities of
/// `rockfrag_fragility::Capacities::default()` (Table 2 of the study): rocking column
/// damage (drift >= DS1, or overturned), rocking impact damage (theta/alpha >= 0.25, or
/// overturned), as-built DS1-DS4.
fn damage(
    class: Option<ResponseClass>,
    drift: f64,
    theta: f64,
    asbuilt: f64,
    caps: &rockfrag_fragility::Capacities,
) -> [bool; 6] {
    let over = class == Some(ResponseClass::Overturned);
    let mut d = [false; 6];
    d[0] = over || drift >= caps.column[0].median;
    d[1] = over || (class == Some(ResponseClass::Rocking) && theta >= caps.impact.median);
    for k in 0..4 {
        d[2 + k] = asbuilt >= caps.column[k].median;
    }
    d
}

/// The markdown section.
pub fn section(st: &Stripes, t: &Table) -> Result<String> {
    let mut w = String::new();
    let stripe = t.f("stripe")?;
    let status = t.status()?;
    let class = t.class("class")?;
    let (drift, theta, asb) = (t.f("drift_ratio")?, t.f("theta_ratio")?, t.f("asbuilt_drift_ratio")?);
    let caps = rockfrag_fragility::Capacities::default();
    const DS: [&str; 6] = [
        "rocking column damage",
        "rocking impact damage",
        "as-built DS1",
        "as-built DS2",
        "as-built DS3",
        "as-built DS4",
    ];
    let nl = st.levels.len();
    // (analysed, out of range, failed, full contact, rocking, overturned) per stripe.
    let mut c = vec![[0usize; 6]; nl];
    let mut dcount = vec![[0usize; 6]; nl];
    // The MLE data across stripes: each analysed case is a Bernoulli trial at its
    // stripe's level, for uplift, overturning and each damage state.
    let mut im = Vec::new();
    let mut ys: Vec<Vec<f64>> = vec![Vec::new(); 2 + DS.len()];
    for i in 0..stripe.len() {
        let Some(k) = (stripe[i].is_finite()).then_some(stripe[i] as usize).filter(|k| *k < nl) else { continue };
        if status[i] == CaseStatus::Ok {
            c[k][0] += 1;
            match class[i] {
                Some(ResponseClass::FullContact) => c[k][3] += 1,
                Some(ResponseClass::Rocking) => c[k][4] += 1,
                Some(ResponseClass::Overturned) => c[k][5] += 1,
                None => {}
            }
            im.push(st.levels[k]);
            ys[0].push(if class[i] == Some(ResponseClass::FullContact) { 0.0 } else { 1.0 });
            ys[1].push(if class[i] == Some(ResponseClass::Overturned) { 1.0 } else { 0.0 });
            for (j, hit) in damage(class[i], drift[i], theta[i], asb[i], &caps).iter().enumerate() {
                dcount[k][j] += usize::from(*hit);
                ys[2 + j].push(if *hit { 1.0 } else { 0.0 });
            }
        } else if status[i] == CaseStatus::OutOfRange {
            c[k][1] += 1;
        } else {
            c[k][2] += 1;
        }
    }
    let _ = writeln!(w, "\n## Multiple-stripe analysis (Baker 2015)\n");
    let _ = writeln!(
        w,
        "Every motion scaled to each of {nl} levels of {} ({}) for every bridge; scale factors outside [{}, {}] are not analysed and are counted here (status `out_of_range` in `cases.csv`).\n",
        st.im.as_str(),
        st.im.unit(),
        st.scale_min,
        st.scale_max
    );
    let _ = writeln!(
        w,
        "| stripe | level ({}) | analysed | out of range | failed | full contact | rocking | overturned | P(U) observed | P(O) observed |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        st.im.unit()
    );
    for (k, row) in c.iter().enumerate() {
        let n = row[0].max(1) as f64;
        let _ = writeln!(
            w,
            "| {k} | {:.4} | {} | {} | {} | {} | {} | {} | {:.3} | {:.3} |",
            st.levels[k],
            row[0],
            row[1],
            row[2],
            row[3],
            row[4],
            row[5],
            (row[4] + row[5]) as f64 / n,
            row[5] as f64 / n
        );
    }
    let out: usize = c.iter().map(|r| r[1]).sum();
    let _ = writeln!(w, "\nOut of the caps: {out} cases in all.\n");
    let _ = writeln!(
        w,
        "Damage states per stripe at the median capacities (column drift 0.7 / 1.5 / 2.5 / 5 %, impact theta/alpha 0.25; overturning counts as rocking damage):\n"
    );
    let _ = writeln!(w, "| stripe | {} |\n| --- |{}", DS.join(" | "), " --- |".repeat(DS.len()));
    for (k, row) in dcount.iter().enumerate() {
        let cells: Vec<String> = row.iter().map(|x| x.to_string()).collect();
        let _ = writeln!(w, "| {k} | {} |", cells.join(" | "));
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "| fragility (probit on ln {}) | median ({}) | beta | cases | events |\n| --- | --- | --- | --- | --- |",
        st.im.as_str(),
        st.im.unit()
    );
    for (name, y) in ["uplift", "overturning"].iter().chain(DS.iter()).zip(&ys) {
        match fit_fragility(&im, y, &[], Link::Probit) {
            Ok(fit) => {
                let _ = writeln!(
                    w,
                    "| {name} | {:.4} +/- {:.4} | {:.3} +/- {:.3} | {} | {} |",
                    fit.median, fit.se_median, fit.beta, fit.se_beta, fit.n, fit.failures
                );
            }
            Err(e) => {
                let _ = writeln!(
                    w,
                    "| {name} | not fitted: {e} | | {} | {} |",
                    im.len(),
                    y.iter().filter(|v| **v > 0.5).count()
                );
            }
        }
    }
    Ok(w)
}
