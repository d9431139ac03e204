//! The report's section of a multiple-stripe study: per-stripe counts of the response
//! classes and of the cases out of the scale-factor caps, and the maximum-likelihood
//! fragility functions of uplift and overturning fitted across the stripes (Baker 2015:
//! binomial likelihood of the counts at each level, probit on ln IM; `rockfrag_learn::
//! fit_fragility`, the MLE code of the fragility issue).

use super::config::Stripes;
use super::fit::Table;
use anyhow::Result;
use rockfrag_learn::{Link, fit_fragility};
use std::fmt::Write as _;

/// The markdown section.
pub fn section(st: &Stripes, t: &Table) -> Result<String> {
    let mut w = String::new();
    let stripe = t.f("stripe")?;
    let status = t.s("status")?;
    let class = t.s("class")?;
    let nl = st.levels.len();
    // (analysed, out of range, failed, full contact, rocking, overturned) per stripe.
    let mut c = vec![[0usize; 6]; nl];
    for i in 0..stripe.len() {
        let Some(k) = (stripe[i].is_finite()).then_some(stripe[i] as usize).filter(|k| *k < nl) else { continue };
        if status[i] == "ok" {
            c[k][0] += 1;
            match class[i].as_str() {
                "full_contact" => c[k][3] += 1,
                "rocking" => c[k][4] += 1,
                "overturned" => c[k][5] += 1,
                _ => {}
            }
        } else if status[i].starts_with("out_of_range") {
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
    // MLE across stripes: each analysed case is a Bernoulli trial at its stripe's level.
    let mut im = Vec::new();
    let (mut up, mut ov) = (Vec::new(), Vec::new());
    for i in 0..stripe.len() {
        if status[i] == "ok" && stripe[i].is_finite() && (stripe[i] as usize) < nl {
            im.push(st.levels[stripe[i] as usize]);
            up.push(if class[i] == "full_contact" { 0.0 } else { 1.0 });
            ov.push(if class[i] == "overturned" { 1.0 } else { 0.0 });
        }
    }
    let _ = writeln!(
        w,
        "| fragility (probit on ln {}) | median ({}) | beta | cases | events |\n| --- | --- | --- | --- | --- |",
        st.im.as_str(),
        st.im.unit()
    );
    for (name, y) in [("uplift", &up), ("overturning", &ov)] {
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
